// Pictures of a localization run (SVG): per stop, the subpaving projected on
// (r1, r2), (r1, r3), (r2, r3) coloured by candidate (Bouvet & Garcia 2001, Figs. 2, 5),
// and a top view of the beacons with every candidate's position box and pose
// (Figs. 3, 6).
#pragma once

#include <string>

#include "setloc/locate/locate.hpp"

namespace setloc::cli {

// Needs the boxes: run locate with LocateOptions::keep_boxes. Throws
// InputError when the file cannot be written.
void write_locate_svg(const std::string& path, const Scene& scene, const LocateResult& result);

}  // namespace setloc::cli
