// `setloc import`: a Leica GSI or CSV recording and a site file (every scene
// key but stops) to a scene (docs/cli.md, "setloc import"); also the
// recording half of `setloc locate --site`.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace CLI {
class App;
}

namespace setloc::cli {

enum class RecordingFormat { kFromName, kGsi, kCsv };

struct RecordingOptions {
  std::string site;  // SITE.json
  RecordingFormat format = RecordingFormat::kFromName;
  int per_stop = 0;      // GSI: measurements per stop (0: code and station blocks)
  std::string odometry;  // "D1,D2,...": odometry of stops 1, 2, ...
};

struct ImportOptions {
  RecordingOptions recording;
  std::string input = "-";
};

// Adds --site, --format, --per-stop and --odometry to a subcommand.
void add_recording_options(CLI::App* cmd, RecordingOptions* o, bool site_required);

// The scene JSON of the recording named input (- for standard input). Throws
// InvalidInput: FILE:LINE:COLUMN for the recording, the site's JSON path for the site.
nlohmann::json import_recording(const RecordingOptions& options, const std::string& input,
                                std::vector<std::string>* warnings);

CLI::App* add_import_command(CLI::App& app, ImportOptions* options);
int run_import(const ImportOptions& options);

}  // namespace setloc::cli
