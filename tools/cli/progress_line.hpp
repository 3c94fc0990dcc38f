// A one-line progress display of a long locate run on standard error (a terminal): what stop,
// and with many beacons how many of its beacon triples are searched, rewritten in place.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

#include "setloc/locate/locate.hpp"

namespace setloc::cli {

class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;

  // Nothing is written before `delay` has passed (a run that ends sooner shows no line), then at
  // most once per `interval`.
  explicit ProgressLine(std::FILE* out, Clock::duration delay = std::chrono::seconds(1),
                        Clock::duration interval = std::chrono::milliseconds(500));
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { finish(); }

  void update(const LocateProgress& p);
  // Clears the line if one was written (the messages and results after it start at column 0).
  void finish();

  // "setloc locate: stop 2 of 4, 1234 of 37820 beacon triples (3%), 12 s"
  static std::string text(const LocateProgress& p, double seconds);

 private:
  std::FILE* out_;
  Clock::time_point start_;
  Clock::time_point next_;
  Clock::duration interval_;
  std::size_t width_ = 0;  // of the line written last; 0: none
};

}  // namespace setloc::cli
