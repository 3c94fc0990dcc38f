// The picture of a localization run (`setloc locate --picture`): a top view of
// the beacons, every candidate's position box stop by stop, the vehicle's path
// over the stops (each surviving candidate traced back through its parents),
// the final pose with a heading arrow and its box, a close-up of the path with
// the stop numbers and a legend (Bouvet & Garcia 2001, Figs. 3, 6); then per
// stop the subpaving projected on (r0, r1), (r0, r2), (r1, r2), coloured by
// candidate (Figs. 2, 5). With many beacons (docs/locate.md), lines from each
// surviving lineage's pose to the beacons it matched at each stop, the beacons no
// candidate left matches hollow, and the stop rows on the distances to the base
// triple of the first lineage's candidate there (r(Bk) on the axes).
#pragma once

#include <array>
#include <string>

#include "cli/figure.hpp"
#include "setloc/locate/locate.hpp"

namespace setloc::cli {

// Needs the boxes: run locate with LocateOptions::keep_boxes. Throws
// InvalidInput when the file cannot be written.
// The picture's captions, with plurals by count ("1 candidate", "2 candidates"):
// the title's status, each stop row's heading, each stop's legend entry.
std::string picture_status(const LocateResult& result);
std::string picture_stop_heading(const StopResult& stop, std::size_t index);
std::string picture_stop_legend(const StopResult& stop, std::size_t index);
// A many-beacon stop row's heading, naming the beacons its distances are to.
std::string picture_base_heading(const StopResult& stop, std::size_t index,
                                 const std::array<int, 3>& base);
// "beacons B0, B1, B2 (world x, y)"; from five beacons on, "beacons B0 to B7 (world x, y)".
std::string picture_beacons_legend(std::size_t n);

void write_locate_picture(const std::string& path, FigureFormat format, const Scene& scene,
                          const LocateResult& result);

}  // namespace setloc::cli
