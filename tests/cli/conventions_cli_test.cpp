// Command-line conventions shared by every subcommand: enumerated options
// shown and checked by name, defaults in --help, --version with the build's
// rounding self-check.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "run_command.hpp"
#include "setloc/version.hpp"

namespace setloc::testing {
namespace {

const char* const kSubcommands[] = {"locate", "triangulate", "simulate2d", "gdop", "study3d"};

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct HelpPart {
  const char* subcommand;
  const char* part;
};

void expect_in_help(std::initializer_list<HelpPart> parts) {
  for (const HelpPart& p : parts) {
    const auto r = run_setloc(std::string(p.subcommand) + " --help");
    EXPECT_TRUE(has(r.out, p.part)) << p.subcommand << " --help lacks " << p.part << ":\n" << r.out;
  }
}

// The ranges docs/cli.md states are in --help too.
TEST(Conventions, OptionHelpGivesTheRangesOfTheDocuments) {
  expect_in_help({{"simulate2d", "zlib level of the PNGs, 0 to 9"},
                  {"gdop", "zlib level of the PNG, 0 to 9"},
                  {"gdop", "each from 2 to 8000"},
                  {"study3d", "Number of scenes, 1 to 10000000"},
                  {"study3d", "Stops per scene, 1 to 40"},
                  {"study3d", "Bound on azimuth and elevation errors, 0 to 36000"}});
}

TEST(Conventions, EnumeratedOptionsShowTheirNamesAndTheirDefault) {
  expect_in_help({{"locate", "--method {contract,bisect,hc4}=contract"},
                  {"locate", "--prediction {boxes,hull}=boxes"},
                  {"triangulate", "--method {ggt,total}=ggt"},
                  {"simulate2d", "--method {ggt,total}=ggt"},
                  {"gdop", "--model {range,bearing,triangulation} REQUIRED"},
                  {"gdop", "--quantity {gdop,position,heading}"}});
  for (const char* s : kSubcommands) {
    const auto r = run_setloc(std::string(s) + " --help");
    EXPECT_EQ(r.exit_code, 0) << s;
    EXPECT_FALSE(has(r.out, "ENUM")) << s << ":\n" << r.out;
    EXPECT_FALSE(has(r.out, "->")) << s << ":\n" << r.out;
  }
}

TEST(Conventions, AWrongNameExitsTwoListingTheValidNames) {
  struct Case {
    std::string args, message;
  };
  const Case cases[] = {
      {"locate --method foo -", "--method: 'foo' is not one of {contract,bisect,hc4}"},
      {"locate --prediction all -", "--prediction: 'all' is not one of {boxes,hull}"},
      {"triangulate --beacons 0,0,30,0,15,20 --method nope -",
       "--method: 'nope' is not one of {ggt,total}"},
      {"gdop --beacons 0,0,1,1 --model sonar --out x.png",
       "--model: 'sonar' is not one of {range,bearing,triangulation}"},
  };
  for (const Case& c : cases) {
    const auto r = run_setloc(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_TRUE(has(r.err, c.message)) << c.args << ": " << r.err;
    EXPECT_FALSE(has(r.err, "FAILED")) << r.err;
  }
}

TEST(Conventions, NamesMatchWithoutRegardToCase) {
  const std::string csv = "lambda1,lambda2,lambda3\n30,150,270\n";
  const auto lower = run_setloc("triangulate --beacons 0,0,30,0,15,20 --method total -", csv);
  const auto upper = run_setloc("triangulate --beacons 0,0,30,0,15,20 --method TOTAL -", csv);
  ASSERT_EQ(upper.exit_code, 0) << upper.err;
  EXPECT_EQ(upper.out, lower.out);
}

TEST(Conventions, EverySubcommandShowsItsDefaults) {
  expect_in_help({{"locate", "--max-boxes UINT:POSITIVE=1000000"},
                  {"locate", "--deadline FLOAT:POSITIVE=120"},
                  {"simulate2d", "--step FLOAT=0.1"},
                  {"study3d", "=200"},
                  {"gdop", "--sigma-deg FLOAT:POSITIVE=1"}});
  for (const char* s : kSubcommands) {
    EXPECT_TRUE(has(run_setloc(std::string(s) + " --help").out, "--threads INT:NONNEGATIVE=0"))
        << s;
  }
}

TEST(Conventions, VersionPrintsTheVersionAndTheRoundingSelfCheck) {
  const auto r = run_setloc("--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, std::string("setloc ") + setloc::version() + "\n")) << r.out;
  EXPECT_TRUE(has(r.out, "rounding self-check: passed")) << r.out;
}

TEST(Conventions, VersionTakesNoOtherArgument) {
  for (const char* extra : {"extra", "locate", "--help", "--version"}) {
    const auto r = run_setloc(std::string("--version ") + extra);
    EXPECT_EQ(r.exit_code, 2) << extra;
    EXPECT_TRUE(has(r.err, "--version takes no other argument")) << r.err;
    EXPECT_EQ(r.out, "") << extra;
  }
}

}  // namespace
}  // namespace setloc::testing
