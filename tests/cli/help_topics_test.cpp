// `setloc help [TOPIC]`: the topics are listed, each prints a short text that
// points to docs/cli.md, and an unknown topic exits 2 naming the valid ones.
#include <gtest/gtest.h>

#include <string>

#include "run_command.hpp"

namespace setloc::testing {
namespace {

const char* const kTopics[] = {"locate", "scene", "output", "exit-codes", "references"};

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(HelpTopics, HelpAloneListsEveryTopic) {
  const auto r = run_setloc("help");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* t : kTopics) EXPECT_TRUE(has(r.out, std::string("  ") + t + " ")) << t;
  EXPECT_TRUE(has(r.out, "docs/cli.md")) << r.out;
}

TEST(HelpTopics, EveryTopicPrintsItsTextPointingToTheDocuments) {
  for (const char* t : kTopics) {
    const auto r = run_setloc(std::string("help ") + t);
    EXPECT_EQ(r.exit_code, 0) << t << ": " << r.err;
    EXPECT_GT(r.out.size(), 200u) << t;
    EXPECT_TRUE(has(r.out, "docs/")) << t << ":\n" << r.out;
  }
  EXPECT_TRUE(has(run_setloc("help references").out, "Pierlot & Van Droogenbroeck (2014)"));
  EXPECT_TRUE(has(run_setloc("help exit-codes").out, "3  a resource limit"));
}

// Topics are enumerated names, taken in any case like --method and --format.
TEST(HelpTopics, TopicsAreTakenInAnyCase) {
  for (const char* t : {"LOCATE", "Scene", "Exit-Codes"}) {
    const auto r = run_setloc(std::string("help ") + t);
    EXPECT_EQ(r.exit_code, 0) << t << ": " << r.err;
    EXPECT_FALSE(has(r.out, "where TOPIC is one of")) << t << ":\n" << r.out;
  }
  EXPECT_EQ(run_setloc("help LOCATE").out, run_setloc("help locate").out);
  EXPECT_EQ(run_setloc("help Scene").out, run_setloc("help scene").out);
}

TEST(HelpTopics, AnUnknownTopicExitsTwoListingTheTopics) {
  const auto r = run_setloc("help nonsense");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "'nonsense' is not one of {locate,scene,output,exit-codes,references}"))
      << r.err;
}

}  // namespace
}  // namespace setloc::testing
