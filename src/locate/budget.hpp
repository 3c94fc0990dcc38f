// The paving budget of one locate() call, shared by every set inversion of the run: the
// evaluation limit (LocateOptions::max_boxes), the deadline, and the thread count each paving
// gets. Private to the engine.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stop_token>
#include <string>

#include "setloc/locate/locate.hpp"
#include "sivia/paver.hpp"

namespace setloc::locate_detail {

// Why a run that ran out of memory (std::bad_alloc under an address-space limit) is incomplete.
inline constexpr const char* kOutOfMemory = "the memory limit was reached";

// Candidates a result may hold, all stops together: beyond, the run is incomplete (so many are
// no answer a user can act on, and each holds kilobytes of boxes, enclosures and JSON: on a
// many-beacon scene of 6 561 a stop, one stop peaked at 205 MB and three at 380 MB).
inline constexpr std::size_t kMaxCandidates = 10'000;

// Why a stop with `n` candidates, after `reported` in the stops before it, is cut short (empty:
// it is not).
inline std::string candidate_limit(std::size_t n, std::size_t reported) {
  if (reported + n <= kMaxCandidates) return {};
  return "the limit of " + std::to_string(kMaxCandidates) + " candidates in the result was reached";
}

// Milliseconds of the steady clock since t0, for the run's statistics.
inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// What a paving cost, in the run's statistics: boxes evaluated and bisections.
inline void add_paving_cost(LocateStats* stats, const sivia::PaverStats& s) {
  stats->boxes_evaluated += s.boxes_evaluated;
  stats->bisections += s.bisections;
}

class Budget {
 public:
  using Clock = std::chrono::steady_clock;

  // With threads = 0 (all cores) and `adaptive`, a run paves on one thread until one of its
  // pavings has needed more than kParallelFrom evaluations: below that, starting workers costs
  // more than they save (docs/benchmarks.md), and the pavings are the same for any thread
  // count. Without `adaptive` (many small pavings), threads = 0 is one thread.
  // The pavings stop at kPavingShare of the deadline: the components and candidates built from
  // what they kept take a time that grows with it (up to about two thirds of the paving's for
  // millions of boxes), and the whole call is to end by the deadline.
  Budget(const LocateOptions& o, Clock::time_point start, bool adaptive)
      : remaining_(o.max_boxes),
        deadline_(deadline_after(start, kPavingShare * o.deadline_seconds)),
        stop_(o.stop),
        adaptive_(adaptive) {}
  static constexpr double kPavingShare = 0.6;

  // start + seconds; beyond kNoDeadline seconds (+inf included), no deadline: the clock's
  // nanoseconds would overflow from about 9.2e9 s on.
  static constexpr double kNoDeadline = 1e9;  // about 32 years
  static Clock::time_point deadline_after(Clock::time_point start, double seconds) {
    if (!(seconds < kNoDeadline)) return Clock::time_point::max();
    return start +
           std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }

  sivia::PaverOptions paver_options(const LocateOptions& o, PavingMethod method) const {
    sivia::PaverOptions p;
    p.mode = method == PavingMethod::kBisect ? sivia::Mode::kBisect : sivia::Mode::kContract;
    p.epsilon = o.epsilon;
    p.threads = o.threads != 0 ? o.threads : adaptive_ && parallel_ ? 0 : 1;
    p.max_evaluations = std::max<std::uint64_t>(remaining_, 1);
    p.max_boxes = std::max<std::size_t>(remaining_, 1);
    p.deadline = deadline_;
    p.stop = stop_;
    return p;
  }

  void spend(std::uint64_t evaluations) {
    remaining_ = evaluations >= remaining_ ? 0 : remaining_ - evaluations;
    if (evaluations > kParallelFrom) parallel_ = true;
  }

  // Why the run is to stop ("the deadline was reached"), or null.
  const char* exhausted() const {
    if (remaining_ == 0) return "the evaluation limit was reached";
    if (Clock::now() >= deadline_) return "the deadline was reached";
    if (stop_.stop_requested()) return "a stop was requested";
    return nullptr;
  }

 private:
  static constexpr std::uint64_t kParallelFrom = 20'000;
  std::uint64_t remaining_;
  Clock::time_point deadline_;
  std::stop_token stop_;
  bool adaptive_;
  bool parallel_ = false;
};

// pave(), its cost added to *stats and spent from *budget; when memory runs out in it
// (sivia::PavingOutOfMemory), the cost so far is added before the exception goes on.
template <class Pave>
sivia::Paving<3> counted_paving(Pave&& pave, Budget* budget, LocateStats* stats) {
  try {
    sivia::Paving<3> paving = pave();
    add_paving_cost(stats, paving.stats);
    budget->spend(paving.stats.boxes_evaluated);
    return paving;
  } catch (const sivia::PavingOutOfMemory& e) {
    add_paving_cost(stats, e.stats);
    throw;
  }
}

}  // namespace setloc::locate_detail
