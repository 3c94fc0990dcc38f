#include "cli/progress_line.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

namespace setloc::cli {
namespace {

std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s.push_back(static_cast<char>(c));
  return s;
}

TEST(ProgressLine, SaysTheStopAndWithManyBeaconsTheTriplesSearched) {
  EXPECT_EQ(ProgressLine::text({0, 3, 0, 0}, 2.7), "setloc locate: stop 1 of 3, 2 s");
  EXPECT_EQ(ProgressLine::text({1, 4, 1234, 37820}, 12.0),
            "setloc locate: stop 2 of 4, 1234 of 37820 beacon triples (3%), 12 s");
  EXPECT_EQ(ProgressLine::text({0, 1, 56, 56}, 0.0),
            "setloc locate: stop 1 of 1, 56 of 56 beacon triples (100%), 0 s");
  // Counts beyond their totals are held to them.
  EXPECT_EQ(ProgressLine::text({0, 0, 70, 56}, 1.0),
            "setloc locate: stop 1 of 1, 56 of 56 beacon triples (100%), 1 s");
}

TEST(ProgressLine, WritesNothingBeforeItsDelayAndClearsWhatItWrote) {
  std::FILE* quiet = std::tmpfile();
  ASSERT_NE(quiet, nullptr);
  {
    ProgressLine line(quiet, std::chrono::hours(1));
    line.update({0, 2, 0, 0});
    line.finish();
  }
  EXPECT_EQ(contents(quiet), "") << "a run shorter than the delay shows no line";
  std::fclose(quiet);

  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine line(f, std::chrono::seconds(0), std::chrono::seconds(0));
    line.update({1, 4, 12345, 37820});
    line.update({2, 4, 0, 0});  // shorter: padded over the longer line
    line.finish();
    line.finish();  // once only
  }
  const std::string a = "setloc locate: stop 2 of 4, 12345 of 37820 beacon triples (32%), 0 s";
  const std::string b = "setloc locate: stop 3 of 4, 0 s";
  EXPECT_EQ(contents(f), "\r" + a + "\r" + b + std::string(a.size() - b.size(), ' ') + "\r" +
                             std::string(a.size(), ' ') + "\r");
  std::fclose(f);
}

// The ticker rewrites the line from a thread of its own, so that it moves while the engine reports
// nothing (a long stop with three beacons); no report, no line; stop() clears it.
TEST(ProgressTicker, KeepsTheLineMovingBetweenReportsAndClearsItAtTheEnd) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressTicker quiet(f, std::chrono::seconds(0), std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(40));
  }
  EXPECT_EQ(contents(f), "") << "nothing reported, nothing shown";
  {
    ProgressTicker ticker(f, std::chrono::seconds(0), std::chrono::milliseconds(5));
    ticker.report({0, 2, 0, 0});
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // 60 intervals: a busy host too
    ticker.stop();
    ticker.stop();  // once only
  }
  const std::string out = contents(f);
  const std::string line = "\rsetloc locate: stop 1 of 2, 0 s";
  std::size_t writes = 0;
  for (std::size_t at = out.find(line); at != std::string::npos; at = out.find(line, at + 1))
    ++writes;
  EXPECT_GE(writes, 2u) << "rewritten without a new report: " << out;
  EXPECT_EQ(out.substr(out.size() - line.size() - 1),
            "\r" + std::string(line.size() - 1, ' ') + "\r");
  std::fclose(f);
}

}  // namespace
}  // namespace setloc::cli
