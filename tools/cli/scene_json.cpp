#include "cli/scene_json.hpp"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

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
      warnings->push_back(child(path, key) + ": unknown key, ignored");
    }
  }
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

}  // namespace

json parse_json_text(std::string_view text) {
  try {
    return json::parse(text.begin(), text.end(), [](int depth, json::parse_event_t, json&) {
      if (depth > kMaxDepth) {
        throw InvalidInput("nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      }
      return true;
    });
  } catch (const json::parse_error& e) {
    // e.byte is 1-based; name the line and column as well.
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("error: ");
    if (pos != std::string::npos) what = what.substr(pos + 7);
    throw InvalidInput("line " + std::to_string(line) + ", column " + std::to_string(column) +
                       ": invalid JSON: " + what);
  } catch (const json::exception& e) {
    // out_of_range for a number beyond double (found by fuzz_scene), and the like.
    std::string what = e.what();
    const auto pos = what.find("] ");
    if (pos != std::string::npos) what = what.substr(pos + 2);
    throw InvalidInput("invalid JSON: " + what);
  }
}

SceneInput scene_from_json(const json& root) {
  SceneInput in;
  Scene& s = in.scene;
  object(root, "");
  check_keys(root, "",
             {"beacons", "range", "angle_error_arcsec", "odometry_error", "model_noise",
              "sensor_in_vehicle", "tracked", "epsilon", "stops"},
             &in.warnings);

  const json& beacons = array_of(member(root, "beacons", ""), 3, "beacons", "beacons");
  for (std::size_t k = 0; k < 3; ++k) s.beacons[k] = vector3(beacons[k], index("beacons", k));

  const json& range = array_of(member(root, "range", ""), 2, "range", "numbers");
  s.range_min = number(range[0], "range[0]");
  s.range_max = number(range[1], "range[1]");

  const json& err = object(member(root, "angle_error_arcsec", ""), "angle_error_arcsec");
  check_keys(err, "angle_error_arcsec", {"azimuth", "elevation"}, &in.warnings);
  s.azimuth_error_arcsec =
      number(member(err, "azimuth", "angle_error_arcsec"), "angle_error_arcsec.azimuth");
  s.elevation_error_arcsec =
      number(member(err, "elevation", "angle_error_arcsec"), "angle_error_arcsec.elevation");

  s.odometry_error = number(member(root, "odometry_error", ""), "odometry_error");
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
    check_keys(st, path, {"odometry", "measurements"}, &in.warnings);
    Stop stop;
    if (st.contains("odometry")) stop.odometry = number(st["odometry"], child(path, "odometry"));
    const std::string mpath = child(path, "measurements");
    const json& ms = array_of(member(st, "measurements", path), 3, mpath, "measurements");
    for (std::size_t m = 0; m < 3; ++m) {
      const std::string p = index(mpath, m);
      const json& mj = object(ms[m], p);
      check_keys(mj, p, {"azimuth_deg", "elevation_deg"}, &in.warnings);
      stop.measurements[m].azimuth_deg =
          number(member(mj, "azimuth_deg", p), child(p, "azimuth_deg"));
      stop.measurements[m].elevation_deg =
          number(member(mj, "elevation_deg", p), child(p, "elevation_deg"));
    }
    s.stops.push_back(stop);
  }
  validate(s);
  if (in.epsilon && !(*in.epsilon > 0.0)) fail("epsilon", "must be > 0");
  return in;
}

}  // namespace setloc::cli
