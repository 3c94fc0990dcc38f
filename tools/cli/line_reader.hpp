// Reads a text stream in chunks of whole lines (or whole CSV records, which a
// quoted field may make span lines: csv_record_size), in bounded memory: a chunk
// is about kChunkBytes, and a line longer than kMaxLineBytes is not kept but
// reported as overlong (so one bad line cannot exhaust memory).
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace setloc::cli {

inline constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

struct LineChunk {
  std::string text;  // whole records, each ending in '\n' (added to a last unterminated one)
  std::size_t first_line = 0;  // 1-based number of the first line of text
  bool overlong = false;       // text is empty; line first_line exceeded kMaxLineBytes
};

class LineReader {
 public:
  enum class Unit { kLines, kCsvRecords };
  explicit LineReader(std::FILE* in, Unit unit = Unit::kLines) : in_(in), unit_(unit) {}

  // Reads the first line (without its end); false at end of input. Strips a
  // UTF-8 byte-order mark and a '\r' before the '\n'.
  bool read_header(std::string* line);

  // Fills *chunk with the next lines; false when the input is exhausted.
  bool next(LineChunk* chunk);

  bool error() const { return std::ferror(in_) != 0; }
  int read_errno() const { return read_errno_; }  // errno of the read that failed
  std::size_t lines_read() const { return next_line_ - 1; }

 private:
  bool fill();
  std::size_t records_end() const;  // of the last whole record in buf_, 0 if none
  // The size, line end included, of the whole record at pos of buf_.
  std::size_t record_size(std::size_t pos) const;
  // Where the first record longer than kMaxLineBytes (its line end, \n or \r\n, not counted) begins
  // among the whole records before end; npos if none.
  std::size_t first_overlong(std::size_t end) const;
  std::FILE* in_;
  Unit unit_;
  std::string buf_;  // bytes read but not yet handed out
  std::size_t next_line_ = 1;
  bool eof_ = false;
  int read_errno_ = 0;
};

}  // namespace setloc::cli
