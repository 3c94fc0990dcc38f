// The setloc command: parses arguments, calls the library, prints.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli/exit_codes.hpp"
#include "cli/gdop_map.hpp"
#include "cli/help_topics.hpp"
#include "cli/import.hpp"
#include "cli/locate.hpp"
#include "cli/simulate2d.hpp"
#include "cli/study3d.hpp"
#include "cli/triangulate.hpp"
#include "setloc/interval.hpp"
#include "setloc/version.hpp"

namespace {

// The version and whether this build's floating-point assumptions hold: the
// guarantee rests on them (setloc::interval_self_check).
int print_version() {
  const char* why = nullptr;
  const bool ok = setloc::interval_self_check(&why);
  std::printf("setloc %s\n", setloc::version());
  if (ok) {
    std::printf(
        "rounding self-check: passed (outward rounding effective, no flush-to-zero, no excess "
        "precision)\n");
    return setloc::cli::kExitOk;
  }
  std::printf("rounding self-check: FAILED: %s (no result of this build can be trusted)\n", why);
  return setloc::cli::kExitInternal;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace setloc::cli;
  CLI::App app{
      "setloc: guaranteed localization of vehicles from beacon angles.\n"
      "Exit codes: 0 success, 2 unusable input or arguments, 3 resource limit hit\n"
      "(partial results printed, marked incomplete), 1 internal error.\n"
      "setloc help lists short help topics; the full description is docs/cli.md.",
      "setloc"};
  app.require_subcommand(1);
  app.option_defaults()->always_capture_default();
  int version_exit = kExitOk;
  app.add_flag_callback(
         "--version",
         [&version_exit] {
           version_exit = print_version();
           throw CLI::Success();
         },
         "Print the version and the result of the build's rounding self-check, then exit")
      ->trigger_on_parse();

  TriangulateOptions triangulate;
  CLI::App* triangulate_cmd = add_triangulate_command(app, &triangulate);
  LocateCommandOptions locate;
  CLI::App* locate_cmd = add_locate_command(app, &locate);
  ImportOptions import_options;
  CLI::App* import_cmd = add_import_command(app, &import_options);
  Simulate2dOptions simulate2d;
  CLI::App* simulate2d_cmd = add_simulate2d_command(app, &simulate2d);
  GdopOptions gdop;
  CLI::App* gdop_cmd = add_gdop_command(app, &gdop);
  Study3dOptions study3d;
  CLI::App* study3d_cmd = add_study3d_command(app, &study3d);
  HelpOptions help;
  CLI::App* help_cmd = add_help_command(app, &help);

  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      const int code = app.exit(e);
      return code == 0 ? version_exit : kExitBadInput;
    }
    const char* why = nullptr;
    if (!setloc::interval_self_check(&why)) {
      std::fprintf(stderr, "setloc: internal error: floating-point guarantee broken: %s\n", why);
      return kExitInternal;
    }
    if (triangulate_cmd->parsed()) return run_triangulate(triangulate);
    if (locate_cmd->parsed()) return run_locate(locate);
    if (import_cmd->parsed()) return run_import(import_options);
    if (simulate2d_cmd->parsed()) return run_simulate2d(simulate2d);
    if (gdop_cmd->parsed()) return run_gdop(gdop);
    if (study3d_cmd->parsed()) return run_study3d(study3d);
    if (help_cmd->parsed()) return run_help(help);
  } catch (const setloc::InvalidInput& e) {
    std::fprintf(stderr, "setloc: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "setloc: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
