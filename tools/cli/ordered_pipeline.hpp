// The streaming commands' pipeline: read an item, solve it, write it, with the results in input
// order and at most a bounded number of items in flight.
#pragma once

#include <tbb/parallel_pipeline.h>

#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

#include "sivia/parallel.hpp"
#include "sivia/paving.hpp"

namespace setloc::cli {

// read() gives the next item or nullptr at the end (owned by the caller until write()), solve(item)
// returns the same item, solved (on any thread), write(item) takes it, in input order. On TBB's
// workers, with at most `in_flight` items read and not yet written; on the calling thread alone,
// one item at a time, when `threads` is 1 or TBB may run one thread (sivia::one_thread(): TBB would
// start a thread of its own even then).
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
  // The items read and not yet written, in input order, and whether each is solved: a ring of
  // in_flight entries allocated before the first read (TBB keeps at most in_flight items in
  // flight, and an item leaves the ring when its write starts), so that taking an item in needs
  // no memory once it is read.
  std::mutex mutex;
  std::vector<std::pair<T*, bool>> ring(in_flight);
  std::size_t head = 0, count = 0;
  const auto entry = [&](std::size_t k) -> std::pair<T*, bool>& {
    return ring[(head + k) % ring.size()];
  };
  bool write_failed = false;  // write() threw: not a failure the calling thread may take over
  // A batch that ends on a failure frees the items it holds.
  const auto drop = [&] {
    for (; count > 0; --count, head = (head + 1) % ring.size()) delete entry(0).first;
  };
  try {
    tbb::parallel_pipeline(
        in_flight,
        tbb::make_filter<void, T*>(tbb::filter_mode::serial_in_order,
                                   [&](tbb::flow_control& fc) -> T* {
                                     T* item = read();
                                     if (item == nullptr) {
                                       fc.stop();
                                       return nullptr;
                                     }
                                     const std::lock_guard<std::mutex> lock(mutex);
                                     if (count == ring.size())
                                       throw std::logic_error("ordered_pipeline: ring overrun");
                                     entry(count++) = {item, false};
                                     return item;
                                   }) &
            tbb::make_filter<T*, T*>(tbb::filter_mode::parallel,
                                     [&](T* item) {
                                       T* solved = solve(item);  // the same item (see above)
                                       const std::lock_guard<std::mutex> lock(mutex);
                                       for (std::size_t k = 0; k < count; ++k)
                                         if (entry(k).first == item) entry(k).second = true;
                                       return solved;
                                     }) &
            tbb::make_filter<T*, void>(tbb::filter_mode::serial_in_order, [&](T* item) {
              {
                const std::lock_guard<std::mutex> lock(mutex);
                head = (head + 1) % ring.size();  // the oldest item read: the one written
                --count;
              }
              try {
                write(item);
              } catch (...) {
                write_failed = true;  // the item is gone: the run must not go on as if written
                throw;
              }
            }));
    return;
  } catch (const std::bad_alloc&) {
    if (write_failed) {
      drop();
      throw;
    }
  } catch (const std::runtime_error& e) {
    if (write_failed || !sivia::thread_start_failed(e)) {
      drop();
      throw;
    }
  } catch (...) {
    drop();
    throw;
  }
  // Every task of the pipeline has ended: what is in the ring is the calling thread's.
  while (count > 0) {
    std::unique_ptr<T> owned(entry(0).first);
    const bool solved = entry(0).second;
    head = (head + 1) % ring.size();
    --count;
    T* item = solved ? owned.get() : solve(owned.get());
    (void)owned.release();
    write(item);
  }
  serial();
}

}  // namespace setloc::cli
