#include "cli/line_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>

#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"

namespace setloc::cli {

bool LineReader::fill() {
  if (eof_) return false;
  // Reads in blocks well below a chunk: small inputs stay cheap, large ones
  // still arrive in chunks of about kChunkBytes.
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  const std::size_t old = buf_.size();
  buf_.resize(old + kBlock);
  errno = 0;
  const std::size_t n = std::fread(buf_.data() + old, 1, kBlock, in_);
  if (n < kBlock && std::ferror(in_) != 0) read_errno_ = errno;
  buf_.resize(old + n);
  if (n == 0) eof_ = true;
  return n > 0;
}

bool LineReader::read_header(std::string* line) {
  while (buf_.find('\n') == std::string::npos && buf_.size() <= kMaxLineBytes && fill()) {
  }
  if (buf_.empty()) return false;
  std::size_t end = buf_.find('\n');
  if (end == std::string::npos) end = buf_.size();
  const std::size_t length = end > 0 && buf_[end - 1] == '\r' ? end - 1 : end;
  if (length > kMaxLineBytes) throw InvalidInput("line 1: header longer than 1 MiB");
  *line = buf_.substr(0, end);
  buf_.erase(0, std::min(buf_.size(), end + 1));
  next_line_ = 2;
  if (line->size() >= 3 && std::memcmp(line->data(), "\xEF\xBB\xBF", 3) == 0) line->erase(0, 3);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}

std::size_t LineReader::records_end() const {
  constexpr std::size_t npos = std::string::npos;
  const std::string_view text(buf_);
  const std::size_t last_nl = text.rfind('\n');
  if (last_nl == npos) return 0;
  if (unit_ == Unit::kLines) return last_nl + 1;
  // A line without a quote is a record of its own; a record may span lines only from a line
  // with a quote, which csv_record_size follows.
  std::size_t pos = 0;
  while (pos <= last_nl) {
    const std::size_t quote = text.find('"', pos);
    if (quote == npos || quote > last_nl) return last_nl + 1;
    const std::size_t nl = text.rfind('\n', quote);
    const std::size_t start = nl == npos || nl < pos ? pos : nl + 1;
    const std::size_t size = csv_record_size(text.substr(start), eof_, kMaxLineBytes);
    if (size == npos) return start;
    pos = start + size;
  }
  return pos;
}

std::size_t LineReader::record_size(std::size_t pos) const {
  const std::string_view text = std::string_view(buf_).substr(pos);
  if (unit_ == Unit::kLines) return text.find('\n') + 1;
  return csv_record_size(text, true, kMaxLineBytes);
}

std::size_t LineReader::first_overlong(std::size_t end) const {
  for (std::size_t pos = 0; pos < end;) {
    const std::size_t size = record_size(pos);
    // Without its line end, '\n' or "\r\n" (a record spanning lines keeps those inside it).
    std::size_t length = size - 1;
    if (length > 0 && buf_[pos + length - 1] == '\r') --length;
    if (length > kMaxLineBytes) return pos;
    pos += size;
  }
  return std::string::npos;
}

bool LineReader::next(LineChunk* chunk) {
  chunk->text.clear();
  chunk->overlong = false;
  chunk->first_line = next_line_;
  for (;;) {
    if (buf_.size() >= kChunkBytes || eof_) {
      std::size_t cut = records_end();
      // The whole records may include one longer than the limit (a block read past the limit
      // brought its line end): the chunk ends before it, or it is dropped when it comes first,
      // so that the limit is the same wherever the record lies.
      if (const std::size_t at = first_overlong(cut); at != std::string::npos) {
        if (at == 0) {
          const std::size_t size = record_size(0);
          chunk->overlong = true;
          next_line_ +=
              static_cast<std::size_t>(std::count(buf_.begin(), buf_.begin() + size, '\n'));
          buf_.erase(0, size);
          return true;
        }
        cut = at;
      }
      if (cut > 0) {
        chunk->text.assign(buf_, 0, cut);
        buf_.erase(0, cut);
        break;
      }
    }
    if (buf_.find('\n') == std::string::npos && buf_.size() > kMaxLineBytes) {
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
