#include "cli/common.hpp"

#include <tbb/global_control.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <string_view>

#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"

namespace setloc::cli {

FilePtr open_input(const std::string& name) {
  if (name.empty() || name == "-") return FilePtr(stdin);
  std::FILE* f = std::fopen(name.c_str(), "rb");
  if (!f) throw InvalidInput(name + ": cannot open: " + std::strerror(errno));
  return FilePtr(f);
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
    const auto v = parse_number(item);
    if (!v || !std::isfinite(*v)) {
      throw InvalidInput(what + ": item " + std::to_string(index + 1) + " ('" + std::string(item) +
                         "') is not a finite number");
    }
    out.push_back(*v);
    ++index;
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return out;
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
