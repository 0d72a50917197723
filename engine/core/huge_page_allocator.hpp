// An allocator for the pair list's large arrays (pairs and contact
// histories), which are made anew at every list build: blocks of 1 MiB and
// more are mapped on 2 MiB boundaries and marked for transparent huge pages
// (madvise MADV_HUGEPAGE, honoured when the kernel's THP mode is "madvise" or
// "always"). A new list then costs a page fault per 2 MiB rather than per
// 4 KiB (measured in DemSystem's rebuild on the thin incline: 0.22 -> 0.15 s
// over 5,000 steps). Smaller blocks use operator new. Freed blocks are
// unmapped at once, so the peak memory stays that of the arrays alive plus
// what the mapping rounds up: a block under one huge page is one whole huge
// page (the thin incline's 1.2 MB contact histories: one fault, not 283); a
// larger one ends at the next 4 KiB page, its whole huge pages backed as
// such and its tail by 4 KiB pages as they are touched, so that rounding to
// whole huge pages (up to 2 MiB an array, four arrays alive at a rebuild)
// does not grow with the bed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>

#include <sys/mman.h>
#include <unistd.h>

namespace granseg {

namespace huge_pages {

inline constexpr std::size_t page = std::size_t(2) << 20;       // a transparent huge page
inline constexpr std::size_t threshold = std::size_t(1) << 20;  // smaller blocks: operator new

inline std::size_t round_up(std::size_t bytes, std::size_t to) { return (bytes + to - 1) / to * to; }
inline std::size_t base_page() {  // the kernel's page size (4 KiB on x86-64)
  static const std::size_t size = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  return size;
}
inline std::size_t mapped_bytes(std::size_t bytes) { return bytes < page ? page : round_up(bytes, base_page()); }

// Maps `bytes` as mapped_bytes() rounds them, aligned to a huge page; throws
// std::bad_alloc when the system refuses.
inline void* map(std::size_t bytes) {
  const std::size_t size = mapped_bytes(bytes);
  void* raw = mmap(nullptr, size + page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  // Trim the unaligned head and the tail beyond the aligned block.
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + page - 1) / page * page;
  if (aligned > start) munmap(raw, aligned - start);
  const std::size_t tail = start + size + page - (aligned + size);
  if (tail > 0) munmap(reinterpret_cast<void*>(aligned + size), tail);
  void* block = reinterpret_cast<void*>(aligned);
  madvise(block, size, MADV_HUGEPAGE);  // advice: a kernel without THP just ignores it
  return block;
}

}  // namespace huge_pages

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= huge_pages::threshold) return static_cast<T*>(huge_pages::map(bytes));
    return static_cast<T*>(::operator new(bytes, std::align_val_t(alignof(T))));
  }
  // A block's size says how it was made.
  void deallocate(T* ptr, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= huge_pages::threshold) {
      munmap(ptr, huge_pages::mapped_bytes(bytes));
      return;
    }
    ::operator delete(ptr, std::align_val_t(alignof(T)));
  }
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) { return true; }
};

}  // namespace granseg
