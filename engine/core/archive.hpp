// A small binary archive in memory, for checkpoints: values are appended to
// a byte buffer and read back in the same order, with no interpretation.
//
//   plain values     their bytes (arithmetic types, enums, padding-free
//                    trivially copyable structs of integers, std::array of
//                    plain values, fixed-size Eigen vectors)
//   std::vector<T>   u64 element count, then the elements (in one copy when T
//                    is plain)
//   std::string      u64 length, then the characters
//   section tags     a named marker, so a reader that lost its place (a bug, a
//                    corrupt file) stops at once with a message naming it
//
// Native byte order and IEEE doubles: the checkpoint header records the byte
// order and a reader refuses another. Every read is bounds-checked and throws
// ArchiveError on a short buffer, so a truncated buffer never reads garbage.
//
// Other types describe their fields once, for both directions:
//   template <class Self, class Ar> static void archive_fields(Self& s, Ar& ar) { ar(s.a, s.b); }
// called with a const Self and an ArchiveWriter to save, a mutable Self and
// an ArchiveReader to restore (vectors of them are stored element by element).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

namespace granseg {

using ByteBuffer = std::vector<std::byte>;

struct ArchiveError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

namespace archive_detail {

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};

template <class T>
struct is_eigen_fixed : std::false_type {};
template <class S, int R, int C, int O, int MR, int MC>
struct is_eigen_fixed<Eigen::Matrix<S, R, C, O, MR, MC>>
    : std::bool_constant<(R > 0 && C > 0 && std::is_arithmetic_v<S> &&
                          sizeof(Eigen::Matrix<S, R, C, O, MR, MC>) == sizeof(S) * R * C)> {};

// Whether T's object representation is exactly its value: copied as bytes.
template <class T>
constexpr bool plain() {
  if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) return true;
  else if constexpr (std::is_trivially_copyable_v<T> && std::has_unique_object_representations_v<T>) return true;
  else if constexpr (is_eigen_fixed<T>::value) return true;
  else if constexpr (is_std_array<T>::value) {
    using E = typename T::value_type;
    return plain<E>() && sizeof(T) == sizeof(E) * std::tuple_size_v<T>;
  } else return false;
}

}  // namespace archive_detail

class ArchiveWriter {
 public:
  const ByteBuffer& bytes() const { return buf_; }
  ByteBuffer take() { return std::move(buf_); }

  void raw(const void* data, std::size_t n) {
    const auto* b = static_cast<const std::byte*>(data);
    buf_.insert(buf_.end(), b, b + n);
  }

  template <class... T>
  void operator()(const T&... values) {
    (put(values), ...);
  }

  void section(std::string_view tag) { put(std::string("#") + std::string(tag)); }

 private:
  ByteBuffer buf_;

  template <class T>
  void put(const T& v) {
    using namespace archive_detail;
    if constexpr (plain<T>()) {
      raw(&v, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(std::uint64_t(v.size()));
      raw(v.data(), v.size());
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      static_assert(!std::is_same_v<E, bool>, "std::vector<bool> has no byte layout; use std::vector<char>");
      put(std::uint64_t(v.size()));
      if constexpr (plain<E>()) raw(v.data(), v.size() * sizeof(E));
      else for (const auto& e : v) put(e);
    } else if constexpr (is_std_array<T>::value) {
      for (const auto& e : v) put(e);
    } else if constexpr (requires { T::archive_fields(v, *this); }) {
      T::archive_fields(v, *this);
    } else {
      static_assert(sizeof(T) == 0, "no archive layout for this type");
    }
  }
};

class ArchiveReader {
 public:
  explicit ArchiveReader(std::span<const std::byte> data) : data_(data) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return data_.size() - pos_; }
  bool at_end() const { return pos_ == data_.size(); }

  void raw(void* out, std::size_t n) {
    need(n);
    std::memcpy(out, data_.data() + pos_, n);
    pos_ += n;
  }

  template <class... T>
  void operator()(T&... values) {
    (get(values), ...);
  }

  template <class T>
  T read() {
    T v{};
    get(v);
    return v;
  }

  void section(std::string_view tag) {
    const std::size_t at = pos_;
    std::string found;
    try {
      get(found);
    } catch (const ArchiveError&) {
      found.clear();
    }
    if (found != "#" + std::string(tag))
      throw ArchiveError("expected section '" + std::string(tag) + "' at byte " + std::to_string(at) +
                         " (the checkpoint is corrupt or from another version)");
  }

 private:
  std::span<const std::byte> data_;
  std::size_t pos_ = 0;

  void need(std::size_t n) const {
    if (n > remaining())
      throw ArchiveError("truncated: " + std::to_string(n) + " bytes wanted at byte " + std::to_string(pos_) +
                         ", " + std::to_string(remaining()) + " left");
  }

  std::size_t count(std::size_t element_size) {
    const std::uint64_t n = read<std::uint64_t>();
    // An element takes at least one byte (or element_size): a count that
    // cannot fit in what is left is corruption, not a huge allocation.
    if (n > remaining() / std::max<std::size_t>(1, element_size))
      throw ArchiveError("corrupt: a length of " + std::to_string(n) + " at byte " + std::to_string(pos_ - 8) +
                         " exceeds the " + std::to_string(remaining()) + " bytes left");
    return static_cast<std::size_t>(n);
  }

  template <class T>
  void get(T& v) {
    using namespace archive_detail;
    if constexpr (plain<T>()) {
      raw(&v, sizeof(T));
    } else if constexpr (std::is_same_v<T, std::string>) {
      v.resize(count(1));
      raw(v.data(), v.size());
    } else if constexpr (is_vector<T>::value) {
      using E = typename T::value_type;
      if constexpr (plain<E>()) {
        v.resize(count(sizeof(E)));
        raw(v.data(), v.size() * sizeof(E));
      } else {
        v.resize(count(1));  // every element takes at least one byte
        for (auto& e : v) get(e);
      }
    } else if constexpr (is_std_array<T>::value) {
      for (auto& e : v) get(e);
    } else if constexpr (requires { T::archive_fields(v, *this); }) {
      T::archive_fields(v, *this);
    } else {
      static_assert(sizeof(T) == 0, "no archive layout for this type");
    }
  }
};

}  // namespace granseg
