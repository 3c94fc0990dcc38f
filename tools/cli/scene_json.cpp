#include "cli/scene_json.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"
#include "setloc/error.hpp"

namespace setloc::cli {
namespace {

using nlohmann::json;

constexpr int kMaxDepth = 64;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInput(path + ": " + what);
}

std::string type_name(const json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

double number(const json& v, const std::string& path) {
  if (!v.is_number()) fail(path, "expected a number, got " + type_name(v));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(path, "expected a finite number");
  return d;
}

const json& member(const json& obj, const std::string& key, const std::string& path) {
  const auto it = obj.find(key);
  if (it == obj.end()) fail(child(path, key), "missing");
  return *it;
}

const json& array_of(const json& v, std::size_t n, const std::string& path, const char* what) {
  if (!v.is_array())
    fail(path, std::string("expected an array of ") + what + ", got " + type_name(v));
  if (v.size() != n) {
    fail(path, "expected " + std::to_string(n) + " " + what + ", got " + std::to_string(v.size()));
  }
  return v;
}

void check_keys(const json& obj, const std::string& path, const std::set<std::string>& known,
                std::vector<std::string>* warnings) {
  for (const auto& [key, value] : obj.items()) {
    if (!known.count(key)) {
      // Shown as a message quotes a field: escaped and cut (a key may be a megabyte long).
      warnings->push_back(child(path, field_excerpt(key)) + ": unknown key, ignored");
    }
  }
}

// An array of at least `min` and at most `max` entries.
const json& array_between(const json& v, std::size_t min, std::size_t max, const std::string& path,
                          const char* what) {
  if (!v.is_array())
    fail(path, std::string("expected an array of ") + what + ", got " + type_name(v));
  if (v.size() < min) {
    fail(path, "expected at least " + std::to_string(min) + " " + what + ", got " +
                   std::to_string(v.size()));
  }
  if (v.size() > max) {
    fail(path, "expected at most " + std::to_string(max) + " " + what + ", got " +
                   std::to_string(v.size()));
  }
  return v;
}

const json& object(const json& v, const std::string& path) {
  if (!v.is_object())
    fail(path.empty() ? "(top level)" : path, "expected an object, got " + type_name(v));
  return v;
}

Eigen::Vector3d vector3(const json& v, const std::string& path) {
  array_of(v, 3, path, "numbers");
  return {number(v[0], index(path, 0)), number(v[1], index(path, 1)), number(v[2], index(path, 2))};
}

std::string string_of(const json& v, const std::string& path) {
  if (!v.is_string()) fail(path, "expected a string, got " + type_name(v));
  return v.get<std::string>();
}

void read_angles(const json& root, Scene* s, std::vector<std::string>* warnings) {
  if (root.contains("angles")) {
    const json& a = object(root["angles"], "angles");
    check_keys(a, "angles", {"unit", "horizontal", "vertical", "hz_zero"}, warnings);
    if (a.contains("unit")) {
      const std::string u = string_of(a["unit"], "angles.unit");
      const auto unit = angle_unit_from(u);
      if (!unit)
        fail("angles.unit", "expected deg, gon, rad, mil or dms, got \"" + field_excerpt(u) + "\"");
      s->angles.unit = *unit;
    }
    if (a.contains("horizontal")) {
      const std::string h = string_of(a["horizontal"], "angles.horizontal");
      if (h != "ccw" && h != "cw")
        fail("angles.horizontal", "expected ccw or cw, got \"" + field_excerpt(h) + "\"");
      s->angles.horizontal = h == "cw" ? HorizontalSense::kCw : HorizontalSense::kCcw;
    }
    if (a.contains("vertical")) {
      const std::string v = string_of(a["vertical"], "angles.vertical");
      if (v != "elevation" && v != "zenith")
        fail("angles.vertical", "expected elevation or zenith, got \"" + field_excerpt(v) + "\"");
      s->angles.vertical = v == "zenith" ? VerticalAngle::kZenith : VerticalAngle::kElevation;
    }
    if (a.contains("hz_zero")) {
      s->angles.hz_zero = number(a["hz_zero"], "angles.hz_zero");
      // Here, not at the first reading that subtracts it (a DMS value with 60 minutes).
      try {
        angle_to_rad(s->angles.hz_zero, s->angles.unit);
      } catch (const InvalidInput& e) {
        fail("angles.hz_zero", std::string(e.what()).substr(e.where().size() + 2));
      }
    }
  }
  const bool has_bound = root.contains("angle_error_arcsec");
  if (has_bound) {
    const json& err = object(root["angle_error_arcsec"], "angle_error_arcsec");
    check_keys(err, "angle_error_arcsec", {"azimuth", "elevation"}, warnings);
    s->azimuth_error_arcsec =
        number(member(err, "azimuth", "angle_error_arcsec"), "angle_error_arcsec.azimuth");
    s->elevation_error_arcsec =
        number(member(err, "elevation", "angle_error_arcsec"), "angle_error_arcsec.elevation");
  }
  if (root.contains("bound_sigmas")) {
    s->bound_sigmas = number(root["bound_sigmas"], "bound_sigmas");
    if (has_bound)
      warnings->push_back("bound_sigmas: not used, angle_error_arcsec gives the bounds");
  }
  if (root.contains("angle_sigma")) {
    const json& g = object(root["angle_sigma"], "angle_sigma");
    check_keys(g, "angle_sigma", {"hz", "v", "unit"}, warnings);
    AngleSigma sigma;
    sigma.hz = number(member(g, "hz", "angle_sigma"), "angle_sigma.hz");
    sigma.v = number(member(g, "v", "angle_sigma"), "angle_sigma.v");
    const std::string u = string_of(member(g, "unit", "angle_sigma"), "angle_sigma.unit");
    const auto unit = sigma_unit_from(u);
    if (!unit)
      fail("angle_sigma.unit", "expected arcsec, mgon or mrad, got \"" + field_excerpt(u) + "\"");
    sigma.unit = *unit;
    if (has_bound) {
      warnings->push_back("angle_sigma: ignored, angle_error_arcsec gives the bounds");
    } else {
      s->angle_sigma = sigma;
    }
  }
  if (!has_bound && !s->angle_sigma) fail("angle_error_arcsec", "missing (or give angle_sigma)");
}

Direction measurement_of(const json& mj, const std::string& p, const Scene& s,
                         std::vector<std::string>* warnings) {
  check_keys(mj, p, {"azimuth_deg", "elevation_deg", "hz", "v", "point", "slope_distance", "time"},
             warnings);
  const bool reading = mj.contains("hz") || mj.contains("v");
  if (reading && (mj.contains("azimuth_deg") || mj.contains("elevation_deg")))
    fail(p,
         "a reading (hz and v) or a direction (azimuth_deg and elevation_deg), not keys of both");
  if (!reading) {
    Direction d;
    d.azimuth_deg = number(member(mj, "azimuth_deg", p), child(p, "azimuth_deg"));
    d.elevation_deg = number(member(mj, "elevation_deg", p), child(p, "elevation_deg"));
    return d;
  }
  const Reading r{number(member(mj, "hz", p), child(p, "hz")),
                  number(member(mj, "v", p), child(p, "v"))};
  try {
    return measured_direction(r, s.angles);
  } catch (const InvalidInput& e) {
    throw InvalidInput(child(p, e.what()));
  }
}

}  // namespace

namespace {

// "line L, column C" of text[at].
std::string place(std::string_view text, std::size_t at) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// The string that opens at text[open]: where it closes (npos when it does not), and whether a
// colon follows it (a key, when it stands in an object).
struct StringAt {
  std::size_t close = std::string_view::npos;
  bool key = false;
};

StringAt read_string(std::string_view text, std::size_t open) {
  const std::size_t n = text.size();
  std::size_t i = open + 1;
  for (; i < n && text[i] != '"'; ++i)
    if (text[i] == '\\') ++i;
  if (i >= n) return {};
  std::size_t after = i + 1;
  while (after < n &&
         (text[after] == ' ' || text[after] == '\t' || text[after] == '\n' || text[after] == '\r'))
    ++after;
  return {i, after < n && text[after] == ':'};
}

// In one pass over the text before parsing: the nesting limit, and a key written twice in one
// object (the parser would keep the last one, silently). nlohmann's parser with a callback (the
// other way to check the nesting) scans the enclosing array at the end of every object, which
// makes an array of n objects cost n^2 (10^5 measurements took seconds). Brackets inside strings
// do not count; keys are compared as written (one spelt with an escape is another key here); a
// malformed text is left to the parser's message.
void check_structure(std::string_view text) {
  std::vector<bool> is_object;                             // per open bracket
  std::vector<std::unordered_set<std::string_view>> keys;  // per open bracket (objects only)
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = text[i];
    if (ch == '"') {
      const std::size_t open = i;
      const StringAt str = read_string(text, open);
      if (str.close == std::string_view::npos) return;  // unterminated: the parser says where
      i = str.close;
      if (str.key && !is_object.empty() && is_object.back()) {
        const std::string_view key = text.substr(open + 1, i - open - 1);
        if (!keys.back().insert(key).second) {
          throw InvalidInput(place(text, open) + ": the key \"" + std::string(key.substr(0, 64)) +
                             "\" appears twice in one object");
        }
      }
    } else if (ch == '[' || ch == '{') {
      if (is_object.size() >= static_cast<std::size_t>(kMaxDepth)) {
        throw InvalidInput(place(text, i) + ": nesting deeper than " + std::to_string(kMaxDepth) +
                           " levels");
      }
      is_object.push_back(ch == '{');
      keys.emplace_back();
    } else if ((ch == ']' || ch == '}') && !is_object.empty()) {
      is_object.pop_back();
      keys.pop_back();
    }
  }
}

// Where a number spelt `token` first stands outside a string, and its JSON path (as the
// readers below spell it: key.key[i], each key decoded and cut to 64 characters, "" for an
// empty one); npos when it does not.
struct NumberAt {
  std::size_t at = std::string_view::npos;
  std::string path;
};

// A key as the parser reads it (escapes decoded), from its quoted spelling; cut to 64 characters,
// control characters shown as escapes.
std::string decoded_key(std::string_view quoted) {
  std::string key;
  try {
    key = json::parse(quoted).get<std::string>();
  } catch (const json::exception&) {
    key = std::string(quoted.substr(1, quoted.size() - 2));
  }
  if (key.empty()) return "\"\"";
  return printable(key.substr(0, 64));
}

NumberAt find_number(std::string_view text, std::string_view token) {
  struct Frame {
    bool object;
    std::string key;    // objects: the last key read
    std::size_t index;  // arrays: the element being read
  };
  std::vector<Frame> frames;
  const std::size_t n = text.size();
  // The lexer ends a number at the first character that cannot continue it, and one starts only
  // where no number goes on (after a bracket, a comma, a colon, blanks or a byte order mark).
  const auto in_number = [](char c) {
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
  };
  for (std::size_t i = 0; i < n; ++i) {
    const char ch = text[i];
    if (ch == '"') {
      const std::size_t open = i;
      const StringAt str = read_string(text, open);
      if (str.close == std::string_view::npos) break;
      i = str.close;
      if (str.key && !frames.empty() && frames.back().object)
        frames.back().key = decoded_key(text.substr(open, i - open + 1));
    } else if (ch == '[' || ch == '{') {
      frames.push_back({ch == '{', {}, 0});
    } else if (ch == ']' || ch == '}') {
      if (!frames.empty()) frames.pop_back();
    } else if (ch == ',') {
      if (!frames.empty() && !frames.back().object) ++frames.back().index;
    } else if ((i == 0 || !in_number(text[i - 1])) && text.substr(i, token.size()) == token &&
               (i + token.size() == n || !in_number(text[i + token.size()]))) {
      NumberAt out;
      out.at = i;
      for (const Frame& f : frames)
        out.path = f.object ? child(out.path, f.key) : index(out.path, f.index);
      return out;
    }
  }
  return {};
}

}  // namespace

json parse_json_text(std::string_view text) {
  // nlohmann's lexer takes a NUL byte for the end of the input: text after one would be ignored
  // and a NUL first would read as "unexpected end of input". JSON text has no raw NUL anywhere.
  if (const auto nul = text.find('\0'); nul != std::string_view::npos)
    throw InvalidInput(place(text, nul) + ": a NUL byte (JSON text holds none)");
  check_structure(text);
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    // e.byte is 1-based; name the line and column as well.
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    // "[json.exception.parse_error.101] parse error at line 1, column 14: syntax error ...":
    // the place is ours already, the reason is what follows it.
    std::string what = e.what();
    if (const auto at_place = what.find("parse error at "); at_place != std::string::npos) {
      if (const auto colon = what.find(": ", at_place); colon != std::string::npos)
        what = what.substr(colon + 2);
    } else if (const auto pos = what.find("error: "); pos != std::string::npos) {
      what = what.substr(pos + 7);
    }
    throw InvalidInput(place(text, at) + ": invalid JSON: " + what);
  } catch (const json::exception& e) {
    // out_of_range for a number beyond double (found by fuzz_scene), and the like.
    std::string what = e.what();
    const auto pos = what.find("] ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    // "number overflow parsing '1e400'" has no place: the first number spelt so outside a string
    // is the one (the parser reads in order), named by its place and its JSON path.
    const auto q1 = what.find('\''), q2 = what.rfind('\'');
    if (what.starts_with("number overflow") && q1 != std::string::npos && q2 > q1 + 1) {
      const std::string token = what.substr(q1 + 1, q2 - q1 - 1);
      if (const NumberAt n = find_number(text, token); n.at != std::string_view::npos) {
        throw InvalidInput(place(text, n.at) + ": " + (n.path.empty() ? "the text" : n.path) +
                           " is out of range (beyond the largest double): '" + token + "'");
      }
    }
    throw InvalidInput("invalid JSON: " + what);
  }
}

SceneInput scene_from_json(const json& root) {
  SceneInput in;
  Scene& s = in.scene;
  object(root, "");
  check_keys(root, "",
             {"beacons", "range", "angle_error_arcsec", "odometry_error", "model_noise",
              "sensor_in_vehicle", "tracked", "epsilon", "stops", "angles", "angle_sigma",
              "bound_sigmas", "target_error", "beacon_error", "outliers"},
             &in.warnings);

  const json& beacons =
      array_between(member(root, "beacons", ""), 3, kMaxBeacons, "beacons", "beacons");
  for (std::size_t k = 0; k < beacons.size(); ++k)
    s.beacons.push_back(vector3(beacons[k], index("beacons", k)));
  if (root.contains("outliers")) {
    const json& q = root["outliers"];
    if (!q.is_number_integer()) {
      fail("outliers",
           "expected a whole number (at most q measurements of a stop are "
           "spurious), got " +
               type_name(q));
    }
    const auto qv = q.get<std::int64_t>();
    if (qv < 0) fail("outliers", "must be >= 0, got " + std::to_string(qv));
    if (qv > kMaxMeasurements) {
      fail("outliers", "must be at most M - 3, got " + std::to_string(qv));
    }
    s.outliers = static_cast<int>(qv);
  }

  const json& range = array_of(member(root, "range", ""), 2, "range", "numbers");
  s.range_min = number(range[0], "range[0]");
  s.range_max = number(range[1], "range[1]");

  read_angles(root, &s, &in.warnings);

  s.odometry_error = number(member(root, "odometry_error", ""), "odometry_error");
  if (root.contains("target_error")) s.target_error = number(root["target_error"], "target_error");
  if (root.contains("beacon_error")) {
    const json& e = root["beacon_error"];
    if (e.is_number()) {
      const double bound = number(e, "beacon_error");
      // One number for every beacon: named as written, not as the first of a list.
      if (!(bound >= 0.0)) fail("beacon_error", "must be >= 0 (metres)");
      s.beacon_error.assign(s.beacons.size(), bound);
    } else {
      const json& per =
          array_of(e, s.beacons.size(), "beacon_error", "numbers (one per beacon) or one number");
      for (std::size_t k = 0; k < per.size(); ++k)
        s.beacon_error.push_back(number(per[k], index("beacon_error", k)));
    }
  }
  if (root.contains("model_noise")) s.model_noise = number(root["model_noise"], "model_noise");

  if (root.contains("sensor_in_vehicle")) {
    const json& m = object(root["sensor_in_vehicle"], "sensor_in_vehicle");
    check_keys(m, "sensor_in_vehicle", {"translation", "rpy_deg"}, &in.warnings);
    if (m.contains("translation")) {
      s.sensor_in_vehicle.translation = vector3(m["translation"], "sensor_in_vehicle.translation");
    }
    if (m.contains("rpy_deg"))
      s.sensor_in_vehicle.rpy_deg = vector3(m["rpy_deg"], "sensor_in_vehicle.rpy_deg");
  }
  if (root.contains("tracked")) {
    if (!root["tracked"].is_boolean())
      fail("tracked", "expected true or false, got " + type_name(root["tracked"]));
    s.tracked = root["tracked"].get<bool>();
  }
  if (root.contains("epsilon")) in.epsilon = number(root["epsilon"], "epsilon");

  const json& stops = member(root, "stops", "");
  if (!stops.is_array()) fail("stops", "expected an array of stops, got " + type_name(stops));
  if (stops.empty()) fail("stops", "at least one stop is needed");
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const std::string path = index("stops", i);
    const json& st = object(stops[i], path);
    check_keys(st, path, {"odometry", "measurements", "station"}, &in.warnings);
    Stop stop;
    if (st.contains("odometry")) stop.odometry = number(st["odometry"], child(path, "odometry"));
    const std::string mpath = child(path, "measurements");
    const json& ms =
        array_between(member(st, "measurements", path), 3, kMaxMeasurements, mpath, "measurements");
    for (std::size_t m = 0; m < ms.size(); ++m) {
      const std::string p = index(mpath, m);
      stop.measurements.push_back(measurement_of(object(ms[m], p), p, s, &in.warnings));
    }
    s.stops.push_back(stop);
  }
  validate(s);
  if (in.epsilon && !(*in.epsilon > 0.0)) fail("epsilon", "must be > 0");
  return in;
}

}  // namespace setloc::cli
