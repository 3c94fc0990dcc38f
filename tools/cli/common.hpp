// Pieces shared by the subcommands: input opening, number lists, whole-number
// options, threads.
#pragma once

#include <cstdint>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace CLI {
class App;
class Option;
class Validator;
}  // namespace CLI

namespace setloc::cli {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f && f != stdin) std::fclose(f);
  }
};
using FilePtr = std::unique_ptr<std::FILE, FileCloser>;

// stdin for "-" or ""; throws InvalidInput naming the file when it cannot be opened.
FilePtr open_input(const std::string& name);

// The checks of open_input() that need no opening: a missing file or a directory throws
// InvalidInput naming it, as open_input() would; "-" and "" (stdin) pass.
void check_input_file(const std::string& name);

// The name used in messages: "<stdin>" for "-".
std::string display_name(const std::string& name);

// "1,2.5,-3" -> numbers; throws InvalidInput "<what>: ..." on anything else.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);

// Accepts a whole number from min to max written in decimal digits (a leading + allowed, blanks
// around it ignored, as around a decimal);
// refuses digits above max (or beyond 64 bits) as "--name: 'TEXT' is out of range: the largest
// allowed is MAX", anything else as "--name: <requirement>, not 'TEXT'" (exit 2).
CLI::Validator whole_number(std::uint64_t min, std::uint64_t max, const std::string& requirement);

// Accepts a decimal number (as in files: parse_number, no hexadecimal, blanks around it
// ignored) within [min, max], or (min, max] with min_open; refuses anything else, NaN included,
// as "--name: <requirement>, not 'TEXT'", and one beyond the largest double (1e400) as
// "--name: 'TEXT' is out of range (beyond the largest double)" (exit 2). The defaults take any
// finite number.
CLI::Validator decimal(const std::string& requirement = "must be a decimal number",
                       double min = -std::numeric_limits<double>::max(),
                       double max = std::numeric_limits<double>::max(), bool min_open = false);

// Accepts a number of seconds > 0, inf included (no deadline); refuses anything else as
// "--name: must be a number of seconds > 0 (inf: none), not 'TEXT'" (exit 2).
CLI::Validator positive_seconds();

// Refuses an empty file or directory name ("--output: empty name"), which would otherwise mean
// standard output or the current directory without a word.
CLI::Validator non_empty_name();

// Adds --threads N (0: all cores), refusing anything but a whole number >= 0.
CLI::Option* add_threads_option(CLI::App* cmd, int* threads);

// Caps TBB's parallelism for the lifetime of the object (0 or less: all cores).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace setloc::cli
