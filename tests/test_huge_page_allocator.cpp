// Tests of core/huge_page_allocator: large blocks start on a huge-page
// boundary, rounded up to a whole huge page under one and to the next small
// page above, and a vector keeps its elements, small, across growth
// through the threshold, copies, swaps and a shrink back below it.
#define BOOST_TEST_MODULE huge_page_allocator
#include <boost/test/unit_test.hpp>

#include "core/huge_page_allocator.hpp"

#include <cstdint>
#include <vector>

using namespace granseg;

namespace {

template <class T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

bool on_huge_page_boundary(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % huge_pages::page == 0; }

}  // namespace

BOOST_AUTO_TEST_CASE(large_blocks_are_aligned_zeroed_and_writable_to_their_end) {
  // 3 MiB and a bit: the mapping ends at the next small page (a whole huge
  // page and a tail of small ones), every byte of the request usable.
  const std::size_t n = (std::size_t(3) << 20) / sizeof(double) + 7;
  HugePageAllocator<double> alloc;
  double* block = alloc.allocate(n);
  BOOST_TEST(on_huge_page_boundary(block));
  BOOST_TEST(block[0] == 0.0);
  BOOST_TEST(block[n - 1] == 0.0);
  for (std::size_t k = 0; k < n; ++k) block[k] = double(k);
  BOOST_TEST(block[n - 1] == double(n - 1));
  alloc.deallocate(block, n);
  const std::size_t small = huge_pages::base_page();
  BOOST_TEST(huge_pages::mapped_bytes(n * sizeof(double)) == ((std::size_t(3) << 20) / small + 1) * small);
}

BOOST_AUTO_TEST_CASE(a_block_under_a_huge_page_is_one_whole_huge_page) {
  // 1.5 MiB: one huge page (one fault) rather than 384 small ones.
  const std::size_t n = (std::size_t(3) << 19) / sizeof(double);
  HugePageAllocator<double> alloc;
  double* block = alloc.allocate(n);
  BOOST_TEST(on_huge_page_boundary(block));
  block[n - 1] = 1.0;
  BOOST_TEST(block[n - 1] == 1.0);
  alloc.deallocate(block, n);
  BOOST_TEST(huge_pages::mapped_bytes(n * sizeof(double)) == huge_pages::page);
}

BOOST_AUTO_TEST_CASE(a_small_vector_keeps_its_elements) {
  HugeVector<std::uint32_t> v(1000, 7u);  // 4 KB
  BOOST_TEST(v.size() == 1000u);
  BOOST_TEST(v.back() == 7u);
}

BOOST_AUTO_TEST_CASE(a_vector_keeps_its_elements_across_the_threshold_copies_and_swaps) {
  struct Pair {
    std::uint32_t i, j, image;
  };
  HugeVector<Pair> grown;
  const std::uint32_t n = 300000;  // 3.6 MB at the end: grows from operator new into mappings
  for (std::uint32_t k = 0; k < n; ++k) grown.push_back({k, k + 1, k % 27});
  BOOST_TEST(on_huge_page_boundary(grown.data()));
  bool intact = true;
  for (std::uint32_t k = 0; k < n; ++k) intact = intact && grown[k].i == k && grown[k].j == k + 1 && grown[k].image == k % 27;
  BOOST_TEST(intact);

  HugeVector<Pair> copy = grown, other(10, Pair{1, 2, 3});
  copy.swap(other);
  BOOST_TEST(other.size() == std::size_t(n));
  BOOST_TEST(other[n - 1].j == n);
  BOOST_TEST(copy.size() == 10u);
  other.resize(1000);
  other.shrink_to_fit();  // back below the threshold: operator new again
  BOOST_TEST(other[999].i == 999u);
}
