// What the recording fuzz targets share: a recording that reads without an
// InvalidInput is made into a scene with a fixed site and read back as one, so
// that the readers, the scene writer and the conventions all see the bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.hpp"
#include "cli/recording.hpp"
#include "cli/scene_json.hpp"
#include "setloc/error.hpp"

namespace setloc::fuzz {

inline void scene_of(const cli::Recording& recording, int variant) {
  nlohmann::json site = {{"beacons", {{0.0, 0.0, 0.5}, {32.0, 6.0, 2.5}, {9.0, 27.0, 1.2}}},
                         {"range", {1.0, 200.0}},
                         {"angle_sigma", {{"hz", 1.0}, {"v", 1.0}, {"unit", "mgon"}}},
                         {"odometry_error", 0.01},
                         {"angles",
                          {{"horizontal", variant & 1 ? "cw" : "ccw"},
                           {"vertical", variant & 2 ? "zenith" : "elevation"},
                           {"hz_zero", variant & 4 ? 12.345 : 0.0}}}};
  if (!recording.unit) {
    static const char* const kUnits[] = {"deg", "gon", "rad", "mil", "dms"};
    site["angles"]["unit"] = kUnits[(variant >> 3) % 5];
  }
  try {
    const nlohmann::json scene = cli::scene_of_recording(site, recording, "fuzz");
    cli::scene_from_json(cli::parse_json_text(scene.dump()));
  } catch (const InvalidInput&) {
  }
}

}  // namespace setloc::fuzz
