// CSV fields of one record (RFC 4180 quoting: a field is either unquoted, with no
// quote in it, or quoted, "a,b" with "" for a quote, blanks allowed around the
// quotes). Fields are views into the record, quotes kept, so that passthrough
// columns are copied byte for byte.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace setloc::cli {

// Splits a record (without its line end) at unquoted commas. Returns false,
// sets *error and *error_at (the offset in record of the offending character,
// record.size() for a quote left open) when a field breaks the quoting rules;
// *fields then holds what was split so far, not to be used.
bool split_csv_line(std::string_view record, std::vector<std::string_view>* fields,
                    std::string* error, std::size_t* error_at = nullptr);

// The length, line end included, of the record at the start of text: its first
// line; or, when that line ends inside a quoted field and a later line within
// max_bytes closes the quote as a field ends (the quote followed by a comma or
// the line end), the lines up to there, the field holding the line ends. A
// stray opening quote thus costs one row, not the rows after it. npos when text
// may end before the record does and more of it is needed: text has no line end,
// or (unless text_is_complete) the lookahead ran out before max_bytes.
std::size_t csv_record_size(std::string_view text, bool text_is_complete, std::size_t max_bytes);

// Text as a message shows it: control characters as escapes (\r, \n, \t, \xHH; a carriage
// return echoed raw moved the terminal's cursor back over the message), other bytes as they are.
std::string printable(std::string_view text);

// A field as a message quotes it: whole up to 64 bytes, else its first 48 and how long it is, so
// that a megabyte-long field gives a line of message, not a megabyte; control characters as
// escapes (\r, \n, \t, \xHH).
std::string field_excerpt(std::string_view field);

// The text of a field with surrounding blanks and quotes removed, "" -> ".
std::string unquote(std::string_view field);

// Why a field is not a number (parse_number).
enum class NumberProblem {
  kNone,
  kEmpty,       // nothing but blanks
  kNotANumber,  // not a decimal, inf or nan: "abc", "1,5", "+-5", "0x10"
  kOutOfRange,  // a decimal beyond the largest double (1e400)
};

// A finite or infinite double from the whole field (blanks, then quotes, allowed
// around it), one optional sign; a decimal below the smallest subnormal is its
// nearest double, a signed 0. nullopt, with *problem set when given, for an empty
// field, one that is not a number, and a decimal beyond the largest double.
std::optional<double> parse_number(std::string_view field, NumberProblem* problem = nullptr);

// Shortest text that reads back as the same double.
void append_number(std::string* out, double v);

}  // namespace setloc::cli
