// A one-line progress display of a long locate run on standard error (a terminal): what stop,
// and with many beacons how many of its beacon triples are searched, rewritten in place.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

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

// A ProgressLine kept moving by a thread of its own: the engine's reports (report(), from the
// engine's progress callback) only store the latest, and the thread rewrites the line every
// interval, so that its seconds go on while a stop or a beacon triple takes long. Nothing of it
// can throw into the engine. When no thread can be started, no line is shown.
class ProgressTicker {
 public:
  explicit ProgressTicker(std::FILE* out,
                          ProgressLine::Clock::duration delay = std::chrono::seconds(1),
                          ProgressLine::Clock::duration interval = std::chrono::milliseconds(500));
  ProgressTicker(const ProgressTicker&) = delete;
  ProgressTicker& operator=(const ProgressTicker&) = delete;
  ~ProgressTicker() { stop(); }

  void report(const LocateProgress& p) noexcept;
  // Ends the thread and clears the line.
  void stop() noexcept;

 private:
  void run();

  ProgressLine line_;
  ProgressLine::Clock::duration interval_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<LocateProgress> latest_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace setloc::cli
