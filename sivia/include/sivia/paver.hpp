// SIVIA (Jaulin & Walter 1993; Bouvet & Garcia 2001, §3.1, eq. 9) over the bisection tree of [x0]:
// a box proven inside X is inner, one proven outside is dropped, any other is cut until its cell is
// at most epsilon wide, then kept as boundary. kContract first contracts each box (with
// contract_wider_than > 0, each box that wide and each boundary box as it leaves) and tests the
// contracted box. Either way inner ⊂ X ⊂ inner ∪ boundary, also when a limit stops the run.
// Work stealing over the tree; the paving is the same for any number of threads. This header is
// what a caller reads; the parallel run is in sivia/detail/paver_parallel.hpp, included at its end.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <stop_token>
#include <string>
#include <vector>

#include "sivia/box.hpp"
#include "sivia/contractor.hpp"
#include "sivia/inclusion_test.hpp"
#include "sivia/lattice.hpp"
#include "sivia/paving.hpp"
#include "sivia/separator.hpp"

namespace setloc::sivia {

enum class Mode : std::uint8_t {
  kBisect,    // test and bisect: the paper's SIVIA
  kContract,  // contract, test the contracted box, bisect
};

// The most worker threads any option takes: beyond, TBB's arenas and the per-thread scratch
// would exhaust memory or the kernel's thread limit instead of going faster.
inline constexpr int kMaxThreads = 1024;

struct PaverOptions {
  using Clock = std::chrono::steady_clock;

  Mode mode = Mode::kContract;
  // Boundary cells are at most this wide in every dimension (so are boundary boxes).
  double epsilon = 0.1;
  // Boxes held at once, output and pending together (memory: 64 bytes a 3-D box). Reaching it
  // stops the run, incomplete; with several threads the run may stop up to a few hundred boxes
  // short of it.
  std::size_t max_boxes = 10'000'000;
  // Boxes contracted and tested, whole run; beyond, incomplete.
  std::uint64_t max_evaluations = std::numeric_limits<std::uint64_t>::max();
  Clock::time_point deadline = Clock::time_point::max();
  // A stop requested through its std::stop_source ends the run as the deadline does (looked at
  // as often: every 64 boxes a thread takes). Default: none can be.
  std::stop_token stop;
  int threads = 1;  // 0: every core TBB offers; at most kMaxThreads
  // Where a cell is cut in its dimension: lo + ratio (hi - lo). 1/2 is the paper's halving.
  double bisection_ratio = 0.5;
  // Also return the boxes proven outside X (bisect: whole boxes; contract: what contraction cut
  // off, as slabs). They count towards max_boxes.
  bool keep_outside = false;
  // kContract contracts a box only if it is wider than this many epsilons in some dimension
  // (0: every box); narrower ones are tested and bisected as in kBisect, and contracted once
  // when they leave as boundary boxes. A trade of tightness for tests (docs/sivia.md).
  double contract_wider_than = 0.0;

  // Empty when valid; else what is wrong ("epsilon: must be > 0").
  std::string invalid_reason() const {
    if (!(epsilon > 0.0)) return "epsilon: must be > 0";
    if (max_boxes < 1) return "max_boxes: must be >= 1";
    if (threads < 0 || threads > kMaxThreads)
      return "threads: must be from 0 to " + std::to_string(kMaxThreads);
    if (!(bisection_ratio > 0.0 && bisection_ratio < 1.0))
      return "bisection_ratio: must lie in (0, 1)";
    if (mode != Mode::kBisect && mode != Mode::kContract) return "mode: unknown";
    if (!(contract_wider_than >= 0.0)) return "contract_wider_than: must be >= 0";
    return {};
  }
};

// Puts boxes in the canonical order: by the path keys of their cells (Lattice::less), ties
// (slabs of one cell in `outside`) by their bounds.
template <int N>
void sort_boxes(const Lattice<N>& lattice, std::vector<PavingBox<N>>* boxes) {
  const auto bounds_less = [](const Box<N>& a, const Box<N>& b) {
    for (int k = 0; k < N; ++k) {
      if (a[k].lo() != b[k].lo()) return a[k].lo() < b[k].lo();
      if (a[k].hi() != b[k].hi()) return a[k].hi() < b[k].hi();
    }
    return false;
  };
  const auto less = [&](const PavingBox<N>& a, const PavingBox<N>& b) {
    if (lattice.less(a.cell, b.cell)) return true;
    if (lattice.less(b.cell, a.cell)) return false;
    return bounds_less(a.box, b.box);
  };
  if (!std::is_sorted(boxes->begin(), boxes->end(), less))
    std::sort(boxes->begin(), boxes->end(), less);
}

namespace detail {

// Defined in sivia/detail/paver_parallel.hpp: check the options, build the lattice of [x0], run.
template <int N, class Test, class Ctc>
Paving<N> run_paver(const Test& test, const Ctc& ctc, const Box<N>& x0,
                    const PaverOptions& options);
template <int N, class Sep>
Paving<N> run_separated(const Sep& separator, const Box<N>& x0, const PaverOptions& options);

}  // namespace detail

// Pave [x0] for the set X that `test` decides, contracting with `ctc` in Mode::kContract. Throws
// InvalidInput for bad options or an empty or unbounded [x0].
template <int N, InclusionTest<N> Test, Contractor<N> Ctc>
Paving<N> pave(const Test& test, const Ctc& ctc, const Box<N>& x0, const PaverOptions& options) {
  return detail::run_paver<N>(test, ctc, x0, options);
}

// Pave with bisection only (Mode is then irrelevant).
template <int N, InclusionTest<N> Test>
Paving<N> pave(const Test& test, const Box<N>& x0, const PaverOptions& options) {
  return pave(test, NoContraction{}, x0, options);
}

// Pave the X of a separator (separator.hpp): every box is separated, i.e. contracted and
// classified in one call, then handled as in the contract mode (options.mode and
// contract_wider_than do not apply).
template <int N, Separator<N> Sep>
Paving<N> pave_separated(const Sep& separator, const Box<N>& x0, const PaverOptions& options) {
  return detail::run_separated<N>(separator, x0, options);
}

}  // namespace setloc::sivia

#include "sivia/detail/paver_parallel.hpp"
