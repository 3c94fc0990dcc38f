// `setloc help [TOPIC]`: short texts for a terminal, each pointing to
// docs/cli.md, the full description of the command.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace setloc::cli {

struct HelpOptions {
  std::string topic;  // empty: list the topics
};

CLI::App* add_help_command(CLI::App& app, HelpOptions* options);

// The text of a topic, named in any case; the list of topics for an empty one.
std::string help_text(const std::string& topic);

int run_help(const HelpOptions& options);

}  // namespace setloc::cli
