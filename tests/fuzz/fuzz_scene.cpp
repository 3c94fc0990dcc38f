// The scene reader of `setloc locate` and, for scenes it accepts, a short
// localization with a small box limit: bad JSON must be an InvalidInput with a
// path, never a crash, a hang or unbounded memory.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.hpp"
#include "cli/locate.hpp"
#include "cli/scene_json.hpp"
#include "setloc/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const setloc::cli::SceneInput in =
        setloc::cli::scene_from_json(setloc::cli::parse_json_text(text));
    setloc::LocateOptions o;
    o.threads = 1;
    o.max_boxes = 2000;
    o.deadline_seconds = 1.0;
    o.epsilon = in.epsilon.value_or(0.1);
    if (o.epsilon < 1e-3) o.epsilon = 1e-3;
    const setloc::LocateResult r = setloc::locate(in.scene, o);
    (void)setloc::cli::result_to_json(in.scene, r).dump();
  } catch (const setloc::InvalidInput&) {
  }
  return 0;
}
