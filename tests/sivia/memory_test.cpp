#include "sivia/memory.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "sivia/paving.hpp"

namespace setloc::sivia {
namespace {

PavingBox<3> numbered(std::uint32_t k) {
  PavingBox<3> b;
  b.box = Box<3>::filled(Interval(k, k + 1.0));
  b.cell.code = {k, k + 1, k + 2};
  return b;
}

bool same(const PavingBox<3>& a, const PavingBox<3>& b) {
  return a.box == b.box && a.cell.code == b.cell.code;
}

// Growth past several huge pages keeps what the vector held, and the advised storage takes
// writes like any other (the advice changes no contents).
TEST(HugePages, GrowthKeepsContents) {
  std::vector<PavingBox<3>> v;
  for (std::uint32_t k = 0; k < 1000; ++k) v.push_back(numbered(k));
  const std::size_t want = 200'000;  // 12.8 MB: whole 2 MiB pages inside, whatever the alignment
  reserve_on_huge_pages(&v, want);
  ASSERT_GE(v.capacity(), want);
  ASSERT_EQ(v.size(), 1000u);
  const PavingBox<3>* data = v.data();
  for (std::uint32_t k = 1000; k < want; ++k) v.push_back(numbered(k));
  EXPECT_EQ(v.data(), data);  // no reallocation within the reserved capacity
  for (std::uint32_t k = 0; k < want; ++k) ASSERT_TRUE(same(v[k], numbered(k))) << k;
}

TEST(HugePages, NeverShrinksOrMoves) {
  std::vector<std::uint32_t> v(5000);
  for (std::uint32_t k = 0; k < v.size(); ++k) v[k] = k * 7u;
  const std::size_t cap = v.capacity();
  const std::uint32_t* data = v.data();
  reserve_on_huge_pages(&v, 10);
  reserve_on_huge_pages(&v, cap);
  EXPECT_EQ(v.capacity(), cap);
  EXPECT_EQ(v.data(), data);
  for (std::uint32_t k = 0; k < v.size(); ++k) ASSERT_EQ(v[k], k * 7u);
  std::vector<int> empty;
  reserve_on_huge_pages(&empty, 0);
  EXPECT_EQ(empty.capacity(), 0u);
}

// Advice on ranges holding no whole huge page, on memory that is not from mmap, and on nothing:
// no effect, no failure.
TEST(HugePages, AdviceOnAnyRangeIsHarmless) {
  std::array<unsigned char, 4096> stack{};
  for (std::size_t k = 0; k < stack.size(); ++k) stack[k] = static_cast<unsigned char>(k * 31);
  advise_huge_pages(stack.data(), stack.size());
  advise_huge_pages(stack.data() + 3, 17);
  advise_huge_pages(nullptr, 0);
  for (std::size_t k = 0; k < stack.size(); ++k)
    ASSERT_EQ(stack[k], static_cast<unsigned char>(k * 31));
  std::vector<double> heap(1 << 20);  // 8 MiB
  std::mt19937_64 rng(7);
  for (double& x : heap) x = static_cast<double>(rng());
  const std::vector<double> copy = heap;
  advise_huge_pages(heap.data(), heap.size() * sizeof(double));
  advise_huge_pages(heap.data() + 1, heap.size() * sizeof(double) - 16);
  EXPECT_EQ(heap, copy);
}

}  // namespace
}  // namespace setloc::sivia
