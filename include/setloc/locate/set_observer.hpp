// The odometry set observer of Bouvet & Garcia 2001, §4: the set of distance
// vectors consistent with every stop so far, one candidate per connected
// component of each association's subpaving.
//   init()              stop 0: the six associations over the range box (eq. 11, 12);
//   predict(δ, α)       every candidate's boxes moved by a straight move δ along
//                       the sensor's xS axis with a drift of at most α (eq. 13);
//   update(stop)        the predicted boxes intersected with that stop's distance
//                       sets (tracked: the candidate's association; untracked: all six);
//   candidates()        the current stop's candidates, guaranteed supersets.
// An update that comes out empty is paved again with bisect (the natural
// inclusion function) before it is kept: "no candidate" must be a proof
// (stats().empty_rechecked, empty_overturned). A limit of the options (boxes,
// deadline) cuts a stop short: incomplete() then says so and why().
// locate() is this loop, the certificates and the status decision.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "setloc/interval.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/scene.hpp"

namespace setloc {

class SetObserver {
 public:
  using Clock = std::chrono::steady_clock;

  // The scene must outlive the observer. It is validated as locate() validates it, and it must
  // have three beacons (locate() runs scenes of more through its own engine): else, as for bad
  // options, InvalidInput. The options' limits count from `start`.
  SetObserver(const Scene& scene, const LocateOptions& options,
              Clock::time_point start = Clock::now());
  ~SetObserver();
  SetObserver(const SetObserver&) = delete;
  SetObserver& operator=(const SetObserver&) = delete;

  // Stop 0, once. False when a limit cut it short.
  bool init();
  // The current candidates predicted through a travelled distance in [delta]
  // and a model noise of at most alpha.hi() (the sensor within alpha.hi(), in Euclidean
  // distance, of the straight move's end): the distances move by
  // [-alpha.hi(), alpha.hi()], whatever alpha.lo() is (any bounded [delta]: a
  // negative one is a move backwards). After init(); InvalidInput for an empty
  // or unbounded [delta], or an alpha.hi() that is not a finite number >= 0.
  void predict(const Interval& delta, const Interval& alpha);
  // The predictions of the last predict() updated with the measurements of
  // `stop` (after the current stop, within the scene; else InvalidInput).
  // False when a limit cut it short: the candidates are then those of the
  // previous stop. Calling init(), predict() or update() out of this order
  // throws std::logic_error.
  bool update(int stop);

  // The candidates of stop(), with the boxes of each (Candidate::box_list).
  const StopResult& candidates() const;
  // A copy of them, with each candidate's box list only when with_boxes: a paving of millions of
  // boxes is not copied for a result that drops it.
  StopResult copy_candidates(bool with_boxes);
  int stop() const;  // -1 before init()
  bool incomplete() const;
  const std::string& why() const;  // what cut the run short
  const LocateStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace setloc
