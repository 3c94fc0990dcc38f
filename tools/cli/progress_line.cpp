#include "cli/progress_line.hpp"

#include <algorithm>
#include <exception>

namespace setloc::cli {

ProgressLine::ProgressLine(std::FILE* out, Clock::duration delay, Clock::duration interval)
    : out_(out), start_(Clock::now()), next_(start_ + delay), interval_(interval) {}

std::string ProgressLine::text(const LocateProgress& p, double seconds) {
  std::string s = "setloc locate: stop " + std::to_string(p.stop + 1) + " of " +
                  std::to_string(std::max(p.stops, p.stop + 1));
  if (p.total > 0) {
    const std::size_t done = std::min(p.done, p.total);
    s += ", " + std::to_string(done) + " of " + std::to_string(p.total) + " beacon triples (" +
         std::to_string(done * 100 / p.total) + "%)";
  }
  return s + ", " + std::to_string(static_cast<long long>(seconds)) + " s";
}

void ProgressLine::update(const LocateProgress& p) {
  const Clock::time_point now = Clock::now();
  if (now < next_) return;
  next_ = now + interval_;
  const std::string line = text(p, std::chrono::duration<double>(now - start_).count());
  // Padded over what the last line left, so that a shorter line leaves nothing behind.
  const int pad = static_cast<int>(width_ > line.size() ? width_ - line.size() : 0);
  std::fprintf(out_, "\r%s%*s", line.c_str(), pad, "");
  std::fflush(out_);
  width_ = line.size() + static_cast<std::size_t>(pad);  // what the terminal shows
}

void ProgressLine::finish() {
  if (width_ == 0) return;
  std::fprintf(out_, "\r%*s\r", static_cast<int>(width_), "");
  std::fflush(out_);
  width_ = 0;
}

ProgressTicker::ProgressTicker(std::FILE* out, ProgressLine::Clock::duration delay,
                               ProgressLine::Clock::duration interval)
    : line_(out, delay, interval), interval_(interval) {
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::exception&) {
    // No thread (a memory limit): no line; the run itself is not affected.
  }
}

void ProgressTicker::report(const LocateProgress& p) noexcept {
  const std::lock_guard<std::mutex> lock(mutex_);
  latest_ = p;
}

void ProgressTicker::stop() noexcept {
  if (!thread_.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
  line_.finish();
}

void ProgressTicker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, interval_, [this] { return stopping_; });
    if (stopping_ || !latest_) continue;
    const LocateProgress p = *latest_;
    lock.unlock();
    try {
      line_.update(p);
    } catch (...) {
      // A line that cannot be built (memory) is skipped; the next interval tries again.
    }
    lock.lock();
  }
}

}  // namespace setloc::cli
