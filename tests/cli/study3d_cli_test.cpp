// `setloc study3d` through the real command.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "run_command.hpp"

namespace setloc::testing {
namespace {

TEST(Study3dCli, WritesTheCsvsAndPlotsAndTheTruthIsAlwaysContained) {
  const std::string dir = scratch_path("study");
  const auto r = run_setloc("study3d --out " + dir + " --scenes 24 --stops 3 --seed 9");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f :
       {"scenes.csv", "summary.csv", "candidates.png", "stops.png", "error_vs_gdop.png"}) {
    EXPECT_FALSE(read_file(dir + "/" + f).empty()) << f;
  }
  const auto scenes = lines_of(read_file(dir + "/scenes.csv"));
  ASSERT_EQ(scenes.size(), 25u);
  EXPECT_EQ(scenes[0], "scene,status,covered,candidates_stop0,stops_used,pose_error_m,gdop,ms");
  for (std::size_t i = 1; i < scenes.size(); ++i)
    EXPECT_NE(scenes[i].find(",1,"), std::string::npos) << scenes[i];
  const auto summary = lines_of(read_file(dir + "/summary.csv"));
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[1].substr(0, 5), "24,1,") << "containment rate 1";
  EXPECT_NE(r.out.find("(100.0%)"), std::string::npos) << r.out;
}

TEST(Study3dCli, TheSameSeedGivesTheSameScenes) {
  const std::string a = scratch_path("a"), b = scratch_path("b");
  ASSERT_EQ(run_setloc("study3d --out " + a + " --scenes 8 --stops 2 --threads 1").exit_code, 0);
  ASSERT_EQ(run_setloc("study3d --out " + b + " --scenes 8 --stops 2 --threads 2").exit_code, 0);
  // All but the timing column agree.
  auto strip = [](const std::string& text) {
    std::string out;
    for (const auto& line : lines_of(text)) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  EXPECT_EQ(strip(read_file(a + "/scenes.csv")), strip(read_file(b + "/scenes.csv")));
}

// A whole number with a leading zero is decimal: CLI11 read --scenes 010 as octal, 8 scenes.
TEST(Study3dCli, ALeadingZeroIsNoOctal) {
  const std::string out = scratch_path("octal");
  ASSERT_EQ(run_setloc("study3d --out " + out + " --scenes 010 --threads 1").exit_code, 0);
  EXPECT_EQ(lines_of(read_file(out + "/scenes.csv")).size(), 11u);  // the header and 10 scenes
}

TEST(Study3dCli, BadArgumentsExitTwo) {
  EXPECT_EQ(run_setloc("study3d --scenes 5").exit_code, 2);  // no --out
  EXPECT_EQ(run_setloc("study3d --out /tmp/x --scenes 0").exit_code, 2);
  EXPECT_EQ(run_setloc("study3d --out /dev/null/sub --scenes 1").exit_code, 2);  // cannot create
  // A path longer than every beacon's range allows was drawn for ever (--stops 57 and up hung).
  const auto r = run_setloc("study3d --out " + scratch_path("long") + " --scenes 1 --stops 41");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--stops: '41' is out of range: the largest allowed is 40"),
            std::string::npos)
      << r.err;
}

// A CSV the disk cannot hold exits 2 naming it: the rows are buffered, so a small study's went
// unwritten with exit 0 before the close was checked.
TEST(Study3dCli, ACsvThatCannotBeWrittenExitsTwo) {
  for (const char* file : {"scenes.csv", "summary.csv"}) {
    const std::string dir = scratch_path(std::string("full_") + file);
    std::filesystem::create_directories(dir);
    std::filesystem::remove(dir + "/" + file);
    std::filesystem::create_symlink("/dev/full", dir + "/" + file);
    const auto r = run_setloc("study3d --out " + dir + " --scenes 2 --threads 1");
    EXPECT_EQ(r.exit_code, 2) << file << ": " << r.err;
    EXPECT_NE(r.err.find(dir + "/" + file + ": cannot write: No space left on device"),
              std::string::npos)
        << r.err;
  }
}

// Scenes a limit cut short are results marked incomplete: exit 3, as for locate.
TEST(Study3dCli, ScenesCutShortByALimitExitThree) {
  const std::string dir = scratch_path("study");
  const auto r = run_setloc("study3d --out " + dir +
                            " --scenes 1 --stops 1 --angle-error-arcsec 36000 --threads 1");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("1 of 1 scenes incomplete"), std::string::npos) << r.err;
  const auto scenes = lines_of(read_file(dir + "/scenes.csv"));
  ASSERT_EQ(scenes.size(), 2u);
  EXPECT_NE(scenes[1].find(",incomplete,"), std::string::npos) << scenes[1];
}

}  // namespace
}  // namespace setloc::testing
