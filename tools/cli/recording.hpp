// An instrument's recording as read from a Leica GSI file or a CSV log
// (docs/cli.md, "Instruments and recordings"): readings grouped into stops,
// with the position in the file of each, so that every later complaint can
// name FILE:LINE:COLUMN. A recording and a site file make a scene.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "setloc/angles.hpp"

namespace setloc::cli {

struct RecordedReading {
  double hz = 0.0;  // in the recording's unit, as written (GSI: the digits as a decimal)
  double v = 0.0;
  std::string point;                     // the target's point number or name, if any
  std::optional<double> slope_distance;  // metres (GSI word 31)
  std::string time;                      // as written (CSV column time)
  std::string where;                     // FILE:LINE:COLUMN of the reading
  std::string hz_where;                  // FILE:LINE:COLUMN of hz, and of v
  std::string v_where;
};

struct RecordedStop {
  std::optional<double> odometry;                // metres from the previous stop
  std::string odometry_where;                    // FILE:LINE:COLUMN of the odometry, if any
  std::optional<std::array<double, 3>> station;  // GSI words 84-86, metres
  std::vector<RecordedReading> readings;
  std::string where;  // FILE:LINE:COLUMN where the stop begins
};

struct Recording {
  std::optional<AngleUnit> unit;  // the unit the file states (GSI); none for CSV
  std::vector<RecordedStop> stops;
  std::vector<std::string> warnings;  // blocks or columns read but not used, and why
};

// Takes the next line off *text, without its end, a '\r' before it and, on
// line 1, a UTF-8 byte-order mark; counts it in *number. False at the end.
bool next_line(std::string_view* text, std::size_t* number, std::string_view* line);

// The offset of the first byte of text that is not well-formed UTF-8, or npos.
std::size_t invalid_utf8_at(std::string_view text);

// The place in the recording of what a scene's JSON path names, for a scene made by
// scene_of_recording: "FILE:LINE:COLUMN: hz" for "stops[0].measurements[2].hz"; empty when the
// path is not in the stops.
std::string recording_place(const Recording& recording, const std::string& path);

// Refuses a line (as next_line gives it) that holds a carriage return: a file with CR alone
// as its line end (old Mac) would read as one line.
void refuse_lone_cr(std::string_view line, const std::string& file, std::size_t number);

// "FILE:LINE:COLUMN: why" as an InvalidInput.
[[noreturn]] void fail_at(const std::string& file, std::size_t line, std::size_t column,
                          const std::string& why);

// The scene of a recording: every key of the site (an object without "stops"),
// the recording's angle unit (which must agree with the site's, if it gives
// one), and the stops. Odometry, if given, is that of stops 1, 2, ... and
// replaces what the recording says (which must then say nothing).
nlohmann::json scene_of_recording(const nlohmann::json& site, const Recording& recording,
                                  const std::string& file,
                                  const std::vector<double>* odometry = nullptr);

}  // namespace setloc::cli
