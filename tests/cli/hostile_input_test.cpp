// Hostile inputs through the real command: each gets the documented exit code
// and a message naming where the problem is; nothing crashes, hangs or eats
// memory.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

namespace setloc::testing {
namespace {

using nlohmann::json;

const std::string kBeacons = "--beacons 0,0,10,0,5,8";

json example() {
  return json::parse(read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_stop0.json"));
}

// Results that cannot reach standard output (a full disk, a closed descriptor) are not lost
// with exit 0: exit 2 and a message, as for an --output FILE that cannot be written.
TEST(HostileOutput, ResultsThatCannotBeWrittenExitTwo) {
  const std::string source = SETLOC_SOURCE_DIR;
  const std::string scenes = scratch_path("scenes.jsonl");
  const std::string scene = example().dump();
  write_file(scenes, scene + "\n" + scene + "\n" + scene + "\n");
  const std::string commands[] = {
      "triangulate --threads 1 " + kBeacons + " " + source + "/examples/triangulate.csv",
      "locate --threads 1 --json " + source + "/examples/paper001_scene.json",
      "locate --threads 1 --jsonl " + scenes,
      "gdop --beacons 0,0,10,0,5,8 --model range --size 20,20 --out " + scratch_path("g.png"),
      "--version",
      "locate --help",
  };
  const std::string err = scratch_path("stderr");
  for (const std::string& c : commands) {
    for (const char* sink : {">/dev/full", ">&-"}) {
      const std::string cmd = std::string(SETLOC_BINARY) + " " + c + " " + sink + " 2>" + err;
      const int status = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(status)) << c << " " << sink;
      EXPECT_EQ(WEXITSTATUS(status), 2) << c << " " << sink;
      EXPECT_NE(read_file(err).find("setloc: standard output: cannot write the results"),
                std::string::npos)
          << c << " " << sink << ": " << read_file(err);
    }
  }
}

// A closed standard output must not become the first file the command opens: simulate2d then
// wrote its summary twice into summary.csv and exited 0.
TEST(HostileOutput, AClosedStandardOutputIsNotTheFirstFileOpened) {
  const std::string dir = scratch_path("closed_stdout");
  const std::string err = scratch_path("closed_stdout.err");
  const std::string cmd = std::string(SETLOC_BINARY) + " simulate2d --threads 1 --step 50 --out " +
                          dir + " >&- 2>" + err;
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << read_file(err);
  EXPECT_NE(read_file(err).find("setloc: standard output: cannot write the results"),
            std::string::npos)
      << read_file(err);
  const auto rows = lines_of(read_file(dir + "/summary.csv"));
  EXPECT_EQ(rows.size(), 6u) << "the header and one row per configuration, once";
}

// Runs setloc with args under an address-space limit of kb kilobytes, standard output and error
// to the files out and err; the wait status.
int run_limited(const std::string& args, int kb, const std::string& out, const std::string& err) {
  const std::string cmd = "bash -c 'ulimit -v " + std::to_string(kb) + "; exec " +
                          std::string(SETLOC_BINARY) + " " + args + "' >" + out + " 2>" + err;
  return std::system(cmd.c_str());
}

// Under an address-space limit a command may find no room for a thread's stack (TBB then throws
// from inside its scheduler) or for the figures module: a resource limit,
// exit 3 with its reason, never an abort (exit 134) or an internal error (exit 1).
TEST(HostileResources, NoRoomForAThreadOrTheFiguresModuleIsAResourceLimit) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  const std::string source = SETLOC_SOURCE_DIR;
  const std::string out = scratch_path("limit.out"), err = scratch_path("limit.err");
  const std::string commands[] = {
      "triangulate --threads 1 " + kBeacons + " " + source + "/examples/triangulate.csv",
      "triangulate " + kBeacons + " " + source + "/examples/triangulate.csv",
      "gdop --threads 1 --beacons 0,0,10,0,5,8 --model range --size 20,20 --out " +
          scratch_path("limit.png"),
      "simulate2d --step 50 --out " + scratch_path("limit_sim"),
      "locate --threads 1 --picture " + scratch_path("limit.svg") + " " + source +
          "/examples/paper001_scene.json",
  };
  int limited_runs = 0;
  for (const std::string& c : commands) {
    for (int kb = 10000; kb <= 40000; kb += 2500) {
      const int status = run_limited(c, kb, out, err);
      ASSERT_TRUE(WIFEXITED(status)) << c << " at " << kb << " kB: killed by a signal";
      const int code = WEXITSTATUS(status);
      EXPECT_TRUE(code == 0 || code == 3)
          << c << " at " << kb << " kB: exit " << code << ": " << read_file(err);
      if (code == 3) {
        ++limited_runs;
        EXPECT_NE(read_file(err).find("out of memory"), std::string::npos)
            << c << " at " << kb << " kB: " << read_file(err);
      }
    }
  }
  EXPECT_GT(limited_runs, 0) << "no limit was tight enough to test anything";
}

// With --threads 1 no command starts a thread of TBB's: it started one even then for a pipeline
// or a parallel loop, and under 14-18 MB of address space triangulate and locate --jsonl wrote
// every result and then exited 3 ("cannot start a thread").
TEST(HostileResources, OneThreadStartsNoThread) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  const std::string source = SETLOC_SOURCE_DIR;
  const std::string scenes = scratch_path("scenes.jsonl");
  write_file(scenes,
             json::parse(read_file(source + "/examples/paper001_scene.json")).dump() + "\n");
  const std::string out = scratch_path("one.out"), err = scratch_path("one.err");
  const std::string commands[] = {
      "triangulate --threads 1 " + kBeacons + " " + source + "/examples/triangulate.csv",
      "locate --threads 1 --jsonl " + scenes,
      "locate --threads 1 " + source + "/examples/paper001_scene.json",
      "gdop --threads 1 --beacons 0,0,10,0,5,8 --model range --size 20,20 --out " +
          scratch_path("one.png"),
      "simulate2d --threads 1 --step 50 --out " + scratch_path("one_sim"),
      "study3d --threads 1 --scenes 2 --out " + scratch_path("one_study"),
  };
  int complete_runs = 0;
  for (const std::string& c : commands) {
    for (int kb = 10000; kb <= 40000; kb += 2000) {
      const int status = run_limited(c, kb, out, err);
      ASSERT_TRUE(WIFEXITED(status)) << c << " at " << kb << " kB: killed by a signal";
      EXPECT_EQ(read_file(err).find("cannot start a thread"), std::string::npos)
          << c << " at " << kb << " kB: " << read_file(err);
      if (WEXITSTATUS(status) == 0) ++complete_runs;
    }
  }
  EXPECT_GT(complete_runs, 0) << "no limit was loose enough to run anything";
}

// A batch on two threads under an address-space limit writes every line in its place, each
// complete (the same as without a limit) or incomplete (exit 0 or 3), from just above where the
// command can start at all. On two threads, with
// 20 scenes of scripts/seeded_scenes.py --count 20 --seed 5 --stops 4 --bound-arcsec 300:
// - at 40 MB, 19 of the 20 lines were lost ("setloc: out of memory"): a thread whose malloc arena
//   finds no room for its 64 MiB reservation takes every allocation from the system, one mapping
//   each; under a limit the threads now share one arena;
// - at 14-19 MB, every line was lost ("cannot start a thread"): the pipeline now goes on on the
//   calling thread with the lines read and not written;
// - a result whose text found no room ended the run in std::terminate (a JSON value's destructor
//   allocates, and failed while the first failure unwound): a reserve is now freed for the
//   unwinding, and a line that finds no room for its result is written from text that needs none.
TEST(HostileResources, ABatchOnTwoThreadsUnderAMemoryLimitLosesNoLine) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  const std::string scenes =
      std::string(SETLOC_SOURCE_DIR) + "/tests/cli/data/seeded_300arcsec.jsonl";
  const auto inputs = lines_of(read_file(scenes));
  ASSERT_EQ(inputs.size(), 20u);
  const std::string args = "locate --jsonl --compact --all-stops ";
  // Each line without its timings: what a complete line must equal.
  const auto without_stats = [](const std::string& line) {
    json j = json::parse(line);
    j.erase("stats");
    return j.dump();
  };
  const auto reference = run_setloc(args + "--threads 1 " + scenes);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const auto expected = lines_of(reference.out);
  ASSERT_EQ(expected.size(), inputs.size());
  const std::string out = scratch_path("batch.out"), err = scratch_path("batch.err");
  // Where the command can start at all on this build (its libraries and mappings set it): the
  // first scene alone, one thread.
  const std::string first = scratch_path("first.jsonl");
  write_file(first, inputs[0] + "\n");
  int floor_kb = 0;
  for (int kb = 6000; kb <= 40000 && floor_kb == 0; kb += 500) {
    const int status = run_limited(args + "--threads 1 " + first, kb, out, err);
    if (WIFEXITED(status) && WEXITSTATUS(status) != 2 && lines_of(read_file(out)).size() == 1)
      floor_kb = kb;
  }
  ASSERT_GT(floor_kb, 0) << "the first scene did not run within 40 MB";
  int complete_runs = 0, limited_lines = 0;
  for (const int above : {1000, 2000, 3000, 4000, 6000, 10000, 20000, 40000, 80000}) {
    const int kb = floor_kb + above;
    const int status = run_limited(args + "--threads 2 " + scenes, kb, out, err);
    ASSERT_TRUE(WIFEXITED(status)) << kb << " kB: killed by a signal";
    const int code = WEXITSTATUS(status);
    EXPECT_TRUE(code == 0 || code == 3) << kb << " kB: exit " << code << ": " << read_file(err);
    EXPECT_EQ(read_file(err).find("setloc: out of memory"), std::string::npos)
        << kb << " kB: " << read_file(err);
    const auto lines = lines_of(read_file(out));
    ASSERT_EQ(lines.size(), inputs.size()) << kb << " kB: " << read_file(err);
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::string status_of = json::parse(lines[k]).at("status");
      if (status_of == "incomplete") {
        ++limited_lines;
        continue;
      }
      // A complete line is the scene's own, in its place.
      EXPECT_EQ(without_stats(lines[k]), without_stats(expected[k])) << kb << " kB, line " << k;
    }
    complete_runs += code == 0;
  }
  EXPECT_GT(complete_runs, 0) << "no limit was loose enough to run the batch";
  EXPECT_GT(limited_lines, 0) << "no limit was tight enough to cut a scene short";
}

// Standard input that cannot be read (a directory, a closed descriptor) is said, exit 2: with
// --jsonl it was taken as the end of an empty batch (exit 0, no output, no message).
TEST(HostileInput, StandardInputThatCannotBeReadIsSaid) {
  const std::string err = scratch_path("unreadable.err");
  const std::string dir = SETLOC_SOURCE_DIR;
  const std::string commands[] = {"locate --threads 1 --jsonl -", "locate --threads 1 -",
                                  "triangulate " + kBeacons};
  const std::string redirects[] = {"<" + dir, "<&-"};
  for (const std::string& args : commands) {
    for (const std::string& redirect : redirects) {
      const std::string cmd =
          std::string(SETLOC_BINARY) + " " + args + " " + redirect + " >/dev/null 2>" + err;
      const int status = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(status)) << cmd;
      EXPECT_EQ(WEXITSTATUS(status), 2) << cmd << ": " << read_file(err);
      EXPECT_NE(read_file(err).find("read error"), std::string::npos)
          << cmd << ": " << read_file(err);
    }
  }
}

TEST(HostileCsv, AnEmptyFileIsUnusable) {
  const std::string path = scratch_path("empty.csv");
  write_file(path, "");
  const auto r = run_setloc("triangulate " + kBeacons + " " + path);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(path + ": empty input"), std::string::npos) << r.err;
}

TEST(HostileCsv, AVeryLongLineIsAnInvalidRowAndTheRestIsKept) {
  std::string csv = "id,lambda1,lambda2,lambda3\n1,10,130,250\n2," + std::string(3 << 20, '7') +
                    ",1,2\n3,10,130,250\n";
  const auto r = run_setloc("triangulate " + kBeacons, csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[2], ",,,,invalid");
  EXPECT_NE(r.err.find("line 3: line longer than"), std::string::npos) << r.err;
  EXPECT_EQ(lines[3].substr(0, 2), "3,");
}

// The line limit is 1 MiB wherever the line lies: a block read past the limit brought a longer
// line's end with it, so lines up to about 1 MiB + 64 KiB were taken or refused by what came
// before.
TEST(HostileCsv, TheLineLimitIsTheSameWhereverTheLineLies) {
  constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;  // as docs/cli.md states it
  const std::string tail = ",10,130,250";
  // The limit is on the line without its end, "\n" or "\r\n" (the \r was counted).
  for (const std::string eol : {"\n", "\r\n"}) {
    for (const std::size_t before : {std::size_t{0}, std::size_t{125}, std::size_t{5000}}) {
      for (const std::size_t length : {kMaxLineBytes - 1, kMaxLineBytes, kMaxLineBytes + 1,
                                       kMaxLineBytes + 1000, kMaxLineBytes + 60000}) {
        const std::string what = std::to_string(eol.size()) + " " + std::to_string(before) + " " +
                                 std::to_string(length);
        std::string csv = "id,lambda1,lambda2,lambda3" + eol;
        for (std::size_t i = 0; i < before; ++i) csv += "s,10,130,250" + eol;
        csv += std::string(length - tail.size(), 'x') + tail + eol;
        csv += "after,10,130,250" + eol;
        const auto r = run_setloc("triangulate --threads 1 " + kBeacons, csv);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const auto lines = lines_of(r.out);
        ASSERT_EQ(lines.size(), before + 3) << what;
        const std::string& row = lines[before + 1];
        const bool refused = length > kMaxLineBytes;
        EXPECT_EQ(row.substr(row.size() - 7) == "invalid", refused) << what;
        EXPECT_EQ(r.err.find("line " + std::to_string(before + 2) + ": line longer than") !=
                      std::string::npos,
                  refused)
            << what;
        EXPECT_EQ(lines.back().substr(0, 6), "after,") << what;
      }
    }
  }
}

// A message quotes a long field by its beginning and length: a 500 000-digit number gave a
// 500 KB line of standard error.
TEST(HostileCsv, AMessageQuotesALongFieldByItsBeginning) {
  const std::string digits(500000, '7');
  const auto r = run_setloc("triangulate --threads 1 " + kBeacons,
                            "lambda1,lambda2,lambda3\n" + digits + "x,130,250\n");
  ASSERT_EQ(r.exit_code, 0) << r.err.substr(0, 200);
  EXPECT_LT(r.err.size(), 200u) << r.err.substr(0, 200);
  EXPECT_NE(r.err.find("lambda1 is not a number: '" + digits.substr(0, 48) + "... (500001 bytes)'"),
            std::string::npos)
      << r.err.substr(0, 200);
}

TEST(HostileCsv, NanInfAndHugeValuesAreHandledRowByRow) {
  const auto r = run_setloc(
      "triangulate " + kBeacons,
      "lambda1,lambda2,lambda3\nnan,1,2\ninf,1,2\n-inf,1,2\n1e308,1e308,-1e308\n1e400,1,2\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 6u);
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(lines[i], ",,,invalid") << i;
  EXPECT_NE(lines[4].find(','), std::string::npos);  // 1e308 is a real angle (mod 360)
  EXPECT_EQ(lines[5], ",,,invalid");
  EXPECT_NE(r.err.find("line 2: lambda1 is not finite"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 6: lambda1 is out of range (beyond the largest double): '1e400'"),
            std::string::npos)
      << r.err;
}

TEST(HostileCsv, InvalidUtf8IsCopiedInPassthroughAndRejectedInNumbers) {
  const std::string bad = "\xff\xfe\xc3";
  const auto r = run_setloc("triangulate " + kBeacons, "id,lambda1,lambda2,lambda3\n" + bad +
                                                           ",10,130,250\n1," + bad + ",2,3\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[1].substr(0, 3), bad);
  EXPECT_EQ(lines[2], "1,,,,invalid");
}

TEST(HostileJson, DeeplyNestedJsonIsRejectedWithoutOverflowingTheStack) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  const auto r = run_setloc("locate -", deep);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 1, column 65: nesting deeper than 64"), std::string::npos) << r.err;
  // Brackets inside strings are not nesting.
  json j = example();
  j["note"] = std::string(200, '[');
  EXPECT_NE(run_setloc("locate -", j.dump()).err.find("unknown key"), std::string::npos);
}

// A key written twice in one object is refused with its place (the parser would keep the last
// value silently); the same key in different objects, and a key-like string inside a value, are
// not repeats.
TEST(HostileJson, AKeyWrittenTwiceInOneObjectIsRefusedWithItsPlace) {
  const std::string scene = example().dump();
  const std::string twice = "{\"range\": [1, 50], " + scene.substr(1);
  const auto r = run_setloc("locate -", twice);
  EXPECT_EQ(r.exit_code, 2);
  // Named where it is written the second time.
  const std::size_t second = twice.find("\"range\"", 2);
  EXPECT_NE(r.err.find("line 1, column " + std::to_string(second + 1) +
                       ": the key \"range\" appears twice in one object"),
            std::string::npos)
      << r.err;
  json j = example();
  j["stops"][0]["measurements"][0]["note"] = "\"range\": 1";
  EXPECT_EQ(run_setloc("locate -", j.dump()).err.find("appears twice"), std::string::npos);
  EXPECT_EQ(run_setloc("locate -", scene).exit_code, 0);
}

// An array of 10^5 objects, far beyond the 16 measurements a stop may have, is refused by its
// JSON path: the parse is linear in the text (an array of n objects cost n^2 with the parser's
// callback, seconds here and minutes for 10^6).
TEST(HostileJson, AHundredThousandMeasurementsAreRefusedByTheirPath) {
  json j = example();
  json& m = j["stops"][0]["measurements"];
  const json first = m[0];
  while (m.size() < 100000) m.push_back(first);
  const auto r = run_setloc("locate -", j.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("stops[0].measurements: expected at most 16 measurements, got 100000"),
            std::string::npos)
      << r.err;
}

TEST(HostileJson, InvalidUtf8InAStringIsASyntaxErrorWithItsPlace) {
  json j = example();
  std::string text = j.dump();
  text.insert(text.find("\"beacons\""), "\"x\xff\": 1, ");
  const auto r = run_setloc("locate -", text);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("line 1, column"), std::string::npos) << r.err;
}

// nlohmann's lexer ends the input at a NUL byte: a scene followed by one and anything at all was
// located as if the rest were not there, and a NUL first read as "unexpected end of input".
TEST(HostileJson, ANulByteAnywhereIsRefusedWithItsPlace) {
  const std::string scene = example().dump();
  const std::string after = scratch_path("nul_after.json");
  write_file(after, scene + "\n" + std::string(1, '\0') + "garbage");
  const auto r = run_setloc("locate " + after);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(after + ": line 2, column 1: a NUL byte"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::string first = scratch_path("nul_first.json");
  write_file(first, std::string(1, '\0') + scene);
  const auto f = run_setloc("locate " + first);
  EXPECT_EQ(f.exit_code, 2) << f.err;
  EXPECT_NE(f.err.find("line 1, column 1: a NUL byte"), std::string::npos) << f.err;
  // In one line of a batch: that line is refused by its number and the others are located.
  const std::string batch = scratch_path("nul.jsonl");
  write_file(batch, scene + "\n" + scene + std::string(1, '\0') + "\n" + scene + "\n");
  const auto b = run_setloc("locate --threads 1 --jsonl " + batch);
  EXPECT_EQ(b.exit_code, 2) << b.err;
  EXPECT_NE(b.err.find("a NUL byte"), std::string::npos) << b.err;
  EXPECT_NE(b.err.find(batch + ": line 2: line 1, column "), std::string::npos) << b.err;
  int lines = 0;
  for (char c : b.out) lines += c == '\n';
  EXPECT_EQ(lines, 3) << b.out;
}

// A line whose bytes are not UTF-8 is refused by its number, and the message that quotes them is
// written with U+FFFD: the batch lost that line and every one after it, with exit 1, before.
TEST(HostileJson, ALineThatIsNotUtf8LosesNoOtherLine) {
  const std::string scene = example().dump();
  const std::string batch = scratch_path("not_utf8.jsonl");
  write_file(batch, scene + "\n{\"beacons\": \"\xff\"}\n" + scene + "\n");
  const auto r = run_setloc("locate --threads 1 --jsonl " + batch);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(json::parse(lines[0])["status"], "ambiguous");
  const json bad = json::parse(lines[1]);
  EXPECT_EQ(bad["status"], "invalid");
  EXPECT_NE(bad["error"].get<std::string>().find(
                ": line 2: line 1, column 14: invalid JSON: syntax error while parsing value"),
            std::string::npos)
      << lines[1];
  EXPECT_EQ(json::parse(lines[2])["status"], "ambiguous");
}

// A line of a batch is at most 1 MiB whether or not it arrived whole in one read.
TEST(HostileJson, ABatchLineJustOverOneMebibyteIsRefused) {
  json padded = example();
  const std::string scene = padded.dump();
  padded["pad"] =
      std::string((std::size_t{1} << 20) - scene.size(), 'x');  // unknown key: a warning
  const std::string batch = scratch_path("long.jsonl");
  write_file(batch, scene + "\n" + padded.dump() + "\n" + scene + "\n");
  ASSERT_GT(padded.dump().size(), std::size_t{1} << 20);
  const auto r = run_setloc("locate --threads 1 --jsonl " + batch);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(batch + ": line 2: line longer than 1 MiB"), std::string::npos) << r.err;
  EXPECT_EQ(lines_of(r.out).size(), 3u);
}

// Memory that runs out under an address-space limit is a limit like --max-boxes: the scene is
// incomplete (exit 3) with what it got to, and in a batch the other lines are located; before, the
// command died with exit 1, "internal error: std::bad_alloc", and lost every line after.
TEST(HostileResources, RunningOutOfMemoryIsAnIncompleteResult) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit";
#endif
  json wide = example();
  wide["angle_error_arcsec"] = {{"azimuth", 36000}, {"elevation", 36000}};
  const std::string batch = scratch_path("memory.jsonl");
  write_file(batch, example().dump() + "\n" + wide.dump() + "\n" + example().dump() + "\n");
  const std::string out = scratch_path("memory.out"), err = scratch_path("memory.err");
  const auto limited = [&](const std::string& args) {
    const std::string cmd = "bash -c 'ulimit -v 150000; " + std::string(SETLOC_BINARY) + " " +
                            args + "' >" + out + " 2>" + err;
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  };
  // A box limit far beyond what 150 MB holds.
  const std::string opts = "locate --threads 1 --epsilon 0.005 --max-boxes 50000000 ";
  EXPECT_EQ(limited(opts + "--jsonl " + batch), 3) << read_file(err);
  const auto lines = lines_of(read_file(out));
  ASSERT_EQ(lines.size(), 3u) << read_file(out);
  EXPECT_EQ(json::parse(lines[0])["status"], "ambiguous");
  const json cut = json::parse(lines[1]);
  EXPECT_EQ(cut["status"], "incomplete");
  EXPECT_NE(cut["message"].get<std::string>().find(
                "the memory limit was reached during stop 0 (not reported)"),
            std::string::npos)
      << lines[1];
  EXPECT_EQ(json::parse(lines[2])["status"], "ambiguous");
  const std::string one = scratch_path("wide.json");
  write_file(one, wide.dump());
  EXPECT_EQ(limited(opts + "--json " + one), 3) << read_file(err);
  const json cut_one = json::parse(read_file(out));
  EXPECT_EQ(cut_one["status"], "incomplete");
  EXPECT_NE(read_file(err).find("incomplete: the memory limit was reached"), std::string::npos)
      << read_file(err);
  // What the paving cost before memory ran out is counted (it read 0: the paving's own counts
  // were lost with it).
  EXPECT_GT(cut_one["stats"]["boxes_evaluated"].get<double>(), 100000.0) << cut_one["stats"];
  EXPECT_GT(cut_one["stats"]["bisections"].get<double>(), 10000.0) << cut_one["stats"];
  EXPECT_GT(cut_one["stats"]["paving_ms"].get<double>(), 0.0) << cut_one["stats"];
  // Outside locate's steps: the command's message, exit 3, not "internal error".
  EXPECT_EQ(limited("gdop --beacons 0,0,10,0,5,8 --model range --size 8000,8000 --out " +
                    scratch_path("big.png")),
            3);
  EXPECT_NE(read_file(err).find("setloc: out of memory: "), std::string::npos) << read_file(err);
  // A map or CSV cut short carries no mark of its own: the message says the output is incomplete.
  EXPECT_NE(read_file(err).find("the output is incomplete"), std::string::npos) << read_file(err);
}

TEST(HostileJson, ANumberBeyondDoubleIsUnusableInputNotACrash) {
  // Found by fuzz_scene: nlohmann-json reports it as out_of_range, not parse_error.
  const auto r = run_setloc("locate -", "{\"beacons\": [[0.22E2222222222222212905]]}");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("line 1, column 15: beacons[0][0] is out of range (beyond the largest "
                       "double): '0.22E2222222222222212905'"),
            std::string::npos)
      << r.err;
  // It names its line, column and JSON path, not a string that holds the same text.
  const auto placed = run_setloc(
      "locate -", "{\"name\": \"1e400\", \"note\": \"a 1e400 b\",\n \"range\": [1, 1e400]}");
  EXPECT_EQ(placed.exit_code, 2);
  EXPECT_NE(placed.err.find(
                "line 2, column 15: range[1] is out of range (beyond the largest double): '1e400'"),
            std::string::npos)
      << placed.err;
  // Nested, past a string with a comma and a bracket, and negative.
  const auto nested = run_setloc(
      "locate -", "{\"x\": \"[,\", \"beacons\": [[0, 1, 2], [3, 4, 5],\n[6, -2e999, 8]]}");
  EXPECT_EQ(nested.exit_code, 2);
  EXPECT_NE(nested.err.find("line 2, column 5: beacons[2][1] is out of range (beyond the largest "
                            "double): '-2e999'"),
            std::string::npos)
      << nested.err;
  // Keys decoded as the parser reads them, an empty one shown as "", and a number that the next
  // character ends without a separator.
  for (const auto& [text, path] : std::vector<std::pair<std::string, std::string>>{
           {"{\"be\\u0061cons\": [[1e400]]}", "beacons[0][0]"},
           {"{\"a\": {\"\": 1e400}}", "a.\"\""},
           {"{\"a\": [1e400true]}", "a[0]"},
           {"{\"a\\\"b\": 1e400}", "a\"b"}}) {
    const auto r2 = run_setloc("locate -", text);
    EXPECT_EQ(r2.exit_code, 2) << text;
    EXPECT_NE(r2.err.find(": " + path + " is out of range (beyond the largest double): '1e400'"),
              std::string::npos)
        << text << "\n"
        << r2.err;
  }
  const auto stops = run_setloc(
      "locate -",
      "{\"stops\": [{\"measurements\": []}, {\"odometry\": 1, \"measurements\": [{\"azimuth_deg\": "
      "1E+400}]}]}");
  EXPECT_EQ(stops.exit_code, 2);
  EXPECT_NE(stops.err.find("stops[1].measurements[0].azimuth_deg is out of range (beyond the "
                           "largest double): '1E+400'"),
            std::string::npos)
      << stops.err;
}

TEST(HostileJson, ATopLevelThatIsNotAnObjectIsRejected) {
  for (const char* text : {"[]", "42", "\"scene\"", "null"}) {
    const auto r = run_setloc("locate -", text);
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find("expected an object"), std::string::npos) << r.err;
  }
}

TEST(HostileJson, EpsilonZeroOrNegativeIsRejectedFromTheSceneAndTheOption) {
  json j = example();
  j["epsilon"] = -0.1;
  auto r = run_setloc("locate -", j.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("epsilon: must be > 0"), std::string::npos) << r.err;
  r = run_setloc("locate --epsilon 0 -", example().dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--epsilon"), std::string::npos) << r.err;
}

// Numbers in options are decimals as in files: no hexadecimal, no NaN, blanks around them taken
// alike on either side, and a message that states the requirement instead of CLI11's range.
TEST(HostileArguments, NumbersInOptionsAreDecimalsWithReadableMessages) {
  const std::string scene = example().dump();
  for (const char* bad : {"0", "-1", "inf", "nan", "1e-400", "abc", "0x1p-1", ""}) {
    const auto r = run_setloc("locate --threads 1 --epsilon '" + std::string(bad) + "' -", scene);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(r.err.rfind("--epsilon: must be a finite number > 0 (metres), not '", 0), 0u)
        << r.err;
    EXPECT_EQ(r.err.find("179769313486231570814"), std::string::npos) << r.err;
  }
  for (const char* good : {"0.5", " 0.5", "0.5 ", "+0.5", "5e-1"}) {
    const auto r =
        run_setloc("locate --threads 1 --json --epsilon '" + std::string(good) + "' -", scene);
    EXPECT_EQ(r.exit_code, 0) << good << ": " << r.err;
  }
  for (const char* bad : {"0", "1e3", "-5", "0x10"}) {
    const auto r = run_setloc("locate --threads 1 --max-boxes " + std::string(bad) + " -", scene);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_EQ(r.err.rfind("--max-boxes: must be a whole number >= 1, not '", 0), 0u) << r.err;
  }
  const std::string out = scratch_path("sim");
  auto r = run_setloc("simulate2d --step 0x14 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--step: must be a decimal number, not '0x14'", 0), 0u) << r.err;
  r = run_setloc("locate --threads 1 --deadline 0x10 -", scene);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--deadline: must be a number of seconds > 0 (inf: none), not", 0), 0u)
      << r.err;
  r = run_setloc("study3d --scenes 0 --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--scenes: must be a whole number from 1 to 10000000, not '0'", 0), 0u)
      << r.err;
}

// Blanks around a whole number are ignored, as around a decimal (they were refused).
TEST(HostileArguments, BlanksAroundAWholeNumberAreIgnoredAsAroundADecimal) {
  const std::string scene = example().dump();
  const auto plain = run_setloc("locate --threads 1 --max-boxes 100000 --epsilon 0.5 -", scene);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const auto blanks =
      run_setloc("locate --threads ' 1' --max-boxes '\t100000 ' --epsilon ' 0.5 ' -", scene);
  EXPECT_EQ(blanks.exit_code, 0) << blanks.err;
  EXPECT_EQ(json::parse(blanks.out)["stops"], json::parse(plain.out)["stops"]);
  const auto r = run_setloc("study3d --scenes ' 0 ' --out " + scratch_path("blank"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--scenes: must be a whole number from 1 to 10000000, not ' 0 '", 0), 0u)
      << r.err;
  for (const char* bad : {"' '", "'1 2'", "'+ 1'"}) {
    const auto b = run_setloc(std::string("locate --threads ") + bad + " -", scene);
    EXPECT_EQ(b.exit_code, 2) << bad;
    EXPECT_EQ(b.err.rfind("--threads: must be a whole number", 0), 0u) << bad << ": " << b.err;
  }
}

// A whole number above the largest allowed, or beyond 64 bits, and a decimal beyond the largest
// double are out of range, not "not a whole number" or "not a decimal number".
TEST(HostileArguments, NumbersTooLargeAreOutOfRange) {
  const std::string scene = example().dump();
  const std::string out = scratch_path("range");
  const struct {
    std::string args, message;
  } cases[] = {
      {"locate --threads 1 --max-boxes 99999999999999999999999 -",
       "--max-boxes: '99999999999999999999999' is out of range: the largest allowed is "
       "18446744073709551615"},
      {"simulate2d --out " + out + " --seed 18446744073709551616",
       "--seed: '18446744073709551616' is out of range: the largest allowed is "
       "18446744073709551615"},
      {"simulate2d --out " + out + " --side 1e400",
       "--side: '1e400' is out of range (beyond the largest double)"},
      {"simulate2d --out " + out + " --step 1e400",
       "--step: '1e400' is out of range (beyond the largest double)"},
      {"locate --threads 1 --epsilon 1e400 -",
       "--epsilon: '1e400' is out of range (beyond the largest double)"},
  };
  for (const auto& c : cases) {
    const auto r = run_setloc(c.args, scene);
    EXPECT_EQ(r.exit_code, 2) << c.args;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << c.args << ": " << r.err;
  }
}

TEST(HostileArguments, AnUnknownCommandAndAnEmptyFileNameAreNamed) {
  auto r = run_setloc("bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(
      r.err.rfind("setloc: 'bogus' is not a command; the commands are triangulate, locate", 0), 0u)
      << r.err;
  r = run_setloc("locate --threads 1 --output '' -", example().dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << "no result on standard output in place of the file";
  EXPECT_EQ(r.err.rfind("--output: empty name", 0), 0u) << r.err;
  r = run_setloc("simulate2d --step 50 --out ''");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--out: empty name", 0), 0u) << r.err;
  // An empty input name is no name: standard input is '-' or no argument.
  for (const std::string& c :
       {"triangulate " + kBeacons + " ''", std::string("locate ''"), std::string("import ''")}) {
    r = run_setloc(c, "lambda1,lambda2,lambda3\n1,2,3\n");
    EXPECT_EQ(r.exit_code, 2) << c;
    EXPECT_EQ(r.err.rfind("input: empty name", 0), 0u) << c << ": " << r.err;
  }
}

TEST(HostileJson, HugeCoordinatesAreRejectedByName) {
  json j = example();
  j["beacons"][1][0] = 1e308;
  const auto r = run_setloc("locate -", j.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("beacons[1][0]: magnitude above 1e9"), std::string::npos) << r.err;
}

TEST(HostileJson, AnEpsilonSoSmallItReachesTheBoxLimitExitsThreeWithThePartialResult) {
  // The default limits, not a small --max-boxes: the run must end by itself,
  // in bounded memory, with a guaranteed partial answer.
  const auto r = run_setloc("locate --epsilon 1e-9 -", example().dump());
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const json out = json::parse(r.out);
  EXPECT_EQ(out["status"], "incomplete");
  EXPECT_FALSE(out["stops"][0]["candidates"].empty());
}

TEST(HostileJson, HugeAzimuthsAreReducedExactly) {
  json j = example();
  for (auto& m : j["stops"][0]["measurements"])
    m["azimuth_deg"] = m["azimuth_deg"].get<double>() + 360.0 * 1e12;
  const auto r = run_setloc("locate -", j.dump());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["status"], "ambiguous");
}

}  // namespace
}  // namespace setloc::testing
