// The one box type of the engine, from the paver to the JSON writer.
#pragma once

#include "sivia/box.hpp"

namespace setloc {

// A box of the distances (r1, r2, r3) to beacons 1..3, in metres.
using DistanceBox = sivia::Box<3>;

}  // namespace setloc
