// A subpaving of [x0] for X (Bouvet & Garcia 2001, eq. 9): inner ⊂ X ⊂ inner ∪ boundary (Jaulin &
// Walter's X- and X+ = inner ∪ boundary; `outside`, when asked for, holds boxes proven out of X).
// Also when incomplete: what a limit left unexamined is in boundary. Boxes have disjoint interiors
// and come in canonical order (lattice.hpp), so a paving does not depend on the number of threads.
#pragma once

#include <cstdint>
#include <exception>
#include <new>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sivia/box.hpp"
#include "sivia/cell.hpp"
#include "sivia/lattice.hpp"

namespace setloc::sivia {

// A stored box: what is kept of a tree cell (after contraction), and the cell itself, which
// components.hpp uses for adjacency. box ⊂ lattice.box(cell).
template <int N>
struct PavingBox {
  Box<N> box;
  Cell<N> cell;
};
static_assert(sizeof(PavingBox<3>) <= 64, "a stored 3-D box must fit in 64 bytes");

enum class Termination : std::uint8_t {
  kComplete,         // every box classified or at most epsilon wide
  kBoxLimit,         // PaverOptions::max_boxes reached
  kEvaluationLimit,  // PaverOptions::max_evaluations reached
  kDeadline,         // PaverOptions::deadline passed
  kStopRequested,    // PaverOptions::stop: a stop was requested
};

inline const char* to_string(Termination t) {
  switch (t) {
    case Termination::kComplete:
      return "complete";
    case Termination::kBoxLimit:
      return "box limit";
    case Termination::kEvaluationLimit:
      return "evaluation limit";
    case Termination::kDeadline:
      return "deadline";
    case Termination::kStopRequested:
      return "stop request";
  }
  return "?";
}

// Why a run ended short, as a clause: "the deadline was reached", "a stop was requested".
inline std::string why_incomplete(Termination t) {
  if (t == Termination::kStopRequested) return "a stop was requested";
  return std::string("the ") + to_string(t) + " was reached";
}

struct PaverStats {
  std::uint64_t boxes_evaluated = 0;     // boxes contracted and tested
  std::uint64_t bisections = 0;          // cells split into two boxes
  std::uint64_t unprocessed = 0;         // boxes a limit left unexamined (now in boundary)
  std::uint64_t resolution_limited = 0;  // boundary boxes wider than epsilon the tree cannot cut
  std::uint64_t tasks = 1;               // subtrees handed out as TBB tasks, the root's included
  int max_depth = 0;                     // level of the deepest cell kept
  int threads = 1;                       // threads asked of TBB (it may run fewer)
  double seconds = 0.0;                  // wall time
  Termination termination = Termination::kComplete;

  bool incomplete() const { return termination != Termination::kComplete; }
};

// Memory ran out while paving (a std::bad_alloc from a box list or a worker's stack, or a worker
// thread that could not be started, under an address-space limit): the paving is lost, but not
// what it cost (boxes_evaluated, bisections, threads, tasks, seconds; termination stays
// kComplete, as no limit of the options was reached), for the caller's statistics.
struct PavingOutOfMemory : std::bad_alloc {
  PaverStats stats;
  explicit PavingOutOfMemory(const PaverStats& s) : stats(s) {}
  const char* what() const noexcept override { return "out of memory while paving"; }
};

// Whether e is TBB's report of a worker thread it could not start (no room for its stack under an
// address-space limit): std::runtime_error("pthread_create has failed: ..."), which its scheduler
// throws where a std::bad_alloc would be expected. Memory running out, like one.
inline bool thread_start_failed(const std::exception& e) {
  return std::string_view(e.what()).find("pthread_create") != std::string_view::npos;
}

template <int N>
struct Paving {
  Lattice<N> lattice;                  // the tree of the initial box
  std::vector<PavingBox<N>> inner;     // proven inside X
  std::vector<PavingBox<N>> boundary;  // undetermined
  std::vector<PavingBox<N>> outside;   // proven outside X (PaverOptions::keep_outside)
  PaverStats stats;

  bool complete() const { return !stats.incomplete(); }
  // Boxes of the outer approximation inner ∪ boundary.
  std::size_t size() const { return inner.size() + boundary.size(); }
  // Box k of inner ∪ boundary, inner ones first (k < size()): how components name their boxes.
  const PavingBox<N>& box(std::size_t k) const {
    return k < inner.size() ? inner[k] : boundary[k - inner.size()];
  }
  bool is_inner(std::size_t k) const { return k < inner.size(); }
};

// Sum of the boxes' volumes (round to nearest: a report, not an enclosure).
template <int N>
double volume(const std::vector<PavingBox<N>>& boxes) {
  double v = 0.0;
  for (const PavingBox<N>& b : boxes) v += b.box.volume();
  return v;
}

// The hull of the boxes (empty for none).
template <int N>
Box<N> hull(const std::vector<PavingBox<N>>& boxes) {
  Box<N> h = Box<N>::empty();
  for (const PavingBox<N>& b : boxes) h = hull(h, b.box);
  return h;
}

// Whether a point lies in one of the (closed) boxes. Linear: for tests and small pavings.
template <int N>
bool contains(const std::vector<PavingBox<N>>& boxes, const std::type_identity_t<Point<N>>& p) {
  for (const PavingBox<N>& b : boxes)
    if (b.box.contains(p)) return true;
  return false;
}

}  // namespace setloc::sivia
