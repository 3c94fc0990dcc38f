// Loops over independent jobs on TBB's workers, or on the calling thread alone when TBB may run
// one thread (a --threads 1 run, through tbb::global_control): TBB starts a thread of its own for
// a parallel algorithm even then, and under a tight address-space limit that start fails
// ("cannot start a thread", exit 3) after the work is done.
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <cstddef>

namespace setloc::sivia {

// Whether TBB may run one thread only.
inline bool one_thread() {
  return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) <= 1;
}

// f(begin, end) over [0, n), in chunks of about `grain` on TBB's workers, or in one call on the
// calling thread when one_thread().
template <class F>
void for_chunks(std::size_t n, std::size_t grain, F&& f) {
  if (n == 0) return;
  if (one_thread()) {
    f(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) { f(r.begin(), r.end()); });
}

// f(i) for every i in [0, n), as for_chunks() with chunks of one.
template <class F>
void for_each_index(std::size_t n, F&& f) {
  for_chunks(n, 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) f(i);
  });
}

}  // namespace setloc::sivia
