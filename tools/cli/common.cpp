#include "cli/common.hpp"

#include <sys/stat.h>
#include <tbb/global_control.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

#include <CLI/CLI.hpp>
#include <climits>

#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"
#include "sivia/paver.hpp"

namespace setloc::cli {

FilePtr open_input(const std::string& name) {
  if (name.empty() || name == "-") return FilePtr(stdin);
  std::FILE* f = std::fopen(name.c_str(), "rb");
  if (!f) throw InvalidInput(name + ": cannot open: " + std::strerror(errno));
  FilePtr file(f);
  struct stat st {};
  if (::fstat(::fileno(f), &st) == 0 && S_ISDIR(st.st_mode))
    throw InvalidInput(name + ": is a directory, not a file");
  return file;
}

void check_input_file(const std::string& name) {
  if (name.empty() || name == "-") return;
  struct stat st {};
  if (::stat(name.c_str(), &st) != 0)
    throw InvalidInput(name + ": cannot open: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InvalidInput(name + ": is a directory, not a file");
}

std::string display_name(const std::string& name) {
  return name.empty() || name == "-" ? std::string("<stdin>") : name;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::string_view rest(text);
  std::size_t index = 0;
  while (true) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    NumberProblem problem = NumberProblem::kNone;
    const auto v = parse_number(item, &problem);
    if (!v || !std::isfinite(*v)) {
      throw InvalidInput(what + ": item " + std::to_string(index + 1) + " ('" + std::string(item) +
                         (problem == NumberProblem::kOutOfRange
                              ? "') is out of range (beyond the largest double)"
                              : "') is not a finite number"));
    }
    out.push_back(*v);
    ++index;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return out;
}

CLI::Validator whole_number(std::uint64_t min, std::uint64_t max, const std::string& requirement) {
  // Described in --help as CLI11's own checks are: INT:POSITIVE, INT:NONNEGATIVE.
  return CLI::Validator(
      [min, max, requirement](std::string& text) -> std::string {
        // Blanks around the number are ignored, as around a decimal (parse_number).
        std::string_view digits(text);
        const std::size_t first = digits.find_first_not_of(" \t");
        digits = first == std::string_view::npos
                     ? std::string_view()
                     : digits.substr(first, digits.find_last_not_of(" \t") - first + 1);
        if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
        std::uint64_t v = 0;
        const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        const bool whole = !digits.empty() && digits.front() != '-' && ec == std::errc() &&
                           ptr == digits.data() + digits.size();
        if (whole && v >= min && v <= max) {
          text = std::to_string(v);  // what CLI11 converts again, without the blanks
          return {};
        }
        // Digits beyond the largest allowed (or than 64 bits hold) are a whole number, too large.
        const bool digits_only =
            !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
        if (digits_only && (ec == std::errc::result_out_of_range || (whole && v > max))) {
          return "'" + text + "' is out of range: the largest allowed is " + std::to_string(max);
        }
        return requirement + ", not '" + text + "'";
      },
      min == 0   ? "NONNEGATIVE"
      : min == 1 ? "POSITIVE"
                 : "",
      "whole number");
}

namespace {

// Checks text as a decimal in [min, max] ((min, max] with min_open) and hands CLI11, which
// converts it again with its own reader (hexadecimal, leading blanks), the number's shortest form.
std::string check_decimal(std::string& text, double min, double max, bool min_open,
                          const std::string& requirement) {
  NumberProblem problem = NumberProblem::kNone;
  const std::optional<double> v = parse_number(text, &problem);
  if (problem == NumberProblem::kOutOfRange)
    return "'" + text + "' is out of range (beyond the largest double)";
  const bool in = v && !std::isnan(*v) && (min_open ? *v > min : *v >= min) && *v <= max;
  if (!in) return requirement + ", not '" + text + "'";
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, *v);
  if (ec == std::errc()) text.assign(buf, end);
  return {};
}

}  // namespace

CLI::Validator decimal(const std::string& requirement, double min, double max, bool min_open) {
  return CLI::Validator(
      [=](std::string& text) { return check_decimal(text, min, max, min_open, requirement); },
      min > 0.0 || (min == 0.0 && min_open) ? "POSITIVE" : "", "decimal");
}

CLI::Validator non_empty_name() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? "empty name: give a file (or directory) name" : "";
      },
      "", "non-empty name");
}

CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& text) {
        return check_decimal(text, 0.0, std::numeric_limits<double>::infinity(), true,
                             "must be a number of seconds > 0 (inf: none)");
      },
      "POSITIVE", "seconds");
}

CLI::Option* add_threads_option(CLI::App* cmd, int* threads) {
  return cmd
      ->add_option(
          "--threads", *threads,
          "Worker threads (0: all cores; at most " + std::to_string(sivia::kMaxThreads) + ")")
      ->transform(whole_number(0, sivia::kMaxThreads,
                               "must be a whole number from 0 to " +
                                   std::to_string(sivia::kMaxThreads) + " (0: all cores)"));
}

struct ThreadLimit::Impl {
  explicit Impl(int n) : control(tbb::global_control::max_allowed_parallelism, n) {}
  tbb::global_control control;
};

// With 0 no limit is set: TBB's default is already every core it offers, and making the
// control would start TBB (its scheduler, its allocator) in a process whose pavings may all stay
// on one thread, as a single small scene's do (docs/benchmarks.md, "A fresh process").
ThreadLimit::ThreadLimit(int threads)
    : impl_(threads > 0 ? std::make_unique<Impl>(threads) : nullptr) {}
ThreadLimit::~ThreadLimit() = default;

}  // namespace setloc::cli
