#include "cli/line_reader.hpp"

#include <algorithm>
#include <cstring>

#include "cli/exit_codes.hpp"

namespace setloc::cli {

bool LineReader::fill() {
  if (eof_) return false;
  // Reads in blocks well below a chunk: small inputs stay cheap, large ones
  // still arrive in chunks of about kChunkBytes.
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  const std::size_t old = buf_.size();
  buf_.resize(old + kBlock);
  const std::size_t n = std::fread(buf_.data() + old, 1, kBlock, in_);
  buf_.resize(old + n);
  if (n == 0) eof_ = true;
  return n > 0;
}

bool LineReader::read_header(std::string* line) {
  while (buf_.find('\n') == std::string::npos && buf_.size() <= kMaxLineBytes && fill()) {
  }
  if (buf_.empty()) return false;
  std::size_t end = buf_.find('\n');
  if (end == std::string::npos) {
    if (buf_.size() > kMaxLineBytes) throw InvalidInput("line 1: header longer than 1 MiB");
    end = buf_.size();
  }
  *line = buf_.substr(0, end);
  buf_.erase(0, std::min(buf_.size(), end + 1));
  next_line_ = 2;
  if (line->size() >= 3 && std::memcmp(line->data(), "\xEF\xBB\xBF", 3) == 0) line->erase(0, 3);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

bool LineReader::next(LineChunk* chunk) {
  chunk->text.clear();
  chunk->overlong = false;
  chunk->first_line = next_line_;
  for (;;) {
    const std::size_t last_nl = buf_.rfind('\n');
    if (last_nl != std::string::npos && (buf_.size() >= kChunkBytes || eof_)) {
      chunk->text.assign(buf_, 0, last_nl + 1);
      buf_.erase(0, last_nl + 1);
      break;
    }
    if (last_nl == std::string::npos && buf_.size() > kMaxLineBytes) {
      // One line too long to keep: drop it up to its end.
      chunk->overlong = true;
      buf_.clear();
      while (true) {
        if (!fill()) break;
        const std::size_t nl = buf_.find('\n');
        if (nl != std::string::npos) {
          buf_.erase(0, nl + 1);
          break;
        }
        buf_.clear();
      }
      ++next_line_;
      return true;
    }
    if (!fill()) {
      if (buf_.empty()) return false;
      if (buf_.back() != '\n') buf_.push_back('\n');
    }
  }
  next_line_ += static_cast<std::size_t>(std::count(chunk->text.begin(), chunk->text.end(), '\n'));
  return true;
}

}  // namespace setloc::cli
