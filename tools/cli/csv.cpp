#include "cli/csv.hpp"

#include <charconv>
#include <cmath>

namespace setloc::cli {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// For a decimal that from_chars found out of range (so beyond the largest double or below half
// the smallest subnormal, some 630 orders of magnitude apart): whether it is the large kind. The
// order of magnitude need only be right in its sign: digits before the point, less the zeros
// after it before the first other digit, plus the exponent (saturated).
bool beyond_largest(std::string_view text) {
  std::size_t i = 0;
  if (i < text.size() && text[i] == '-') ++i;
  long long order = 0;
  bool significant = false;
  for (; i < text.size() && is_digit(text[i]); ++i) {
    significant = significant || text[i] != '0';
    if (significant) ++order;
  }
  if (i < text.size() && text[i] == '.') {
    for (++i; i < text.size() && is_digit(text[i]); ++i) {
      if (significant) continue;
      if (text[i] == '0') {
        --order;
      } else {
        significant = true;
      }
    }
  }
  long long exponent = 0;
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    const bool negative = i < text.size() && text[i] == '-';
    if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
    for (; i < text.size() && is_digit(text[i]); ++i) {
      if (exponent < 1'000'000'000) exponent = exponent * 10 + (text[i] - '0');
    }
    if (negative) exponent = -exponent;
  }
  return order + exponent > 0;
}

// The closing quote of the quoted field whose opening quote is at text[open]: the offset of the
// first quote after it, before limit, that is not one of a pair "" (which may look one character
// past limit); npos when there is none.
std::size_t closing_quote(std::string_view text, std::size_t open, std::size_t limit) {
  for (std::size_t k = open + 1; k < limit; ++k) {
    if (text[k] != '"') continue;
    if (k + 1 < text.size() && text[k + 1] == '"') {
      ++k;  // "" inside the quotes
      continue;
    }
    return k;
  }
  return std::string_view::npos;
}

}  // namespace

bool split_csv_line(std::string_view record, std::vector<std::string_view>* fields,
                    std::string* error, std::size_t* error_at) {
  const auto fail = [&](std::size_t at, std::string why) {
    if (error) *error = std::move(why);
    if (error_at) *error_at = at;
    return false;
  };
  fields->clear();
  const std::size_t n = record.size();
  std::size_t start = 0;
  while (true) {
    std::size_t j = start;
    while (j < n && is_blank(record[j])) ++j;
    if (j < n && record[j] == '"') {
      const std::size_t close = closing_quote(record, j, n);
      if (close == std::string_view::npos) {
        return fail(n, "unterminated quoted field (the quote at column " + std::to_string(j + 1) +
                           " is not closed)");
      }
      j = close + 1;
      while (j < n && is_blank(record[j])) ++j;
      if (j < n && record[j] != ',') {
        return fail(j,
                    "text after the closing quote of a quoted field (inside quotes, a quote is "
                    "written \"\")");
      }
    } else {
      for (; j < n && record[j] != ','; ++j) {
        if (record[j] == '"') {
          return fail(j,
                      "a quote inside an unquoted field (quote the whole field and double the "
                      "quote: \"a\"\"b\")");
        }
      }
    }
    fields->push_back(record.substr(start, j - start));
    if (j >= n) return true;
    start = j + 1;
  }
}

std::size_t csv_record_size(std::string_view text, bool text_is_complete, std::size_t max_bytes) {
  constexpr std::size_t npos = std::string_view::npos;
  std::size_t line_end = text.find('\n');  // of the record's last line so far
  if (line_end == npos) return npos;
  // A line without a quote is a record of its own (the loop below would find the same).
  if (text.substr(0, line_end).find('"') == npos) return line_end + 1;
  const std::size_t limit = std::min(text.size(), max_bytes);
  std::size_t start = 0;  // of the field being read
  while (true) {
    std::size_t j = start;
    while (j < line_end && is_blank(text[j])) ++j;
    if (j < line_end && text[j] == '"') {
      const std::size_t close = closing_quote(text, j, std::max(limit, line_end));
      if (close == npos) return !text_is_complete && text.size() < max_bytes ? npos : line_end + 1;
      if (!text_is_complete && close + 1 == text.size()) return npos;  // "" or not
      if (close > line_end) {
        // The field holds line ends: it makes one record only if it ends there as a field does.
        const std::size_t previous_end = line_end;
        line_end = text.find('\n', close);
        if (line_end == npos) return text_is_complete ? previous_end + 1 : npos;
        std::size_t after = close + 1;
        while (after < line_end && is_blank(text[after])) ++after;
        const bool ends_field = after == line_end || text[after] == ',' ||
                                (text[after] == '\r' && after + 1 == line_end);
        if (!ends_field) return previous_end + 1;
      }
      j = close + 1;
    }
    // The rest of the field: an error, if anything but a comma comes before the line end, that
    // split_csv_line reports; the record then ends with this line.
    while (j < line_end && text[j] != ',') {
      if (text[j] == '"') return line_end + 1;
      ++j;
    }
    if (j >= line_end) return line_end + 1;
    start = j + 1;
  }
}

std::string printable(std::string_view text) {
  std::string out;
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\r') {
      out += "\\r";
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7F) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    } else {
      out += c;
    }
  }
  return out;
}

std::string field_excerpt(std::string_view field) {
  constexpr std::size_t kWhole = 64, kKept = 48;
  if (field.size() <= kWhole) return printable(field);
  std::size_t kept = kKept;
  while (kept > 0 && (static_cast<unsigned char>(field[kept]) & 0xC0) == 0x80) --kept;  // UTF-8
  return printable(field.substr(0, kept)) + "... (" + std::to_string(field.size()) + " bytes)";
}

std::string unquote(std::string_view field) {
  field = trim(field);
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
    field = field.substr(1, field.size() - 2);
    std::string out;
    out.reserve(field.size());
    for (std::size_t i = 0; i < field.size(); ++i) {
      out.push_back(field[i]);
      if (field[i] == '"' && i + 1 < field.size() && field[i + 1] == '"') ++i;
    }
    return out;
  }
  return std::string(field);
}

std::optional<double> parse_number(std::string_view field, NumberProblem* problem) {
  const auto fail = [problem](NumberProblem p) -> std::optional<double> {
    if (problem) *problem = p;
    return std::nullopt;
  };
  if (problem) *problem = NumberProblem::kNone;
  field = trim(field);
  if (field.size() >= 2 && field.front() == '"' && field.back() == '"') {
    field = trim(field.substr(1, field.size() - 2));
  }
  if (field.empty()) return fail(NumberProblem::kEmpty);
  if (field.front() == '+') {
    // from_chars takes no '+', but takes a '-': "+-5" is no number.
    field.remove_prefix(1);
    if (field.empty() || field.front() == '-' || field.front() == '+')
      return fail(NumberProblem::kNotANumber);
  }
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
  if (ptr != field.data() + field.size()) return fail(NumberProblem::kNotANumber);
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves v untouched: a decimal too small for a subnormal is its nearest
    // double, 0 with its sign; one too large for a double is refused.
    if (beyond_largest(field)) return fail(NumberProblem::kOutOfRange);
    return field.front() == '-' ? -0.0 : 0.0;
  }
  if (ec != std::errc()) return fail(NumberProblem::kNotANumber);
  return v;
}

void append_number(std::string* out, double v) {
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, ec == std::errc() ? ptr : buf);
}

}  // namespace setloc::cli
