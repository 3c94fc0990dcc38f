#include "cli/common.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>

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

// With 0 the limit is every core TBB offers: made anyway, so that TBB's one-time
// start (it loads its allocator; docs/benchmarks.md) happens here, not inside the first
// paving, whose time the results report.
ThreadLimit::ThreadLimit(int threads)
    : impl_(std::make_unique<Impl>(threads > 0 ? threads : tbb::info::default_concurrency())) {}
ThreadLimit::~ThreadLimit() = default;

}  // namespace setloc::cli
