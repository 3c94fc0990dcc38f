// Reads a `setloc locate` scene from JSON (docs/cli.md): every
// problem is an InvalidInput whose message starts with the JSON path of the
// offending value ("stops[1].measurements[2].azimuth_deg: expected a number").
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "setloc/scene.hpp"

namespace setloc::cli {

struct SceneInput {
  Scene scene;
  std::optional<double> epsilon;      // the scene's "epsilon", if given
  std::vector<std::string> warnings;  // unknown keys, ignored
};

// Parses text; nesting deeper than 64 levels and malformed UTF-8 are errors.
nlohmann::json parse_json_text(std::string_view text);

SceneInput scene_from_json(const nlohmann::json& j);

}  // namespace setloc::cli
