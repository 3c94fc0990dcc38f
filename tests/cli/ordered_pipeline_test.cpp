// The streaming pipeline (cli/ordered_pipeline.hpp): every item written once, in input order,
// when memory runs out in the pipeline itself or a worker thread cannot start, on several
// threads and on one.
#include "cli/ordered_pipeline.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

namespace setloc::cli {
namespace {

struct Item {
  int index = 0;
  int solved = 0;  // times solve() ran on it
};

// Runs n items through the pipeline, solve() throwing `failure` on the first of the items `failing`
// that it meets (once: on the calling thread alone, after the pipeline failed, solve() throws
// nothing, as locate's catches its own failures); the items written, in order.
template <class Failure>
std::vector<Item> run(int threads, int n, const std::vector<int>& failing, const Failure& failure) {
  int next = 0;
  std::atomic<bool> failed{false};
  std::vector<Item> written;
  ordered_pipeline<Item>(
      threads, 4,
      [&]() -> Item* {
        if (next == n) return nullptr;
        auto* item = new Item;
        item->index = next++;
        return item;
      },
      [&](Item* item) {
        for (const int f : failing)
          if (item->index == f && !failed.exchange(true)) throw failure;
        ++item->solved;
        return item;
      },
      [&](Item* item) {
        const std::unique_ptr<Item> owned(item);
        written.push_back(*owned);
      });
  return written;
}

void expect_every_item_once_in_order(const std::vector<Item>& written, int n) {
  ASSERT_EQ(written.size(), static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(written[k].index, k);
    EXPECT_EQ(written[k].solved, 1) << "item " << k;
  }
}

TEST(OrderedPipeline, MemoryThatRunsOutInThePipelineLosesNoItem) {
  for (const int threads : {2, 4}) {
    for (const std::vector<int>& failing : {std::vector<int>{0}, std::vector<int>{7},
                                            std::vector<int>{3, 4, 5}, std::vector<int>{99}}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, first failure at " << failing[0]);
      expect_every_item_once_in_order(run(threads, 100, failing, std::bad_alloc()), 100);
    }
  }
}

TEST(OrderedPipeline, AWorkerThatCannotStartLosesNoItem) {
  const std::runtime_error no_thread("pthread_create has failed: Resource temporarily unavailable");
  for (const int failing : {0, 1, 50, 99}) {
    SCOPED_TRACE(testing::Message() << "failure at " << failing);
    expect_every_item_once_in_order(run(2, 100, {failing}, no_thread), 100);
  }
}

// Anything else is no resource limit: it ends the batch, as before.
TEST(OrderedPipeline, OtherFailuresEndTheBatch) {
  EXPECT_THROW(run(2, 100, {10}, std::logic_error("a bug")), std::logic_error);
  EXPECT_THROW(run(2, 100, {10}, std::runtime_error("another")), std::runtime_error);
}

TEST(OrderedPipeline, OneThreadWritesInOrder) {
  expect_every_item_once_in_order(run(1, 100, {}, std::bad_alloc()), 100);
}

}  // namespace
}  // namespace setloc::cli
