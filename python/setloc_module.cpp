// The Python module `setloc`: locate() returns what `setloc locate` writes as JSON, as Python
// objects, from the command's own scene reader and JSON writer (tools/cli); triangulate() runs
// the planar batch solvers over an (n, 3) array of bearings. Bad input raises ValueError whose
// message starts with the JSON path (or the argument) of the problem.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/locate.hpp"
#include "cli/scene_json.hpp"
#include "cli/triangulate.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/planar/bearings_check.hpp"
#include "setloc/planar/fix.hpp"
#include "setloc/version.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

// A Python str as UTF-8, or InvalidInput(where, "<what> is not valid UTF-8 text") for one that
// has none (a lone surrogate such as '\ud800').
std::string utf8(const py::handle& str, const std::string& where, const std::string& what) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(str.ptr(), &size);
  if (data == nullptr) {
    PyErr_Clear();
    throw setloc::InvalidInput(where, what + " is not valid UTF-8 text");
  }
  return std::string(data, static_cast<std::size_t>(size));
}

// A Python value as JSON: dict, list, tuple, str, bool, int, float, None, and anything
// with tolist() (numpy arrays and scalars). Non-finite floats stay numbers so that the
// scene reader names their path.
json to_json(const py::handle& v, const std::string& path, int depth = 0) {
  if (depth > 64) throw setloc::InvalidInput(path, "nesting deeper than 64 levels");
  if (v.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) {
    try {
      return v.cast<long long>();
    } catch (const py::cast_error&) {
    }
    // Beyond long long: a double if it fits (PyLong_AsDouble raises OverflowError otherwise).
    const double d = PyLong_AsDouble(v.ptr());
    if (d == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw setloc::InvalidInput(path.empty() ? "scene" : path,
                                 "integer out of the range of a double");
    }
    return d;
  }
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return utf8(v, path.empty() ? "scene" : path, "the string");
  if (py::isinstance<py::dict>(v)) {
    json out = json::object();
    for (const auto& [key, value] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key))
        throw setloc::InvalidInput(path.empty() ? "scene" : path, "keys must be strings");
      const std::string k = utf8(key, path.empty() ? "scene" : path, "a key");
      out[k] = to_json(value, path.empty() ? k : path + "." + k, depth + 1);
    }
    return out;
  }
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    json out = json::array();
    std::size_t i = 0;
    for (const auto& item : v) {
      out.push_back(to_json(item, path + "[" + std::to_string(i) + "]", depth + 1));
      ++i;
    }
    return out;
  }
  if (py::hasattr(v, "tolist")) return to_json(v.attr("tolist")(), path, depth + 1);
  throw setloc::InvalidInput(
      path.empty() ? "scene" : path,
      "expected a JSON value, got a Python " + std::string(py::str(v.get_type().attr("__name__"))));
}

py::object locate(const py::object& scene, std::optional<double> epsilon, const std::string& method,
                  bool all_stops, std::size_t max_boxes, double deadline_seconds, int threads) {
  const json j = py::isinstance<py::str>(scene)
                     ? setloc::cli::parse_json_text(utf8(scene, "scene", "the JSON text"))
                     : to_json(scene, "");
  const setloc::cli::SceneInput in = setloc::cli::scene_from_json(j);
  if (!in.warnings.empty()) {
    const py::object warn = py::module_::import("warnings").attr("warn");
    for (const auto& w : in.warnings) warn(w);
  }
  setloc::LocateOptions options;
  if (method == "contract") {
    options.method = setloc::PavingMethod::kContract;
  } else if (method == "bisect") {
    options.method = setloc::PavingMethod::kBisect;
  } else {
    throw setloc::InvalidInput("method", "expected contract or bisect, got '" + method + "'");
  }
  if (in.epsilon) options.epsilon = *in.epsilon;
  if (epsilon) options.epsilon = *epsilon;
  options.all_stops = all_stops;
  options.max_boxes = max_boxes;
  options.deadline_seconds = deadline_seconds;
  options.threads = threads;
  std::string text;
  {
    py::gil_scoped_release release;
    text = setloc::cli::result_to_json(in.scene, setloc::locate(in.scene, options)).dump();
  }
  return py::module_::import("json").attr("loads")(text);
}

constexpr double kStatusOk = 0.0, kStatusSingular = 1.0, kStatusInvalid = 2.0;

py::array_t<double> triangulate(const py::object& beacons_in, const py::object& bearings_in,
                                const std::string& method, const std::string& inconsistent) {
  // A flat sequence of 6 numbers or 3 rows of x, y; not [[X1, X2, X3], [Y1, Y2, Y3]].
  const auto beacons_array =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(beacons_in);
  const bool flat = beacons_array && beacons_array.ndim() == 1 && beacons_array.shape(0) == 6;
  const bool three_rows = beacons_array && beacons_array.ndim() == 2 &&
                          beacons_array.shape(0) == 3 && beacons_array.shape(1) == 2;
  if (!flat && !three_rows) {
    std::string got = "not an array of numbers";
    if (beacons_array) {
      got = "shape (";
      for (py::ssize_t d = 0; d < beacons_array.ndim(); ++d)
        got += (d ? ", " : "") + std::to_string(beacons_array.shape(d));
      got += beacons_array.ndim() == 1 ? ",)" : ")";
    }
    throw setloc::InvalidInput("beacons",
                               "expected 6 numbers X1,Y1,X2,Y2,X3,Y3 or a 3x2 array (3 rows of x, "
                               "y), got " +
                                   got);
  }
  setloc::planar::Beacons beacons{};
  for (int k = 0; k < 3; ++k)
    beacons[k] = {beacons_array.data()[2 * k], beacons_array.data()[2 * k + 1]};
  // The command's --beacons checks: not finite, coincident, too close or too far apart.
  setloc::planar::check_beacons(beacons, "beacons");
  const auto bearings =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(bearings_in);
  if (!bearings || bearings.ndim() != 2 || bearings.shape(1) != 3) {
    throw setloc::InvalidInput("bearings",
                               "expected an (n, 3) array of lambda1, lambda2, "
                               "lambda3 in degrees");
  }
  setloc::cli::PlanarMethod m = setloc::cli::PlanarMethod::kGgt;
  if (method == "total") {
    m = setloc::cli::PlanarMethod::kTotal;
  } else if (method != "ggt") {
    throw setloc::InvalidInput("method", "expected ggt or total, got '" + method + "'");
  }
  if (inconsistent != "ok" && inconsistent != "invalid")
    throw setloc::InvalidInput("inconsistent",
                               "expected ok or invalid, got '" + inconsistent + "'");
  const bool inconsistent_invalid = inconsistent == "invalid";
  const auto n = static_cast<std::size_t>(bearings.shape(0));
  py::array_t<double> out({static_cast<py::ssize_t>(n), py::ssize_t{4}});
  const double* in = bearings.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    // Rows with a non-finite bearing are "invalid" without reaching the solver, as in the command.
    std::vector<setloc::planar::Bearings> rows;
    std::vector<std::size_t> where;
    rows.reserve(n);
    where.reserve(n);
    constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < n; ++i) {
      const std::array<double, 3> deg = {in[3 * i], in[3 * i + 1], in[3 * i + 2]};
      o[4 * i] = o[4 * i + 1] = o[4 * i + 2] = kNan;
      o[4 * i + 3] = kStatusInvalid;
      if (!std::isfinite(deg[0]) || !std::isfinite(deg[1]) || !std::isfinite(deg[2])) continue;
      rows.push_back(setloc::cli::bearings_from_degrees(deg));
      where.push_back(i);
    }
    std::vector<setloc::planar::Fix> fixes(rows.size());
    setloc::cli::solve_fixes(m, beacons, rows, fixes);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const setloc::planar::Fix& f = fixes[r];
      double* row = o + 4 * where[r];
      // A fix half a turn off a measured bearing: no pose gives these bearings (the command's
      // "no pose sees the beacons at these bearings"), ok unless inconsistent="invalid".
      if (f.status == setloc::planar::FixStatus::kOk &&
          (!inconsistent_invalid || setloc::planar::unseen_bearing(beacons, f, rows[r]) < 0)) {
        row[0] = f.x;
        row[1] = f.y;
        row[2] = setloc::cli::heading_degrees(f);
        row[3] = kStatusOk;
      } else {
        row[3] =
            f.status == setloc::planar::FixStatus::kSingular ? kStatusSingular : kStatusInvalid;
        // x, y, theta stay NaN.
      }
    }
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(setloc, m) {
  m.doc() =
      "Guaranteed localization of vehicles from beacon angles (the setloc engine).\n\n"
      "locate(scene) -> dict: what `setloc locate` writes as JSON (docs/cli.md, docs/handoff.md).\n"
      "triangulate(beacons, bearings) -> (n, 4) array: x, y, theta (degrees), status.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const setloc::InvalidInput& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("locate", &locate, py::arg("scene"), py::kw_only(), py::arg("epsilon") = py::none(),
        py::arg("method") = "contract", py::arg("all_stops") = false,
        py::arg("max_boxes") = std::size_t{1'000'000}, py::arg("deadline_seconds") = 120.0,
        py::arg("threads") = 0,
        R"(Every pose consistent with a scene (a dict or JSON text, docs/cli.md "Scene").

Returns the same content as `setloc locate`'s JSON, as Python objects: "status",
"stops" (candidates with their guaranteed boxes), "stats" and, when the status is
"unique", "pose" with "covariance", "covariance_from" and "ros" (position,
orientation_xyzw, 36 covariance numbers in geometry_msgs/PoseWithCovariance order).
An "incomplete" result (a limit was hit) is returned, not raised.
Raises ValueError, its message starting with the JSON path, for unusable input.)");
  m.def("triangulate", &triangulate, py::arg("beacons"), py::arg("bearings"), py::kw_only(),
        py::arg("method") = "ggt", py::arg("inconsistent") = "ok",
        R"(Planar three-beacon fixes, one per row, as `setloc triangulate` computes them.

beacons: 6 numbers X1, Y1, X2, Y2, X3, Y3, or a 3x2 array (3 rows of x, y); bearings: an
(n, 3) array of lambda1, lambda2, lambda3 in degrees, counterclockwise from the heading (any
value, modulo 360); method: "ggt" (the improved GGT, default) or "total"; inconsistent:
what bearings that no pose gives (the fix seeing a beacon half a turn off its bearing) get,
"ok" (the fix, the default) or "invalid", as the command's --inconsistent.
Returns an (n, 4) float64 array x, y, theta, status: theta in degrees in (-180, 180],
status STATUS_OK (0), STATUS_SINGULAR (1) or STATUS_INVALID (2: a non-finite bearing, or
with inconsistent="invalid" bearings that no pose gives), as the command marks its rows ok,
singular, invalid; x, y, theta are NaN unless the status is STATUS_OK.
Raises ValueError for beacons of another shape and for beacons the command's --beacons
rejects (not finite, coincident or nearly, too close together or too far apart).)");
  m.attr("STATUS_OK") = kStatusOk;
  m.attr("STATUS_SINGULAR") = kStatusSingular;
  m.attr("STATUS_INVALID") = kStatusInvalid;
  m.attr("__version__") = setloc::version();
}
