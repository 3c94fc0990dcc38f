#include "cli/recording_csv.hpp"

#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"

namespace setloc::cli {
namespace {

bool blank(std::string_view line) {
  return line.find_first_not_of(" \t") == std::string_view::npos;
}

}  // namespace

Recording read_csv_recording(std::string_view text, const std::string& file) {
  Recording rec;
  std::map<std::string, std::size_t> column;
  std::vector<std::string_view> fields;
  std::string error;
  std::set<std::string> seen_stops;
  std::string stop_value;
  std::size_t n = 0;
  bool header = true;
  std::string_view line;
  std::size_t header_line = 0;
  while (next_line(&text, &n, &line)) {
    refuse_lone_cr(line, file, n);
    if (blank(line)) continue;
    if (const std::size_t bad = invalid_utf8_at(line); bad != std::string_view::npos)
      fail_at(file, n, bad + 1, "not valid UTF-8");
    std::size_t error_at = 0;
    if (!split_csv_line(line, &fields, &error, &error_at)) fail_at(file, n, error_at + 1, error);
    auto col = [&](std::size_t i) {
      return static_cast<std::size_t>(fields[i].data() - line.data()) + 1;
    };
    if (header) {
      header = false;
      header_line = n;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name = unquote(fields[i]);
        if (!column.emplace(name, i).second) fail_at(file, n, col(i), "column " + name + " twice");
        if (name != "stop" && name != "hz" && name != "v" && name != "odometry" &&
            name != "point" && name != "time") {
          rec.warnings.push_back(file + ":" + std::to_string(n) + ":" + std::to_string(col(i)) +
                                 ": column '" + name + "' is not used");
        }
      }
      for (const char* required : {"stop", "hz", "v"}) {
        if (!column.count(required))
          fail_at(file, n, 1,
                  std::string("missing column ") + required + " (stop,hz,v are needed)");
      }
      continue;
    }
    if (fields.size() != column.size()) {
      fail_at(file, n, line.size() + 1,
              std::to_string(fields.size()) + " fields, the header has " +
                  std::to_string(column.size()));
    }
    auto number_at = [&](const char* name) {
      const std::size_t i = column.at(name);
      NumberProblem problem = NumberProblem::kNone;
      const auto v = parse_number(fields[i], &problem);
      if (problem == NumberProblem::kOutOfRange)
        fail_at(file, n, col(i), std::string(name) + ": out of range (beyond the largest double)");
      if (!v || !std::isfinite(*v))
        fail_at(file, n, col(i), std::string(name) + ": expected a finite number");
      return *v;
    };
    const std::size_t si = column.at("stop");
    const std::string stop = unquote(fields[si]);
    if (stop.empty()) fail_at(file, n, col(si), "stop: empty");
    const bool new_stop = rec.stops.empty() || stop != stop_value;
    if (new_stop) {
      if (!seen_stops.insert(stop).second) {
        fail_at(file, n, col(si),
                "stop " + stop + " again after another stop (a stop's rows must be consecutive)");
      }
      stop_value = stop;
      rec.stops.emplace_back();
      rec.stops.back().where = file + ":" + std::to_string(n) + ":" + std::to_string(col(si));
    }
    RecordedStop& s = rec.stops.back();
    if (column.count("odometry")) {
      const std::size_t oi = column.at("odometry");
      const bool empty = unquote(fields[oi]).empty();
      if (rec.stops.size() == 1 && !empty) {
        fail_at(file, n, col(oi), "odometry: must be empty at the first stop");
      } else if (rec.stops.size() > 1) {
        if (empty) {
          // Stop values are labels, compared as text ("00" is not "0"): say which stop begins.
          fail_at(file, n, col(oi),
                  "odometry: missing (distance from the previous stop" +
                      (new_stop ? "; stop '" + stop + "' begins here" : std::string()) + ")");
        }
        const double d = number_at("odometry");
        if (!(d >= 0.0)) fail_at(file, n, col(oi), "odometry: must be >= 0");
        if (new_stop) {
          s.odometry = d;
          s.odometry_where = file + ":" + std::to_string(n) + ":" + std::to_string(col(oi));
        } else if (d != *s.odometry) {
          fail_at(file, n, col(oi), "odometry: differs from the stop's first row");
        }
      }
    }
    RecordedReading r;
    r.hz = number_at("hz");
    r.v = number_at("v");
    r.where = file + ":" + std::to_string(n) + ":1";
    r.hz_where = file + ":" + std::to_string(n) + ":" + std::to_string(col(column.at("hz")));
    r.v_where = file + ":" + std::to_string(n) + ":" + std::to_string(col(column.at("v")));
    if (column.count("point")) r.point = unquote(fields[column.at("point")]);
    if (column.count("time")) r.time = unquote(fields[column.at("time")]);
    s.readings.push_back(r);
  }
  if (header) fail_at(file, 1, 1, "empty recording: expected a header row stop,hz,v");
  if (rec.stops.empty())
    fail_at(file, header_line + 1, 1, "no measurements: no row after the header");
  return rec;
}

}  // namespace setloc::cli
