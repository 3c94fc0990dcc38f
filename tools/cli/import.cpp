#include "cli/import.hpp"

#include <cstdio>
#include <string_view>

#include <CLI/CLI.hpp>
#include <climits>
#include <nlohmann/json.hpp>

#include "cli/choice.hpp"
#include "cli/common.hpp"
#include "cli/exit_codes.hpp"
#include "cli/gsi.hpp"
#include "cli/recording.hpp"
#include "cli/recording_csv.hpp"
#include "cli/scene_json.hpp"
#include "setloc/error.hpp"

namespace setloc::cli {
namespace {

constexpr std::size_t kMaxBytes = std::size_t{64} << 20;

std::string read_all(const std::string& name) {
  FilePtr in = open_input(name);
  std::string text;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, in.get())) > 0) {
    text.append(buf, n);
    if (text.size() > kMaxBytes) throw InvalidInput(display_name(name) + ": larger than 64 MiB");
  }
  return text;
}

std::string lower_extension(const std::string& name) {
  const std::size_t dot = name.rfind('.');
  if (dot == std::string::npos || name.find('/', dot) != std::string::npos) return "";
  std::string e = name.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return e;
}

}  // namespace

void add_recording_options(CLI::App* cmd, RecordingOptions* o, bool site_required) {
  auto* site = cmd->add_option("--site", o->site,
                               "Site file (JSON): every scene key but stops: beacons, range, "
                               "angles, angle_sigma or angle_error_arcsec, odometry_error, ...");
  if (site_required) site->required();
  add_choice(cmd, "--format", &o->format,
             {{"gsi", RecordingFormat::kGsi}, {"csv", RecordingFormat::kCsv}},
             "gsi (Leica GSI-8/GSI-16) or csv; default: from the recording's extension (.gsi, "
             ".gsi8, .gsi16, .csv)");
  cmd->add_option("--per-stop", o->per_stop,
                  "GSI: this many measurements make a stop (default: a stop begins at each code "
                  "block 41 and each station block 84-86)")
      ->transform(whole_number(1, INT_MAX, "must be a positive whole number"))
      ->default_str("");
  cmd->add_option("--odometry", o->odometry,
                  "D1,D2,...: the distance travelled before stop 1, 2, ... (metres), when the "
                  "recording does not give it")
      // Given empty, it was taken as not given.
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            return text.empty() ? "empty: give the distances D1,D2,... (metres)" : "";
          },
          "", "non-empty list"));
}

nlohmann::json import_recording(const RecordingOptions& o, const std::string& input,
                                std::vector<std::string>* warnings) {
  const std::string name = display_name(input);
  RecordingFormat format = o.format;
  if (format == RecordingFormat::kFromName) {
    // A recording that cannot be read is said as such first (a directory, a missing file), not
    // as a name without a format. Looked at, not opened: a named pipe opened twice loses its
    // writer's data and then waits for a writer that is gone.
    check_input_file(input);
    const std::string e = lower_extension(input);
    if (e == "gsi" || e == "gsi8" || e == "gsi16") {
      format = RecordingFormat::kGsi;
    } else if (e == "csv") {
      format = RecordingFormat::kCsv;
    } else {
      throw InvalidInput(name + ": cannot tell the format from the name; give --format gsi|csv");
    }
  }
  if (o.per_stop > 0 && format != RecordingFormat::kGsi)
    throw InvalidInput("--per-stop: only for GSI recordings");
  nlohmann::json site;
  const std::string site_text = read_all(o.site);  // its errors name the file
  try {
    site = parse_json_text(site_text);
  } catch (const InvalidInput& e) {
    throw InvalidInput(display_name(o.site) + ": " + e.what());
  }
  const std::string text = read_all(input);
  const Recording rec = format == RecordingFormat::kGsi
                            ? read_gsi(text, name, GsiOptions{o.per_stop})
                            : read_csv_recording(text, name);
  for (const auto& w : rec.warnings) warnings->push_back("warning: " + w);
  std::vector<double> odometry;
  if (!o.odometry.empty()) odometry = parse_number_list(o.odometry, "--odometry");
  for (std::size_t i = 0; i < odometry.size(); ++i) {
    if (!(odometry[i] >= 0.0)) {
      throw InvalidInput("--odometry: item " + std::to_string(i + 1) + " (before stop " +
                         std::to_string(i + 1) +
                         ") is negative: must be >= 0 (the distance travelled along the previous "
                         "sensor axis)");
    }
  }
  nlohmann::json scene;
  try {
    scene = scene_of_recording(site, rec, name, o.odometry.empty() ? nullptr : &odometry);
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    throw InvalidInput(what.rfind("site: ", 0) == 0 ? display_name(o.site) + what.substr(4) : what);
  }
  try {
    const SceneInput in = scene_from_json(scene);
    for (const auto& w : in.warnings)
      warnings->push_back("warning: " + display_name(o.site) + ": " + w);
  } catch (const InvalidInput& e) {
    // A check on a value of the recording (a DMS angle's minutes, ...) names its place there.
    // The scene's messages begin with the JSON path.
    const std::string what = e.what();
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) {
      const std::string place = recording_place(rec, what.substr(0, colon));
      if (!place.empty()) throw InvalidInput(place + what.substr(colon));
    }
    throw InvalidInput(display_name(o.site) + " with " + name + ": " + what);
  }
  return scene;
}

CLI::App* add_import_command(CLI::App& app, ImportOptions* o) {
  auto* cmd = app.add_subcommand(
      "import",
      "Turn an instrument's recording into a scene: a Leica GSI-8/GSI-16 file (words 11, 21,\n"
      "22, 31, 41-42, 81-86; angle unit codes 2 gon, 3 degrees, 4 DDD.MMSSs, 5 mil) or a CSV\n"
      "log (stop,hz,v and optional odometry,point,time), with a site file for the rest.\n"
      "The scene goes to standard output; malformed input: FILE:LINE:COLUMN: reason, exit 2.\n"
      "Full description: docs/cli.md (setloc import).");
  add_recording_options(cmd, &o->recording, true);
  cmd->add_option("input", o->input, "The recording (.gsi or .csv), or - for standard input")
      ->check(non_empty_name());
  return cmd;
}

int run_import(const ImportOptions& o) {
  std::vector<std::string> warnings;
  nlohmann::json scene;
  try {
    scene = import_recording(o.recording, o.input, &warnings);
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "%s\n", e.what());  // FILE:LINE:COLUMN: reason, as the contract has it
    return kExitBadInput;
  }
  for (const auto& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
  const std::string out = scene.dump(2) + "\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
  return kExitOk;
}

}  // namespace setloc::cli
