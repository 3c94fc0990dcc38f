// The streaming commands' pipeline: read an item, solve it, write it, with the results in input
// order and at most a bounded number of items in flight.
#pragma once

#include <tbb/parallel_pipeline.h>

#include <cstddef>
#include <memory>

#include "sivia/parallel.hpp"

namespace setloc::cli {

// read() gives the next item or nullptr at the end (owned by the caller until write()), solve(item)
// the same item solved (on any thread), write(item) takes it, in input order. On TBB's workers,
// with at most `in_flight` items read and not yet written; on the calling thread alone, one item at
// a time, when `threads` is 1 or TBB may run one thread (sivia::one_thread(): TBB would start a
// thread of its own even then).
template <class T, class Read, class Solve, class Write>
void ordered_pipeline(int threads, std::size_t in_flight, Read&& read, Solve&& solve,
                      Write&& write) {
  if (threads == 1 || sivia::one_thread()) {
    while (T* item = read()) {
      std::unique_ptr<T> owned(item);  // until write() takes it: solve() may throw
      T* solved = solve(owned.get());
      (void)owned.release();
      write(solved);
    }
    return;
  }
  tbb::parallel_pipeline(in_flight,
                         tbb::make_filter<void, T*>(tbb::filter_mode::serial_in_order,
                                                    [&](tbb::flow_control& fc) -> T* {
                                                      T* item = read();
                                                      if (item == nullptr) fc.stop();
                                                      return item;
                                                    }) &
                             tbb::make_filter<T*, T*>(tbb::filter_mode::parallel,
                                                      [&](T* item) { return solve(item); }) &
                             tbb::make_filter<T*, void>(tbb::filter_mode::serial_in_order,
                                                        [&](T* item) { write(item); }));
}

}  // namespace setloc::cli
