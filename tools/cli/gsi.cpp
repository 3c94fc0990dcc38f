#include "cli/gsi.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"

namespace setloc::cli {
namespace {

struct Word {
  int index = 0;
  char unit = '.';
  char sign = '+';
  std::string data;
  std::size_t column = 0;  // 1-based, of the word's first character
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// Decimals of the data for an angle unit code (2 gon, 3 degrees, 4 DDD.MMSSs, 5 mil).
int angle_decimals(char unit) { return unit == '5' ? 4 : 5; }

// Metres per last digit for a distance unit code (0 mm, 1 ft/1000, 6 mm/10, 7 ft/10000, 8 mm/100).
struct DistanceUnit {
  int decimals;
  double to_metres;
};
std::optional<DistanceUnit> distance_unit(char unit) {
  switch (unit) {
    case '0':
      return DistanceUnit{3, 1.0};
    case '1':
      return DistanceUnit{3, 0.3048};
    case '6':
      return DistanceUnit{4, 1.0};
    case '7':
      return DistanceUnit{4, 0.3048};
    case '8':
      return DistanceUnit{5, 1.0};
    default:
      return std::nullopt;
  }
}

std::optional<AngleUnit> angle_unit(char unit) {
  switch (unit) {
    case '2':
      return AngleUnit::kGon;
    case '3':
      return AngleUnit::kDeg;
    case '4':
      return AngleUnit::kDms;
    case '5':
      return AngleUnit::kMil;
    default:
      return std::nullopt;
  }
}

class Reader {
 public:
  Reader(const std::string& file, const GsiOptions& o) : file_(file), options_(o) {}

  void block(std::string_view line, std::size_t n) {
    line_ = n;
    // Words hold printable characters and blanks separate them: a tab or a control character is
    // named where it stands (it had been counted into a word of the wrong length).
    for (std::size_t i = 0; i < line.size(); ++i) {
      const auto c = static_cast<unsigned char>(line[i]);
      if (c == '\t') fail(i, "a tab: the words of a block are separated by blanks");
      if (c < 0x20 || c >= 0x7f) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02X", c);
        fail(i, std::string(c == 0x7f || c < 0x20 ? "a control character ("
                                                  : "a byte beyond ASCII (") +
                    code + "): a block holds printable ASCII characters and blanks");
      }
    }
    std::size_t pos = 0;
    const bool gsi16 = !line.empty() && line[0] == '*';
    if (gsi16) pos = 1;
    const std::size_t length = gsi16 ? 23 : 15;
    std::map<int, Word> words;
    int first = -1;
    while (pos < line.size()) {
      if (line[pos] == ' ') {
        ++pos;
        continue;
      }
      std::size_t end = line.find(' ', pos);
      if (end == std::string_view::npos) end = line.size();
      // A word cut short at the end of a line still has the blank that ends every word.
      const bool cut_short_at_end =
          end < pos + length && line.find_first_not_of(' ', end) == std::string_view::npos;
      if (line.size() - pos < length || cut_short_at_end ||
          (line.size() - pos > length && line[pos + length] != ' ')) {
        fail(pos, "a " + std::string(gsi16 ? "GSI-16" : "GSI-8") + " word has " +
                      std::to_string(length) + " characters, this one " +
                      std::to_string(end - pos));
      }
      Word w = word(line.substr(pos, length), pos);
      if (first < 0) first = w.index;
      if (!words.emplace(w.index, w).second)
        fail(pos, "word index " + std::to_string(w.index) + " twice in one block");
      pos += length;
    }
    if (words.empty()) {
      // A blank line is no block; a '*' alone starts a GSI-16 block that holds nothing.
      if (gsi16) fail(0, "a GSI-16 block ('*') with no word after it");
      return;
    }
    any_word_ = true;
    classify(words, first);
  }

  Recording finish() {
    if (options_.per_stop > 0 && !current_.readings.empty()) {
      fail_at_where(current_.where, std::to_string(current_.readings.size()) +
                                        " measurements left over at the end; --per-stop " +
                                        std::to_string(options_.per_stop) + " groups them");
    }
    if (pending_odometry_) {
      fail_at_where(pending_odometry_where_,
                    "odometry after the last measurement: no stop follows it");
    }
    if (pending_station_) {
      fail_at_where(pending_where_, "station block after the last measurement: no stop follows it");
    }
    // A code or station block begins a stop, at the end of the file too (the stop count then
    // says that it has no measurements), unless the file has no measurement at all.
    if (!current_.readings.empty() || (!current_.where.empty() && !recording_.stops.empty()))
      close_stop();
    if (recording_.stops.empty()) {
      fail_at(file_, 1, 1,
              any_word_ ? "no measurements: no block with Hz and V (words 21, 22)"
                        : "no measurements: the recording holds no GSI word");
    }
    recording_.unit = unit_;
    return std::move(recording_);
  }

 private:
  [[noreturn]] void fail(std::size_t pos, const std::string& why) const {
    fail_at(file_, line_, pos + 1, why);
  }
  [[noreturn]] static void fail_at_where(const std::string& where, const std::string& why) {
    throw InvalidInput(where + ": " + why);
  }
  std::string where(std::size_t pos) const {
    return file_ + ":" + std::to_string(line_) + ":" + std::to_string(pos + 1);
  }

  Word word(std::string_view t, std::size_t pos) const {
    Word w;
    w.column = pos;
    if (!is_digit(t[0]) || !is_digit(t[1])) fail(pos, "word index: expected two digits");
    w.index = (t[0] - '0') * 10 + (t[1] - '0');
    for (std::size_t i = 2; i < 6; ++i) {
      if (!is_digit(t[i]) && t[i] != '.') fail(pos + i, "information characters are digits or '.'");
    }
    w.unit = t[5];
    if (t[6] != '+' && t[6] != '-') fail(pos + 6, "expected the sign, + or -");
    w.sign = t[6];
    w.data = std::string(t.substr(7));
    for (std::size_t i = 0; i < w.data.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(w.data[i]);
      if (c < 0x21 || c > 0x7e) fail(pos + 7 + i, "data: not a printable character");
    }
    return w;
  }

  double digits(const Word& w, int decimals) const {
    for (std::size_t i = 0; i < w.data.size(); ++i) {
      if (!is_digit(w.data[i])) fail(w.column + 7 + i, "data: expected digits");
    }
    std::string text =
        w.data.substr(0, w.data.size() - decimals) + "." + w.data.substr(w.data.size() - decimals);
    const auto v = parse_number(text);
    return w.sign == '-' ? -*v : *v;
  }

  double angle(const Word& w) {
    const auto unit = angle_unit(w.unit);
    if (!unit) {
      fail(w.column + 5, std::string("angle unit code '") + w.unit +
                             "': expected 2 (gon), 3 (degrees), 4 (DDD.MMSSs) or 5 (mil)");
    }
    if (unit_ && *unit_ != *unit) {
      fail(w.column + 5, std::string("angle unit ") + to_string(*unit) + " after " +
                             to_string(*unit_) + " earlier in the file");
    }
    unit_ = unit;
    const double v = digits(w, angle_decimals(w.unit));
    if (*unit == AngleUnit::kDms) {
      const std::size_t n = w.data.size();
      if (w.data[n - 5] >= '6') fail(w.column + 7 + n - 5, "DDD.MMSSs: 60 minutes or more");
      if (w.data[n - 3] >= '6') fail(w.column + 7 + n - 3, "DDD.MMSSs: 60 seconds or more");
    }
    return v;
  }

  double distance(const Word& w) const {
    const auto unit = distance_unit(w.unit);
    if (!unit) {
      fail(w.column + 5, std::string("distance unit code '") + w.unit +
                             "': expected 0, 1, 6, 7 or 8 (mm, ft/1000, mm/10, ft/10000, mm/100)");
    }
    return digits(w, unit->decimals) * unit->to_metres;
  }

  double number_text(const Word& w) const {
    // Digits and at most one '.': the sign is position 7 (not "0000-1.25" after it).
    bool point = false;
    for (std::size_t i = 0; i < w.data.size(); ++i) {
      const char c = w.data[i];
      if (is_digit(c)) continue;
      if (c != '.' || point)
        fail(w.column + 7 + i, "data: expected a number (digits and at most one '.')");
      point = true;
    }
    std::string t = w.data;
    const std::size_t nz = t.find_first_not_of('0');
    t = nz == std::string::npos ? "0" : t.substr(nz);
    if (!t.empty() && t[0] == '.') t = "0" + t;
    const auto v = parse_number(t);
    if (!v || !std::isfinite(*v)) fail(w.column + 7, "data: expected a number");
    return w.sign == '-' && *v != 0.0 ? -*v : *v;
  }

  void classify(const std::map<int, Word>& words, int first) {
    auto has = [&](int i) { return words.count(i) > 0; };
    const std::size_t col0 = words.begin()->second.column;
    // Every word's data is checked, used or not.
    std::optional<double> hz, v, sd;
    if (has(21)) hz = angle(words.at(21));
    if (has(22)) v = angle(words.at(22));
    if (has(31)) {
      sd = distance(words.at(31));
      if (words.at(31).sign == '-') fail(words.at(31).column + 6, "slope distance: must be >= 0");
    }
    for (int i : {81, 82, 83, 84, 85, 86})
      if (has(i)) distance(words.at(i));
    const bool station = has(84) || has(85) || has(86);
    if (station && !(has(84) && has(85) && has(86)))
      fail(col0, "station coordinates need all of words 84, 85 and 86");
    if (has(81) || has(82) || has(83)) {
      if (!(has(81) && has(82) && has(83)))
        fail(col0, "target coordinates need all of words 81, 82 and 83");
    }
    if (hz.has_value() != v.has_value())
      fail(col0, hz ? "Hz (word 21) without V (word 22)" : "V (word 22) without Hz (word 21)");
    // A code block's words count only where they begin a block: 41 or 42 after other words
    // would lose a stop's beginning or its odometry.
    if (first != 41) {
      for (int i : {41, 42}) {
        if (has(i)) {
          fail(words.at(i).column,
               i == 41 ? "word 41 (a code block) must begin its block"
                       : "word 42 (odometry) outside a code block: it must follow word 41 at the "
                         "beginning of a block");
        }
      }
    }
    if (first == 41) {  // a code block: a new stop, its odometry in word 42
      report_unused(words, "a code block", {41, 42});
      begin_stop(col0, "code block (41)");
      if (has(42)) {
        const double d = number_text(words.at(42));
        if (!(d >= 0.0)) fail(words.at(42).column + 6, "odometry: must be >= 0");
        set_odometry(d, where(words.at(42).column), words.at(42).column);
      }
      if (hz) fail(col0, "a code block (41) with a measurement");
      return;
    }
    if (station && !hz) {
      report_unused(words, "a station block", {11, 84, 85, 86});
      begin_stop(col0, "station block (84-86)");
      std::optional<std::array<double, 3>>& slot =
          options_.per_stop > 0 ? pending_station_ : current_.station;
      if (slot) fail(col0, "a second station block for one stop");
      slot = std::array<double, 3>{distance(words.at(84)), distance(words.at(85)),
                                   distance(words.at(86))};
      if (options_.per_stop > 0) pending_where_ = where(col0);
      return;
    }
    if (!hz) {
      recording_.warnings.push_back(
          where(col0) + ": block without Hz and V (words 21, 22): not a measurement, not used");
      return;
    }
    report_unused(words, "a measurement block", {11, 21, 22, 31});
    RecordedReading r;
    r.hz = *hz;
    r.v = *v;
    r.slope_distance = sd;
    r.where = where(col0);
    r.hz_where = where(words.at(21).column);
    r.v_where = where(words.at(22).column);
    if (has(11)) {
      std::string p = words.at(11).data;
      const std::size_t nz = p.find_first_not_of('0');
      r.point = nz == std::string::npos ? "0" : p.substr(nz);
    }
    add(r);
  }

  // A block's words that carry nothing the scene takes (in a measurement: target coordinates
  // 81-83, the beacons come from the site; station words beside Hz and V; a reflector height
  // 87, a ppm 51, ...) are checked and said, once per word index and kind of block, so that
  // nothing is dropped silently.
  void report_unused(const std::map<int, Word>& words, const char* block,
                     std::initializer_list<int> used) {
    for (const auto& [index, word] : words) {
      if (std::find(used.begin(), used.end(), index) != used.end()) continue;
      if (!unused_reported_.insert({block, index}).second) continue;
      const char* why = index >= 81 && index <= 83   ? "target coordinates: the beacons come from "
                                                       "the site"
                        : index >= 84 && index <= 86 ? "station coordinates beside Hz and V"
                                                     : "not a word the scene takes";
      recording_.warnings.push_back(where(word.column) + ": word " + std::to_string(index) +
                                    " in " + block + ": not used (" + why +
                                    "; said once per word)");
    }
  }

  void begin_stop(std::size_t col, const char* block) {
    if (options_.per_stop > 0) {
      // Stops are counted; a block only carries what the next stop takes, so it must stand
      // between two groups of K: inside one, which stop it means is a guess.
      if (!current_.readings.empty())
        fail(col, std::string("a ") + block + " inside a stop of " +
                      std::to_string(options_.per_stop) + " measurements (--per-stop " +
                      std::to_string(options_.per_stop) + "); place it before the stop's first");
      return;
    }
    if (!current_.readings.empty()) close_stop();
    if (current_.where.empty()) current_.where = where(col);
  }

  void set_odometry(double d, const std::string& at, std::size_t col) {
    std::optional<double>& slot = options_.per_stop > 0 ? pending_odometry_ : current_.odometry;
    if (slot) fail(col, "a second odometry for one stop");
    slot = d;
    (options_.per_stop > 0 ? pending_odometry_where_ : current_.odometry_where) = at;
  }

  void add(const RecordedReading& r) {
    if (current_.where.empty()) current_.where = r.where;
    current_.readings.push_back(r);
    if (options_.per_stop > 0 && static_cast<int>(current_.readings.size()) == options_.per_stop)
      close_stop();
  }

  void close_stop() {
    if (pending_odometry_) {
      current_.odometry = pending_odometry_;
      current_.odometry_where = pending_odometry_where_;
      pending_odometry_.reset();
    }
    if (pending_station_) {
      current_.station = pending_station_;
      pending_station_.reset();
    }
    recording_.stops.push_back(std::move(current_));
    current_ = RecordedStop{};
  }

  std::string file_;
  GsiOptions options_;
  std::size_t line_ = 0;
  bool any_word_ = false;
  std::optional<AngleUnit> unit_;
  std::set<std::pair<std::string, int>> unused_reported_;  // (kind of block, word) said unused
  Recording recording_;
  RecordedStop current_;
  // With --per-stop, what a code or station block gives the stop that the next K measurements
  // make.
  std::optional<double> pending_odometry_;
  std::string pending_odometry_where_;
  std::optional<std::array<double, 3>> pending_station_;
  std::string pending_where_;
};

}  // namespace

Recording read_gsi(std::string_view text, const std::string& file, const GsiOptions& options) {
  Reader reader(file, options);
  std::size_t n = 0;
  std::string_view line;
  while (next_line(&text, &n, &line)) {
    refuse_lone_cr(line, file, n);
    reader.block(line, n);
  }
  return reader.finish();
}

}  // namespace setloc::cli
