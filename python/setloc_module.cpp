// The Python module `setloc`: locate() returns what `setloc locate` writes as JSON, as Python
// objects, from the command's own scene reader and JSON writer (tools/cli); triangulate() runs
// the planar batch solvers over an (n, 3) array of bearings. Bad input raises ValueError whose
// message starts with the JSON path (or the argument) of the problem.
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <limits>
#include <mutex>
#include <optional>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <stop_token>
#include <string>
#include <thread>
#include <utility>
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
#include "sivia/paver.hpp"

namespace py = pybind11;
using namespace pybind11::literals;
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

// An option's value as a double or a whole number: a TypeError naming the option for another type
// (pybind11's own names no argument and repeats the scene), a ValueError for one out of range.
std::string type_name(const py::handle& v) { return py::str(v.get_type().attr("__name__")); }

// Python's bool or numpy's: no number here (numpy's bool was read as 1 where Python's was refused).
bool is_bool(const py::handle& v) {
  return py::isinstance<py::bool_>(v) ||
         py::isinstance(v, py::module_::import("numpy").attr("bool_"));
}

double number_option(const py::handle& v, const std::string& name) {
  if (is_bool(v) || py::isinstance<py::str>(v) || !py::hasattr(v, "__float__"))
    throw py::type_error(name + ": expected a number, got a Python " + type_name(v));
  // Not v.cast<double>(): an int beyond a double (10**400) made pybind11's "Unable to cast".
  const double d = PyFloat_AsDouble(v.ptr());
  if (d == -1.0 && PyErr_Occurred()) {
    const bool overflow = PyErr_ExceptionMatches(PyExc_OverflowError) != 0;
    const bool wrong_type = PyErr_ExceptionMatches(PyExc_TypeError) != 0;
    if (!overflow && !wrong_type) throw py::error_already_set();
    PyErr_Clear();
    if (wrong_type)
      throw py::type_error(name + ": expected a number, got a Python " + type_name(v));
    throw setloc::InvalidInput(name, "out of the range of a double");
  }
  return d;
}

// A bool option: Python's bool or numpy's, nothing else (None, 0.5 and 2 were taken as truth
// values).
bool bool_option(const py::handle& v, const std::string& name) {
  if (!is_bool(v)) throw py::type_error(name + ": expected a bool, got a Python " + type_name(v));
  return PyObject_IsTrue(v.ptr()) == 1;
}

// A name option (method, prediction, inconsistent): a str, in any case, as the command takes it.
std::string name_option(const py::handle& v, const std::string& name) {
  if (!py::isinstance<py::str>(v))
    throw py::type_error(name + ": expected a str, got a Python " + type_name(v));
  std::string s = utf8(v, name, "the name");
  for (char& c : s) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return s;
}

long long whole_option(const py::handle& v, const std::string& name, long long lo, long long hi) {
  // int, or what has __index__ (numpy's integers); not bool, not float.
  if (is_bool(v) || PyIndex_Check(v.ptr()) == 0)
    throw py::type_error(name + ": expected a whole number, got a Python " + type_name(v));
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(v.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long n = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || n < lo || n > hi) {
    throw setloc::InvalidInput(name, "must be a whole number from " + std::to_string(lo) + " to " +
                                         std::to_string(hi) + ", not " +
                                         (overflow != 0 ? "a larger number" : std::to_string(n)));
  }
  return n;
}

// The value a name option (any case) stands for in names: "expected contract, bisect or hc4, got
// 'x'" otherwise.
template <class T, std::size_t N>
T named_option(const std::pair<const char*, T> (&names)[N], const py::object& value,
               const char* arg) {
  const std::string name = name_option(value, arg);
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i].first) return names[i].second;
    expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i].first);
  }
  throw setloc::InvalidInput(arg, "expected " + expected + ", got '" + name + "'");
}

py::object locate(const py::object& scene, const py::object& epsilon_in,
                  const py::object& method_in, const py::object& prediction_in,
                  const py::object& all_stops_in, const py::object& max_boxes_in,
                  const py::object& deadline_in, const py::object& threads_in,
                  const py::object& progress_in) {
  // The options first, each named by its argument (not "options: ..."), before the scene is read.
  setloc::LocateOptions options;
  const std::optional<double> epsilon =
      epsilon_in.is_none() ? std::nullopt
                           : std::optional<double>(number_option(epsilon_in, "epsilon"));
  options.method = named_option(setloc::kPavingMethodNames, method_in, "method");
  options.prediction = named_option(setloc::kPredictionNames, prediction_in, "prediction");
  options.all_stops = bool_option(all_stops_in, "all_stops");
  options.max_boxes = static_cast<std::size_t>(
      whole_option(max_boxes_in, "max_boxes", 1, std::numeric_limits<long long>::max()));
  options.deadline_seconds = number_option(deadline_in, "deadline_seconds");
  options.threads =
      static_cast<int>(whole_option(threads_in, "threads", 0, setloc::sivia::kMaxThreads));
  if (epsilon) options.epsilon = *epsilon;
  if (!progress_in.is_none() && !PyCallable_Check(progress_in.ptr()))
    throw py::type_error("progress: expected a callable or None, got " +
                         std::string(py::str(py::type::of(progress_in).attr("__name__"))));
  // The engine's own checks, whose reasons start with the option's name ("epsilon: must be a
  // finite number > 0"); locate() would raise them as "options: epsilon: ...".
  if (const std::string why = options.invalid_reason(); !why.empty())
    throw setloc::InvalidInput(why);
  const json j = py::isinstance<py::str>(scene)
                     ? setloc::cli::parse_json_text(utf8(scene, "scene", "the JSON text"))
                     : to_json(scene, "");
  const setloc::cli::SceneInput in = setloc::cli::scene_from_json(j);
  if (!in.warnings.empty()) {
    const py::object warn = py::module_::import("warnings").attr("warn");
    for (const auto& w : in.warnings) warn(w);
  }
  if (in.epsilon && !epsilon) options.epsilon = *in.epsilon;
  // The run goes on a thread of its own while this one, taking the GIL every 50 ms, looks for a
  // signal: Python runs its handlers only then, so Ctrl-C waited for the whole call (up to the
  // deadline) before. A handler that raises (KeyboardInterrupt) asks the run to stop, and its
  // exception is raised once the run has.
  std::stop_source stop;
  options.stop = stop.get_token();
  // The engine's progress, kept for the polling loop below, which passes it on with the GIL (the
  // engine calls it on the run's thread, which does not hold it).
  std::mutex progress_mutex;
  std::optional<setloc::LocateProgress> latest;  // not yet passed on
  std::optional<setloc::LocateProgress> last;    // the last the run reported
  if (!progress_in.is_none()) {
    options.progress = [&](const setloc::LocateProgress& p) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      latest = p;
      last = p;
    };
  }
  const auto call = [&](const setloc::LocateProgress& p) {
    progress_in(p.stop, p.stops, p.done, p.total);
  };
  const auto pass_on = [&] {
    std::optional<setloc::LocateProgress> p;
    {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      p = std::exchange(latest, std::nullopt);
    }
    if (p) call(*p);
  };
  std::string text;
  std::exception_ptr failed;
  bool interrupted = false;
  // What the progress callable (or passing it the report) threw: raised once the run has stopped,
  // not let out of the loop while the run's thread is still joinable.
  std::exception_ptr progress_failed;
  {
    py::gil_scoped_release release;
    std::promise<void> done;
    std::future<void> finished = done.get_future();
    std::thread run([&] {
      try {
        text = setloc::cli::result_to_json(in.scene, setloc::locate(in.scene, options)).dump();
      } catch (...) {
        failed = std::current_exception();
      }
      done.set_value();
    });
    while (finished.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (interrupted || progress_failed) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;  // the exception stays set until the run has stopped
        stop.request_stop();
        continue;
      }
      try {
        pass_on();
      } catch (...) {
        progress_failed = std::current_exception();
        stop.request_stop();
      }
    }
    run.join();
  }
  if (progress_failed) std::rethrow_exception(progress_failed);
  if (interrupted) throw py::error_already_set();
  if (failed) std::rethrow_exception(failed);
  if (last) call(*last);  // once at the end, with the last the run reported
  return py::module_::import("json").attr("loads")(text);
}

constexpr double kStatusOk = 0.0, kStatusSingular = 1.0, kStatusInvalid = 2.0;

// "[i, j]": where the flat (C-order) index `flat` is in an array of this shape.
std::string index_text(py::ssize_t flat, const std::vector<py::ssize_t>& shape) {
  std::vector<py::ssize_t> at(shape.size());
  for (std::size_t d = shape.size(); d-- > 0;) {
    at[d] = shape[d] == 0 ? 0 : flat % shape[d];
    flat = shape[d] == 0 ? 0 : flat / shape[d];
  }
  std::string out = "[";
  for (std::size_t d = 0; d < at.size(); ++d) {
    if (d != 0) out += ", ";
    out += std::to_string(at[d]);
  }
  out += "]";
  return out;
}

// A short repr of a value for a message (at most 40 characters).
std::string short_repr(const py::handle& v) {
  std::string r;
  try {
    r = py::repr(v);
  } catch (const py::error_already_set&) {
    return "?";
  }
  return r.size() > 40 ? r.substr(0, 37) + "..." : r;
}

// The types an element of an object array is checked against, looked up once per call.
struct NumberTypes {
  py::object np_bool, np_integer, np_floating, real;
  NumberTypes()
      : np_bool(py::module_::import("numpy").attr("bool_")),
        np_integer(py::module_::import("numpy").attr("integer")),
        np_floating(py::module_::import("numpy").attr("floating")),
        real(py::module_::import("numbers").attr("Real")) {}
};

// Why an element is not a real number the solvers can read, or "" if it is: int (within a
// double), float, numpy's integer and floating scalars, another numbers.Real (a Fraction), or
// None (a missing value, read as NaN as an empty CSV field). A bool is not a number here.
std::string why_not_a_number(const py::handle& v, const NumberTypes& t) {
  PyObject* o = v.ptr();
  if (o == Py_None || PyFloat_Check(o)) return {};
  if (PyBool_Check(o) || py::isinstance(v, t.np_bool)) return "booleans are not numbers here";
  if (PyLong_Check(o)) {
    if (PyLong_AsDouble(o) == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      return "integer out of the range of a double";
    }
    return {};
  }
  if (py::isinstance(v, t.np_integer) || py::isinstance(v, t.np_floating)) return {};
  if (PyUnicode_Check(o) || PyBytes_Check(o) || PyByteArray_Check(o)) return "text is not a number";
  if (py::isinstance(v, t.real)) return {};
  return "not a real number";  // complex numbers among others
}

// Whether nested lists and tuples hold only Python floats and ints (not bool) and numeric numpy
// arrays that are not bool: what numpy's own conversion reads as given. Anything else (a bool,
// which it would read as 0 or 1, or an object of another type) is for the element check.
bool plain_numbers(PyObject* o, const py::handle& ndarray, int depth) {
  if (PyFloat_CheckExact(o) || PyLong_CheckExact(o)) return true;
  if (depth < 32 && (PyList_CheckExact(o) || PyTuple_CheckExact(o))) {
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(o);
    PyObject** items = PySequence_Fast_ITEMS(o);
    for (Py_ssize_t i = 0; i < n; ++i)
      if (!plain_numbers(items[i], ndarray, depth + 1)) return false;
    return true;
  }
  if (Py_TYPE(o) != reinterpret_cast<PyTypeObject*>(ndarray.ptr())) return false;  // not a subclass
  const char kind = py::reinterpret_borrow<py::array>(o).dtype().kind();
  return kind == 'i' || kind == 'u' || kind == 'f';
}

// Whether nested lists and tuples hold a masked array (read as objects, its mask would be lost).
bool holds_masked(PyObject* o, const py::handle& masked_array, int depth) {
  if (depth < 32 && (PyList_Check(o) || PyTuple_Check(o))) {
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(o);
    for (const auto& item : seq)
      if (holds_masked(item.ptr(), masked_array, depth + 1)) return true;
    return false;
  }
  return py::isinstance(o, masked_array);
}

// The shape triangulate() takes as beacons, for its messages.
constexpr const char* kBeaconsExpected =
    "expected 6 numbers X1,Y1,X2,Y2,X3,Y3 or a 3x2 array (3 rows of x, y), got ";

// Numbers only, as float64: numpy's cast would take booleans, complex numbers (dropping the
// imaginary part) and numeric strings silently, and read a list's True as 1. A list or tuple
// that holds anything but plain numbers is read as an object array so that each element is
// seen as given; an object array's elements are checked one by one. Errors name the argument:
// ValueError for a value that is not a real number or rows of different lengths, TypeError for a
// masked array (its mask would be ignored). Text as a whole (a str, an array of str) gets
// `text_expected` + what it is when given (the beacons' shape message). Returns the array converted
// once (a list of a million rows is not read as Python objects twice).
py::array require_numbers(const py::object& in, const std::string& name,
                          const char* text_expected = nullptr) {
  const py::module_ np = py::module_::import("numpy");
  const py::object masked_array = np.attr("ma").attr("MaskedArray");
  const std::string masked_why =
      " is not taken (its mask would be ignored); pass a plain array, e.g. a.filled(numpy.nan)";
  if (py::isinstance(in, masked_array))
    throw py::type_error(name + ": a masked array" + masked_why);
  const auto as_array = [&](bool objects) -> py::array {
    try {
      return objects ? np.attr("asarray")(in, "dtype"_a = "object") : np.attr("asarray")(in);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
      throw setloc::InvalidInput(
          name, "not an array of numbers (" + std::string(py::str(e.value())) + ")");
    }
  };
  py::array a;
  if (py::isinstance<py::list>(in) || py::isinstance<py::tuple>(in)) {
    // numpy's own conversion where it is numeric and the lists hold plain numbers only (the
    // fast path: a million rows as objects first cost a third more); otherwise as objects.
    std::optional<py::array> plain;
    try {
      plain = np.attr("asarray")(in);
    } catch (py::error_already_set& e) {
      if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError)) throw;
    }
    const char k = plain ? plain->dtype().kind() : 'O';
    const bool numeric = k == 'i' || k == 'u' || k == 'f';
    if (!numeric || !plain_numbers(in.ptr(), np.attr("ndarray"), 0)) {
      if (holds_masked(in.ptr(), masked_array, 0))
        throw py::type_error(name + ": a masked array in a list" + masked_why);
      a = as_array(true);
    } else {
      a = *plain;
    }
  } else {
    a = as_array(false);
  }
  const char kind = a.dtype().kind();
  const std::string got = "an array of " + std::string(py::str(a.dtype()));
  if ((kind == 'U' || kind == 'S') && text_expected != nullptr)
    throw setloc::InvalidInput(name, std::string(text_expected) + got);
  if (kind == 'b' || kind == 'c' || kind == 'M' || kind == 'm' || kind == 'V' || kind == 'U' ||
      kind == 'S') {
    throw setloc::InvalidInput(name, "expected numbers, got " + got);
  }
  if (kind != 'O') return a;
  const py::array flat = np.attr("ascontiguousarray")(a).attr("reshape")(-1);
  const std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim());
  const auto* items = static_cast<PyObject* const*>(flat.data());
  const NumberTypes types;
  for (py::ssize_t i = 0; i < flat.shape(0); ++i) {
    const py::handle v(items[i]);
    const std::string at = a.ndim() == 0 ? "" : " at " + index_text(i, shape);
    if (py::isinstance(v, masked_array))  // numpy.ma.masked
      throw py::type_error(name + ": a masked value" + at + masked_why);
    if (PyList_Check(v.ptr()) || PyTuple_Check(v.ptr()) || py::isinstance<py::array>(v)) {
      throw setloc::InvalidInput(
          name, "rows of different lengths (a " + type_name(v) + at + " where a number should be)");
    }
    const std::string why = why_not_a_number(v, types);
    if (!why.empty()) {
      throw setloc::InvalidInput(name, "expected numbers, got a " + type_name(v) + " (" +
                                           short_repr(v) + ")" + at + ": " + why);
    }
  }
  try {
    return a.attr("astype")("float64");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ValueError) && !e.matches(PyExc_TypeError) &&
        !e.matches(PyExc_OverflowError))
      throw;
    throw setloc::InvalidInput(name,
                               "not an array of numbers (" + std::string(py::str(e.value())) + ")");
  }
}

py::array_t<double> triangulate(const py::object& beacons_in, const py::object& bearings_in,
                                const py::object& method_in, const py::object& inconsistent_in) {
  const py::array beacons_given = require_numbers(beacons_in, "beacons", kBeaconsExpected);
  const py::array bearings_given = require_numbers(bearings_in, "bearings");
  // A flat sequence of 6 numbers or 3 rows of x, y; not [[X1, X2, X3], [Y1, Y2, Y3]].
  const auto beacons_array =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(beacons_given);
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
    throw setloc::InvalidInput("beacons", std::string(kBeaconsExpected) + got);
  }
  setloc::planar::Beacons beacons{};
  for (int k = 0; k < 3; ++k)
    beacons[k] = {beacons_array.data()[2 * k], beacons_array.data()[2 * k + 1]};
  // The command's --beacons checks: not finite, coincident, too close or too far apart.
  setloc::planar::check_beacons(beacons, "beacons");
  const auto bearings =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(bearings_given);
  if (!bearings || bearings.ndim() != 2 || bearings.shape(1) != 3) {
    // An (n, 3) array that could not be copied as float64: memory, for a huge broadcast view.
    if (!bearings && bearings_given.ndim() == 2 && bearings_given.shape(1) == 3)
      throw setloc::InvalidInput("bearings", "cannot be copied as a C-contiguous float64 array (" +
                                                 std::to_string(bearings_given.shape(0)) +
                                                 " rows)");
    throw setloc::InvalidInput("bearings",
                               "expected an (n, 3) array of lambda1, lambda2, "
                               "lambda3 in degrees");
  }
  const setloc::cli::PlanarMethod m =
      named_option(setloc::planar::kMethodNames, method_in, "method");
  const bool inconsistent_invalid =
      named_option(setloc::cli::kInconsistentNames, inconsistent_in, "inconsistent");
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
        py::arg("method") = "contract", py::arg("prediction") = "boxes",
        py::arg("all_stops") = false, py::arg("max_boxes") = 1'000'000,
        py::arg("deadline_seconds") = 120.0, py::arg("threads") = 0,
        py::arg("progress") = py::none(),
        R"(Every pose consistent with a scene (a dict or JSON text, docs/cli.md "Scene").

Returns the same content as `setloc locate`'s JSON, as Python objects: "status",
"stops" (candidates with their guaranteed boxes), "stats" and, when the status is
"unique", "pose" with "covariance", "covariance_from" and "ros" (position,
orientation_xyzw, 36 covariance numbers in geometry_msgs/PoseWithCovariance order).
epsilon (metres; default the scene's or 0.1), method "contract", "bisect" or "hc4" (any case),
prediction "boxes" (the default) or "hull" (any case), all_stops (a bool), max_boxes (>= 1),
deadline_seconds (> 0), threads (0: all cores, at most 1024): as the command's options
(--epsilon, --method, --prediction, --all-stops, --max-boxes, --deadline, --threads).
An "incomplete" result (a limit was hit) is returned, not raised. Ctrl-C (SIGINT) stops the
run within about a second and raises KeyboardInterrupt.
progress: None or a callable progress(stop, stops, done, total), called on the calling thread
at most every 50 ms while the run goes on and once at its end, with the latest of: stop (from
0) of stops begun, and with many beacons done of total beacon triples of that stop searched
(0, 0 with three beacons). What it raises stops the run and is raised.
Raises ValueError, its message starting with the JSON path or the argument, for unusable input
or option values; TypeError for an option of the wrong type or an unknown keyword.)");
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
A None in bearings is a missing value (the row is STATUS_INVALID, as an empty field in the
command's CSV). Names are taken in any case. Raises ValueError, its message starting with the
argument, for beacons of another shape, for rows of different lengths, for any value that is
not a real number (booleans, complex numbers, strings, bytes; numpy's integer and floating
scalars are numbers), and for beacons the command's --beacons rejects (not finite, coincident
or nearly, too close together or too far apart); TypeError for a masked array (its mask would
be ignored: pass a.filled(numpy.nan)) or a name that is not a str.)");
  m.attr("STATUS_OK") = kStatusOk;
  m.attr("STATUS_SINGULAR") = kStatusSingular;
  m.attr("STATUS_INVALID") = kStatusInvalid;
  m.attr("__version__") = setloc::version();
}
