// The engine of scenes with N >= 3 beacons, M >= 3 measurements per stop and up to q of them
// spurious (docs/locate.md, "Many beacons"): at each stop, the three-distance core paved on base
// triples (a covering family of measurement triples, every beacon triple), the other measurements
// validated against each box's pose enclosure inside the paving and per box after it, and the
// stops linked through the odometry in the sensor's position. Private to the engine: locate()
// calls it for every scene that is not the three-beacon one.
#pragma once

#include <array>
#include <chrono>
#include <string>
#include <vector>

#include "setloc/locate/locate.hpp"
#include "setloc/scene.hpp"

namespace setloc::locate_detail {

// Measurement triples such that every set of at least M - q of the M measurements holds one (no q
// measurements meet every triple), few of them: a greedy cover, at most the C(q + 3, 3) triples of
// the first q + 3 measurements (a set missing at most q of those keeps three).
//
// When up to `line` >= 3 beacons lie on one line (BeaconLines::longest()), which no base takes, a
// base must be a triple of matched measurements whose beacons are not all on a line: then triples
// of the first P = q + line + 1 measurements (M >= P, as validate() requires). A set missing at
// most q of those keeps a set S of line + 1 of them, matched to distinct beacons, more than any
// line holds. By the table's layout (BeaconLines::Layout):
// - kTangled: every triple of the P; three of S are not collinear.
// - kApart: fewer, a greedy family whose triples within each set S of P - q of the P join all of
//   S (connected through shared measurements). Were every such triple of beacons the table calls
//   collinear, each would lie in one group of the layout and two sharing a measurement in the
//   group of its beacon, so all of S would lie in one group, whose every triple the table calls
//   collinear: line + 1 beacons, more than BeaconLines::longest() allows.
// - kCrossing: a family whose triples within each S close to all of S when sets that share two
//   measurements merge (starting from the triples). Were every such triple of beacons the table
//   calls collinear, each merged set would lie on one line of the table: a triple or set that
//   shares two measurements with it has two beacons on that line, and in this layout the only
//   line through two beacons is theirs. S would then lie on one line: line + 1 beacons again.
std::vector<std::array<int, 3>> base_triples(
    int m, int q, int line = 2, BeaconLines::Layout layout = BeaconLines::Layout::kTangled);

// The scene of one base: beacons k[0], k[1], k[2] and, at stop `stop` only, measurements
// t[0], t[1], t[2] (as measurements 0, 1, 2), every error and convention of `scene`.
Scene triple_scene(const Scene& scene, int stop, const std::array<int, 3>& k,
                   const std::array<int, 3>& t);

// Whether beacons at squared distance [d2] can be seen at an angle whose 2 cos lies in [a] from
// some point at distances within [range_min, range_max] of both (false: proven not; outward).
bool pair_reachable(const Interval& a, const Interval& d2, double range_min, double range_max);

// The status of a run from its last reported stop (and the result's pose when it is unique), the
// same rule for both engines: incomplete when a limit cut a stop short (`why` says which), empty
// when the last stop has no candidate (`contradicted` names what the data contradict), unique
// with one, ambiguous with more.
void decide_status(LocateResult* result, bool incomplete, const std::string& why,
                   const std::string& contradicted);

LocateResult locate_many(const Scene& scene, const LocateOptions& options,
                         std::chrono::steady_clock::time_point start);

}  // namespace setloc::locate_detail
