#include "cli/recording.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.hpp"
#include "setloc/scene.hpp"

namespace setloc::cli {

using nlohmann::json;

bool next_line(std::string_view* text, std::size_t* number, std::string_view* line) {
  if (text->empty()) return false;
  ++*number;
  const std::size_t nl = text->find('\n');
  *line = text->substr(0, nl);
  text->remove_prefix(nl == std::string_view::npos ? text->size() : nl + 1);
  if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
  if (*number == 1 && line->substr(0, 3) == "\xEF\xBB\xBF") line->remove_prefix(3);
  return true;
}

std::size_t invalid_utf8_at(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + n >= s.size()) return i;  // cut short
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return i;
    }
    i += n + 1;
  }
  return std::string_view::npos;
}

namespace {

// The index in "[N]" at the start of *rest, which it then leaves; nullopt if there is none.
std::optional<std::size_t> take_index(std::string_view* rest) {
  if (rest->empty() || rest->front() != '[') return std::nullopt;
  std::size_t i = 1, v = 0;
  for (; i < rest->size() && (*rest)[i] >= '0' && (*rest)[i] <= '9'; ++i)
    v = v * 10 + static_cast<std::size_t>((*rest)[i] - '0');
  if (i == 1 || i >= rest->size() || (*rest)[i] != ']') return std::nullopt;
  rest->remove_prefix(i + 1);
  return v;
}

}  // namespace

std::string recording_place(const Recording& recording, const std::string& path) {
  std::string_view rest(path);
  constexpr std::string_view kStops = "stops", kMeasurements = ".measurements";
  if (rest.substr(0, kStops.size()) != kStops) return {};
  rest.remove_prefix(kStops.size());
  const auto stop = take_index(&rest);
  if (!stop || *stop >= recording.stops.size()) return {};
  const RecordedStop& s = recording.stops[*stop];
  std::string where = s.where;
  if (rest == kMeasurements) {
    // the stop's count: "FILE:LINE:COLUMN: measurements: ..."
  } else if (rest.substr(0, kMeasurements.size()) == kMeasurements) {
    rest.remove_prefix(kMeasurements.size());
    const auto m = take_index(&rest);
    if (!m || *m >= s.readings.size()) return {};
    const RecordedReading& r = s.readings[*m];
    where = r.where;
    if (rest == ".hz" && !r.hz_where.empty()) where = r.hz_where;
    if (rest == ".v" && !r.v_where.empty()) where = r.v_where;
    if (!rest.empty() && rest != ".hz" && rest != ".v") return {};  // a key of the site
  } else if (rest == ".odometry") {
    if (s.odometry_where.empty()) return {};  // not from the recording (--odometry)
    where = s.odometry_where;
  } else if (!rest.empty()) {
    return {};
  }
  if (where.empty()) return {};
  if (!rest.empty() && rest.front() == '.') rest.remove_prefix(1);
  return rest.empty() ? where : where + ": " + std::string(rest);
}

void refuse_lone_cr(std::string_view line, const std::string& file, std::size_t number) {
  if (const std::size_t cr = line.find('\r'); cr != std::string_view::npos) {
    fail_at(file, number, cr + 1,
            "a carriage return inside a line: lines end with LF or CRLF, not with CR alone");
  }
}

void fail_at(const std::string& file, std::size_t line, std::size_t column,
             const std::string& why) {
  throw InvalidInput(file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + why);
}

namespace {

// The measurements a stop of the site can hold: at least 3 directions of beacons, each of a
// distinct beacon, and at most q of no beacon, q <= M - 3 (docs/cli.md, "Many beacons"):
// 3 + q to N + q, and at most kMaxMeasurements. A site whose beacons or outliers are not yet valid
// gets the widest count; the scene's checks then refuse it with its JSON path.
struct StopCount {
  std::size_t min = 3, max = kMaxMeasurements;
  std::string text = "3 to " + std::to_string(kMaxMeasurements);
};

StopCount stop_count(const json& site) {
  StopCount c;
  const json* beacons = site.contains("beacons") ? &site["beacons"] : nullptr;
  const json* outliers = site.contains("outliers") ? &site["outliers"] : nullptr;
  const std::size_t q =
      outliers && outliers->is_number_unsigned() ? outliers->get<std::size_t>() : 0;
  if (q > kMaxMeasurements - 3) return c;  // the scene's checks name "outliers"
  c.min = 3 + q;
  const bool known = beacons && beacons->is_array() && beacons->size() >= 3;
  // With L >= 3 beacons on one line, q + L + 1 (docs/cli.md, "Many beacons"); beacons the scene's
  // checks refuse (not numbers, coincident, all on one line, a line that needs more than 16
  // measurements) leave the count to them.
  std::size_t line = 2;
  if (known && beacons->size() <= static_cast<std::size_t>(kMaxBeacons)) {
    std::vector<Eigen::Vector3d> points;
    for (const json& b : *beacons) {
      if (!b.is_array() || b.size() != 3 || !b[0].is_number() || !b[1].is_number() ||
          !b[2].is_number())
        break;
      points.emplace_back(b[0].get<double>(), b[1].get<double>(), b[2].get<double>());
      if (!points.back().allFinite()) break;
    }
    if (points.size() == beacons->size()) {
      const BeaconLines lines(points);
      const std::size_t needed =
          static_cast<std::size_t>(lines.measurements_needed(static_cast<int>(q)));
      if (lines.longest() >= 3 && static_cast<std::size_t>(lines.longest()) < points.size() &&
          needed <= static_cast<std::size_t>(kMaxMeasurements)) {
        line = static_cast<std::size_t>(lines.longest());
        c.min = needed;
      }
    }
  }
  if (known) c.max = std::max(c.min, std::min(c.max, beacons->size() + q));
  if (c.min == 3 && c.max == 3) {
    c.text = "3 (one per beacon)";
  } else {
    c.text = (c.min == c.max ? std::to_string(c.min)
                             : std::to_string(c.min) + " to " + std::to_string(c.max)) +
             " (" + (known ? std::to_string(beacons->size()) + " beacons, " : "") +
             (line >= 3 ? std::to_string(line) + " of them on one line, " : "") + "at most " +
             std::to_string(q) + " of no beacon)";
  }
  return c;
}

}  // namespace

json scene_of_recording(const json& site, const Recording& recording, const std::string& file,
                        const std::vector<double>* odometry) {
  if (!site.is_object()) throw InvalidInput("site: expected an object of scene keys");
  if (site.contains("stops"))
    throw InvalidInput("site: stops: belong to the recording, not the site");
  json scene = site;
  if (recording.unit) {
    const std::string unit = to_string(*recording.unit);
    json& angles = scene["angles"];
    if (!angles.is_object()) {
      if (!angles.is_null()) throw InvalidInput("site: angles: expected an object");
      angles = json::object();
    }
    if (angles.contains("unit") && angles["unit"] != unit) {
      // Named at the first angle word, whose unit code says it.
      const std::string at = !recording.stops.empty() && !recording.stops[0].readings.empty()
                                 ? recording.stops[0].readings[0].hz_where
                                 : file;
      throw InvalidInput(at + ": the recording's angles are in " + unit +
                         " and the site's angles.unit says " + angles["unit"].dump() +
                         "; make them agree (hz_zero is in the site's unit)");
    }
    angles["unit"] = unit;
  }
  if (recording.stops.empty()) throw InvalidInput(file + ": no measurements");
  if (odometry && odometry->size() + 1 != recording.stops.size()) {
    throw InvalidInput("--odometry: " + std::to_string(odometry->size()) + " distances for " +
                       std::to_string(recording.stops.size()) + " stops: expected " +
                       std::to_string(recording.stops.size() - 1) +
                       " (one per stop after the first)");
  }
  const StopCount count = stop_count(scene);
  json stops = json::array();
  for (std::size_t i = 0; i < recording.stops.size(); ++i) {
    const RecordedStop& s = recording.stops[i];
    const std::string stop_name = "stop " + std::to_string(i);
    if (s.readings.size() < count.min || s.readings.size() > count.max) {
      throw InvalidInput(s.where + ": " + stop_name + " has " + std::to_string(s.readings.size()) +
                         " measurements; a stop needs " + count.text);
    }
    json js = json::object();
    if (odometry) {
      if (s.odometry)
        throw InvalidInput(s.odometry_where +
                           ": odometry given in the recording and by --odometry");
      if (i > 0) js["odometry"] = (*odometry)[i - 1];
    } else if (i == 0 && s.odometry) {
      throw InvalidInput(s.odometry_where + ": the first stop has no travelled distance");
    } else if (i > 0 && !s.odometry) {
      throw InvalidInput(s.where + ": " + stop_name +
                         " has no odometry (the distance from the previous stop)");
    } else if (s.odometry) {
      js["odometry"] = *s.odometry;
    }
    if (s.station) js["station"] = {(*s.station)[0], (*s.station)[1], (*s.station)[2]};
    json ms = json::array();
    for (const RecordedReading& r : s.readings) {
      json m = {{"hz", r.hz}, {"v", r.v}};
      if (!r.point.empty()) m["point"] = r.point;
      if (r.slope_distance) m["slope_distance"] = *r.slope_distance;
      if (!r.time.empty()) m["time"] = r.time;
      ms.push_back(m);
    }
    js["measurements"] = ms;
    stops.push_back(js);
  }
  scene["stops"] = stops;
  return scene;
}

}  // namespace setloc::cli
