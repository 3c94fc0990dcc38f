#include "lazy_table.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace setloc::locate_detail {
namespace {

TEST(LazyTable, AnEntryIsBuiltOnceAndKept) {
  const LazyTable<int> table(4);
  int builds = 0;
  int scratch = -1;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t n = 0; n < 4; ++n) {
      const int& v = table.get(
          n, [&] { return ++builds, static_cast<int>(10 * n); }, &scratch);
      EXPECT_EQ(v, static_cast<int>(10 * n));
      EXPECT_NE(&v, &scratch);
      EXPECT_TRUE(table.kept(n));
    }
  }
  EXPECT_EQ(builds, 4);
  EXPECT_EQ(scratch, -1);  // no thread was building
}

// A thread that finds an entry being built gets its own copy in its scratch, at once, and the
// entry is kept by the thread that built it.
TEST(LazyTable, AThreadThatFindsAnEntryBeingBuiltBuildsItsOwnCopy) {
  const LazyTable<int> table(1);
  std::atomic<bool> building{false}, other_done{false};
  int first_scratch = -1;
  const int* first = nullptr;
  // Bounded: a get() that waited for the builder fails here instead of hanging.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::thread builder([&] {
    first = &table.get(
        0,
        [&] {
          building = true;
          while (!other_done && std::chrono::steady_clock::now() < until) std::this_thread::yield();
          return 7;
        },
        &first_scratch);
  });
  while (!building) std::this_thread::yield();
  int scratch = -1;
  const int& v = table.get(
      0, [] { return 7; }, &scratch);
  EXPECT_EQ(&v, &scratch);
  EXPECT_EQ(v, 7);
  EXPECT_FALSE(table.kept(0));
  EXPECT_LT(std::chrono::steady_clock::now(), until);  // it did not wait for the builder
  other_done = true;
  builder.join();
  EXPECT_NE(first, &first_scratch);
  EXPECT_EQ(*first, 7);
  EXPECT_TRUE(table.kept(0));
  int later = -1;
  EXPECT_EQ(&table.get(
                0, [] { return 8; }, &later),
            first);  // kept: not built again
}

// Many threads asking for every entry at once all get the entry's value.
TEST(LazyTable, ThreadsAskingTogetherAllGetTheValue) {
  constexpr std::size_t kEntries = 512;
  const LazyTable<std::vector<int>> table(kEntries);
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < kEntries; ++i) {
        const std::size_t n = (i * 7 + static_cast<std::size_t>(t) * 131) % kEntries;
        std::vector<int> scratch;
        const std::vector<int>& v = table.get(
            n, [n] { return std::vector<int>(64, static_cast<int>(n)); }, &scratch);
        if (v.size() != 64 || v.front() != static_cast<int>(n) || v.back() != static_cast<int>(n))
          ++wrong;
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(wrong, 0);
  for (std::size_t n = 0; n < kEntries; ++n) EXPECT_TRUE(table.kept(n));
}

}  // namespace
}  // namespace setloc::locate_detail
