// The streaming commands' pipeline: read an item, solve it, write it, with the results in input
// order and at most a bounded number of items in flight.
#pragma once

#include <tbb/parallel_pipeline.h>

#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <utility>

#include "sivia/parallel.hpp"
#include "sivia/paving.hpp"

namespace setloc::cli {

// read() gives the next item or nullptr at the end (owned by the caller until write()), solve(item)
// the same item solved (on any thread), write(item) takes it, in input order. On TBB's workers,
// with at most `in_flight` items read and not yet written; on the calling thread alone, one item at
// a time, when `threads` is 1 or TBB may run one thread (sivia::one_thread(): TBB would start a
// thread of its own even then).
//
// When memory runs out in the pipeline itself (a worker whose stack finds no room under an
// address-space limit, or TBB's own allocations), the batch goes on on the calling thread: the
// items read and not yet written are solved (those not solved yet) and written in order, then the
// rest of the input, so that no item is lost. solve() must catch what its own work throws; what
// write() throws ends the batch, as on one thread.
template <class T, class Read, class Solve, class Write>
void ordered_pipeline(int threads, std::size_t in_flight, Read&& read, Solve&& solve,
                      Write&& write) {
  const auto serial = [&] {
    while (T* item = read()) {
      std::unique_ptr<T> owned(item);  // until write() takes it: solve() may throw
      T* solved = solve(owned.get());
      (void)owned.release();
      write(solved);
    }
  };
  if (threads == 1 || sivia::one_thread()) {
    serial();
    return;
  }
  // The items read and not yet written, in input order, and whether each is solved.
  std::mutex mutex;
  std::deque<std::pair<T*, bool>> pending;
  bool write_failed = false;  // write() threw: not a failure the calling thread may take over
  try {
    tbb::parallel_pipeline(
        in_flight, tbb::make_filter<void, T*>(tbb::filter_mode::serial_in_order,
                                              [&](tbb::flow_control& fc) -> T* {
                                                T* item = read();
                                                if (item == nullptr) {
                                                  fc.stop();
                                                  return nullptr;
                                                }
                                                const std::lock_guard<std::mutex> lock(mutex);
                                                pending.emplace_back(item, false);
                                                return item;
                                              }) &
                       tbb::make_filter<T*, T*>(tbb::filter_mode::parallel,
                                                [&](T* item) {
                                                  T* solved = solve(item);
                                                  const std::lock_guard<std::mutex> lock(mutex);
                                                  for (auto& [p, done] : pending)
                                                    if (p == item) done = true;
                                                  return solved;
                                                }) &
                       tbb::make_filter<T*, void>(tbb::filter_mode::serial_in_order, [&](T* item) {
                         {
                           const std::lock_guard<std::mutex> lock(mutex);
                           pending.pop_front();  // the oldest item read: the one written, in order
                         }
                         try {
                           write(item);
                         } catch (...) {
                           write_failed =
                               true;  // the item is gone: the run must not go on as if written
                           throw;
                         }
                       }));
    return;
  } catch (const std::bad_alloc&) {
    if (write_failed) throw;
  } catch (const std::runtime_error& e) {
    if (write_failed || !sivia::thread_start_failed(e)) throw;
  }
  // Every task of the pipeline has ended: what is pending is the calling thread's.
  while (!pending.empty()) {
    std::unique_ptr<T> owned(pending.front().first);
    const bool solved = pending.front().second;
    pending.pop_front();
    T* item = solved ? owned.get() : solve(owned.get());
    (void)owned.release();
    write(item);
  }
  serial();
}

}  // namespace setloc::cli
