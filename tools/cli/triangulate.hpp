// `setloc triangulate`: planar three-beacon fixes for a CSV of bearings
// (docs/cli.md). Streams in bounded memory, parallel over chunks of
// rows, output rows in input order, one per input row.
#pragma once

#include <array>
#include <cstdio>
#include <span>
#include <string>
#include <utility>

#include "setloc/planar/fix.hpp"

namespace CLI {
class App;
}

namespace setloc::cli {

using PlanarMethod = planar::Method;

struct TriangulateOptions {
  planar::Beacons beacons{};
  PlanarMethod method = PlanarMethod::kGgt;
  int threads = 0;          // 0: all cores
  std::string input = "-";  // file name, or "-" for standard input
  // Rows whose bearings no pose gives (the fix sees a beacon half a turn off): `ok` with a
  // warning on standard error (false, the default), or `invalid` without a fix (true).
  bool inconsistent_invalid = false;
};

// The names of --inconsistent's choices (inconsistent_invalid), for the command and the Python
// module.
inline constexpr std::pair<const char*, bool> kInconsistentNames[] = {{"ok", false},
                                                                      {"invalid", true}};

// The command's conventions for one row: bearings in degrees (any finite value, taken modulo
// 360) to radians, and a fix's heading back to degrees in (-180, 180].
planar::Bearings bearings_from_degrees(const std::array<double, 3>& degrees);
double heading_degrees(const planar::Fix& fix);

// Fixes for every row of bearings, by the chosen method.
void solve_fixes(PlanarMethod method, const planar::Beacons& beacons,
                 std::span<const planar::Bearings> bearings, std::span<planar::Fix> fixes);

// Adds the subcommand; the returned App is parsed into *options.
CLI::App* add_triangulate_command(CLI::App& app, TriangulateOptions* options);

// Runs on open streams; input_name names the input in messages. Returns the
// exit code. Throws InvalidInput for unusable input (missing column, ...).
int triangulate_stream(const TriangulateOptions& options, std::FILE* in,
                       const std::string& input_name, std::FILE* out, std::FILE* err);

int run_triangulate(const TriangulateOptions& options);

}  // namespace setloc::cli
