// CSV recordings (docs/cli.md, "Instruments and recordings"): a header row
// naming the columns stop, hz, v and optionally odometry, point, time, in any
// order; one row per reading. A stop is a run of rows with the same stop
// value; odometry is the distance from the previous stop, the same on every
// row of a stop and empty at the first. hz and v are in the site's conventions.
#pragma once

#include <string>
#include <string_view>

#include "cli/recording.hpp"

namespace setloc::cli {

// Throws InvalidInput "FILE:LINE:COLUMN: why" for anything malformed.
Recording read_csv_recording(std::string_view text, const std::string& file);

}  // namespace setloc::cli
