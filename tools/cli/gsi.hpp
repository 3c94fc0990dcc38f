// Leica GSI-8 and GSI-16 recordings (Leica TPS1100 User Manual, "Data
// format"; docs/cli.md, "Instruments and recordings"). A block is one line of
// words separated by blanks; a GSI-16 block starts with '*'. A word is 15
// (GSI-8) or 23 (GSI-16) characters: the word index (2 digits), four
// information characters whose last is the unit code, a sign, the data.
// Used: 11 point number, 21 Hz, 22 V, 31 slope distance, 41 code block (with
// 42, the odometry), 81-83 target and 84-86 station coordinates.
#pragma once

#include <string>
#include <string_view>

#include "cli/recording.hpp"

namespace setloc::cli {

struct GsiOptions {
  // Measurements per stop; 0: a stop begins at each code block (41) or
  // station block (84-86), and at the file's first measurement.
  int per_stop = 0;
};

// Throws InvalidInput "FILE:LINE:COLUMN: why" for anything malformed.
Recording read_gsi(std::string_view text, const std::string& file, const GsiOptions& options);

}  // namespace setloc::cli
