// `setloc locate`: guaranteed 3-D initial pose of a scene (or, with --jsonl,
// of one scene per line), as JSON (docs/cli.md).
#pragma once

#include <cstdio>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "cli/import.hpp"
#include "setloc/locate/locate.hpp"

namespace CLI {
class App;
}

namespace setloc::cli {

struct LocateCommandOptions {
  LocateOptions engine;
  std::optional<double> epsilon;  // --epsilon, overrides the scene's
  bool jsonl = false;
  bool json = false;     // --json: the JSON on standard output even on a terminal
  bool summary = false;  // --summary: the summary even when standard output is piped
  bool compact = false;  // --compact: the JSON on one line
  std::string output;    // --output FILE: the JSON goes there
  std::string input = "-";
  std::string picture;         // --picture FILE.svg
  RecordingOptions recording;  // --site: the input is a GSI or CSV recording
};

// What goes to standard output: the summary for a person, the JSON, or
// nothing (the JSON went to --output). Piped, without --summary or --output,
// it is the JSON, as the contract fixes.
struct LocateOutput {
  bool summary_on_stdout = false;
  bool json_on_stdout = false;
};
LocateOutput choose_output(const LocateCommandOptions& options, bool stdout_is_terminal);

CLI::App* add_locate_command(CLI::App& app, LocateCommandOptions* options);

// The contract's output object.
nlohmann::json result_to_json(const LocateResult& result);
// The same with what the output says of the scene: the angle bounds used, the beacon errors.
nlohmann::json result_to_json(const Scene& scene, const LocateResult& result);

int run_locate(const LocateCommandOptions& options);

}  // namespace setloc::cli
