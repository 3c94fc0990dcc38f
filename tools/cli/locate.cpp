#include "cli/locate.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <iterator>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli/choice.hpp"
#include "cli/common.hpp"
#include "cli/exit_codes.hpp"
#include "cli/line_reader.hpp"
#include "cli/locate_summary.hpp"
#include "cli/memory_reserve.hpp"
#include "cli/ordered_pipeline.hpp"
#include "cli/picture.hpp"
#include "cli/progress_line.hpp"
#include "cli/scene_json.hpp"
#include "setloc/error.hpp"

namespace setloc::cli {
namespace {

using nlohmann::json;

json interval_json(const Interval& x) { return json::array({x.lo(), x.hi()}); }

json ivec_json(const IVector3& v) {
  return json::array({interval_json(v[0]), interval_json(v[1]), interval_json(v[2])});
}

json association_json(const Association& m) { return json::array({m[0], m[1], m[2]}); }

json vec_json(const Eigen::Vector3d& v) { return json::array({v[0], v[1], v[2]}); }

json ints_json(const std::vector<int>& v) {
  json j = json::array();
  for (const int x : v) j.push_back(x);
  return j;
}

json doubles_json(const std::vector<double>& v) {
  json j = json::array();
  for (const double x : v) j.push_back(x);
  return j;
}

json intervals_json(const std::vector<Interval>& v) {
  json j = json::array();
  for (const Interval& x : v) j.push_back(interval_json(x));
  return j;
}

// The hand-off fields (docs/handoff.md): the covariance as 6 rows and, for a
// geometry_msgs/PoseWithCovariance, position, orientation x, y, z, w and the 36 numbers.
void add_covariance(const PoseWithCovariance& p, json* pose) {
  const PoseMatrix6& C = p.covariance.matrix;
  json rows = json::array();
  for (int i = 0; i < 6; ++i) {
    json row = json::array();
    for (int k = 0; k < 6; ++k) row.push_back(C(i, k));
    rows.push_back(std::move(row));
  }
  (*pose)["covariance"] = std::move(rows);
  (*pose)["covariance_from"] = to_string(p.covariance.from);
  (*pose)["ros"] = {{"frame", "world"},
                    {"position", vec_json(p.world_T_vehicle.translation())},
                    {"orientation_xyzw", p.orientation_xyzw()},
                    {"covariance", p.ros_covariance()}};
}

// world_T_vehicle with the distances and the association it was computed for, and its
// covariance when there is one.
json pose_json(const Pose& world_T_vehicle, json r, json m,
               const std::optional<PoseCovariance>& covariance = std::nullopt) {
  const Eigen::Matrix3d& R = world_T_vehicle.rotation();
  const Eigen::Quaterniond q = world_T_vehicle.quaternion();
  json rot = json::array();
  for (int i = 0; i < 3; ++i) rot.push_back(json::array({R(i, 0), R(i, 1), R(i, 2)}));
  json j = {{"position", vec_json(world_T_vehicle.translation())},
            {"rotation", std::move(rot)},
            {"rpy_deg", vec_json(world_T_vehicle.rpy_deg())},
            {"quaternion", json::array({q.w(), q.x(), q.y(), q.z()})},
            {"r", std::move(r)},
            {"association", std::move(m)}};
  if (covariance) add_covariance({world_T_vehicle, *covariance}, &j);
  return j;
}

json candidate_json(const Candidate& c) {
  json j = {{"association", ints_json(c.matching)},
            {"spurious", ints_json(c.spurious)},
            {"r_hull", intervals_json(c.distances)},
            {"boxes", c.boxes},
            {"volume", c.volume},
            {"holds_root", c.holds_root},
            {"newton_converged", c.newton_converged},
            {"uniqueness", to_string(c.uniqueness)},
            {"position_box", ivec_json(c.enclosure.position)},
            {"rpy_deg_box", ivec_json(c.enclosure.rpy_deg)}};
  if (c.parent >= 0) j["parent"] = c.parent;
  if (c.world_T_vehicle) {
    j["pose"] =
        pose_json(*c.world_T_vehicle, doubles_json(c.r_all), ints_json(c.matching), c.covariance);
  }
  return j;
}

// The bounds the run used, as the contract asks the output to state them.
json angle_bounds_json(const Scene& s) {
  const AngleBounds b = angle_bounds(s);
  constexpr double kArcsecPerRad = 648000.0 / 3.14159265358979323846;
  json j = {{"hz_rad", b.azimuth.hi()},
            {"v_rad", b.elevation.hi()},
            {"hz_arcsec", b.azimuth.hi() * kArcsecPerRad},
            {"v_arcsec", b.elevation.hi() * kArcsecPerRad},
            {"from", s.angle_sigma ? "angle_sigma" : "angle_error_arcsec"}};
  if (s.target_error != 0.0) j["target_error"] = s.target_error;
  if (s.angle_sigma) {
    j["bound_sigmas"] = s.bound_sigmas;
    j["sigma"] = {{"hz", s.angle_sigma->hz},
                  {"v", s.angle_sigma->v},
                  {"unit", to_string(s.angle_sigma->unit)}};
  }
  return j;
}

// For the summary: the bounds used, when they are not the plain arc-second bounds.
std::string bounds_line(const json& result) {
  if (!result.contains("angle_bounds")) return "";
  const json& b = result["angle_bounds"];
  std::string line;
  char buf[160];
  if (b["from"] == "angle_sigma") {
    std::snprintf(buf, sizeof buf, "angle bounds hz %.4g\", v %.4g\" (%g x sigma %g, %g %s)",
                  b["hz_arcsec"].get<double>(), b["v_arcsec"].get<double>(),
                  b["bound_sigmas"].get<double>(), b["sigma"]["hz"].get<double>(),
                  b["sigma"]["v"].get<double>(), b["sigma"]["unit"].get<std::string>().c_str());
    line += buf;
  }
  if (b.contains("target_error")) {
    std::snprintf(buf, sizeof buf, "%starget error %g m", line.empty() ? "" : "; ",
                  b["target_error"].get<double>());
    line += buf;
  }
  if (result.contains("beacon_error")) {
    // Each beacon's bound with three beacons; with more, their range.
    const std::vector<double> e = result["beacon_error"].get<std::vector<double>>();
    line += line.empty() ? "beacon error " : "; beacon error ";
    const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
    if (e.size() <= 3) {
      for (std::size_t k = 0; k < e.size(); ++k) {
        std::snprintf(buf, sizeof buf, "%s%g", k == 0 ? "" : ", ", e[k]);
        line += buf;
      }
      line += " m";
    } else if (*lo == *hi) {
      std::snprintf(buf, sizeof buf, "%g m (each of the %zu beacons)", *lo, e.size());
      line += buf;
    } else {
      std::snprintf(buf, sizeof buf, "%g to %g m (%zu beacons)", *lo, *hi, e.size());
      line += buf;
    }
  }
  return line.empty() ? "" : line + "\n";
}

struct Outcome {
  json result;
  std::optional<LocateResult> located;  // absent for unusable input
  int exit_code = kExitOk;
  std::vector<std::string> messages;  // for standard error
  // The result stands; the command then exits 2, or 3 when memory ran out while drawing.
  int picture_exit = kExitOk;
  // Memory ran out outside the engine's steps (reading the scene, building or writing its result):
  // kMemoryLostLine is written in its place and kMemoryLost said, neither of which allocates.
  bool memory_lost = false;
};

constexpr char kMemoryLost[] = "incomplete: out of memory; nothing may be concluded";
constexpr char kMemoryLostLine[] =
    "{\"message\":\"incomplete: out of memory; nothing may be concluded\",\"status\":"
    "\"incomplete\",\"stops\":[]}\n";

// The JSON text of a result. A message may quote a scene's bytes that are not UTF-8 (a parse
// error names the byte it stopped at): they are written as U+FFFD, not thrown on, so that the
// scene still gets its line.
std::string dump_json(const json& j, int indent) {
  return j.dump(indent, ' ', false, json::error_handler_t::replace);
}

Outcome solve_text(std::string_view text, const LocateCommandOptions& options,
                   const std::string& where) {
  Outcome out;
  try {
    const SceneInput in = scene_from_json(parse_json_text(text));
    for (const auto& w : in.warnings) out.messages.push_back("warning: " + where + w);
    LocateOptions engine = options.engine;
    if (in.epsilon) engine.epsilon = *in.epsilon;
    if (options.epsilon) engine.epsilon = *options.epsilon;
    engine.keep_boxes = !options.picture.empty();
    LocateResult r = locate(in.scene, engine);
    // The engine's pavings may have run out of memory and spent the reserve; without it, the
    // unwinding of a result that finds no room could end the run (memory_reserve.hpp).
    if (!restore_memory_reserve()) {
      out.memory_lost = true;
      out.exit_code = kExitIncomplete;
      return out;
    }
    out.result = result_to_json(in.scene, r);
    if (!options.picture.empty()) {
      // A picture that cannot be written loses no result: the JSON is still written.
      try {
        write_locate_picture(options.picture, format_of(options.picture, FigureFormat::kSvg),
                             in.scene, r);
      } catch (const InvalidInput& e) {
        out.messages.push_back(where + e.what());
        out.picture_exit = kExitBadInput;
      } catch (const std::bad_alloc&) {
        out.messages.push_back(where + options.picture + ": cannot draw: out of memory");
        out.picture_exit = kExitIncomplete;
      }
    }
    if (r.status == LocateStatus::kIncomplete) {
      out.exit_code = kExitIncomplete;
      out.messages.push_back(where + "incomplete: " + r.message);
    } else if (r.status == LocateStatus::kEmpty) {
      out.messages.push_back(where + r.message);
    }
    out.located.emplace(std::move(r));  // for the summary of a single scene
  } catch (const InvalidInput& e) {
    try {
      out.exit_code = kExitBadInput;
      out.messages.push_back(where + e.what());
      out.result = {{"status", "invalid"}, {"error", where + e.what()}};
    } catch (const std::bad_alloc&) {
      out.memory_lost = true;  // no room to say what is wrong
      out.exit_code = kExitIncomplete;
    }
  } catch (const std::bad_alloc&) {
    // Outside the engine's own steps (which report the stops done): reading the scene or building
    // the result. The scene gets its line, incomplete, and the batch goes on; nothing here may
    // allocate (or free a JSON value, whose destructor allocates).
    out.memory_lost = true;
    out.exit_code = kExitIncomplete;
  }
  return out;
}

int worst(int a, int b) {
  // bad input outranks a resource limit, which outranks success
  auto rank = [](int c) {
    return c == kExitBadInput ? 3 : c == kExitIncomplete ? 2 : c == kExitOk ? 0 : 4;
  };
  return rank(a) >= rank(b) ? a : b;
}

void print_messages(const Outcome& o) {
  for (const auto& m : o.messages) std::fprintf(stderr, "%s\n", m.c_str());
}

// --output FILE, or standard output.
class JsonSink {
 public:
  explicit JsonSink(const std::string& path) : path_(path) {
    if (path.empty()) return;
    file_ = std::fopen(path.c_str(), "wb");
    if (!file_) fail();
  }
  ~JsonSink() {
    if (file_) std::fclose(file_);
  }
  JsonSink(const JsonSink&) = delete;
  JsonSink& operator=(const JsonSink&) = delete;

  std::FILE* get() const { return file_ ? file_ : stdout; }
  void close() {
    if (!file_) return;
    std::FILE* f = std::exchange(file_, nullptr);
    if (std::ferror(f) != 0 || std::fclose(f) != 0) fail();
  }

 private:
  [[noreturn]] void fail() const {
    throw InvalidInput("--output: cannot write " + path_ + ": " + std::strerror(errno));
  }
  std::string path_;
  std::FILE* file_ = nullptr;
};

void write_text(const std::string& s, std::FILE* out) { std::fwrite(s.data(), 1, s.size(), out); }

int run_text(const LocateCommandOptions& options, const std::string& text,
             const std::string& name) {
  const LocateOutput where = choose_output(options, isatty(fileno(stdout)) != 0);
  JsonSink sink(options.output);
  // On a terminal, a run longer than a second says how far it has come (a thread of its own keeps
  // the line moving; the engine's callback only stores its report, and cannot throw).
  std::optional<ProgressTicker> progress;
  LocateCommandOptions run = options;
  if (isatty(fileno(stderr)) != 0) {
    progress.emplace(stderr);
    run.engine.progress = [&progress](const LocateProgress& p) { progress->report(p); };
  }
  Outcome o = solve_text(text, run, name + ": ");
  if (progress) progress->stop();
  print_messages(o);
  if (o.memory_lost) {
    std::fprintf(stderr, "%s: %s\n", name.c_str(), kMemoryLost);
    if (where.json_on_stdout || !options.output.empty()) std::fputs(kMemoryLostLine, sink.get());
    sink.close();
    return kExitIncomplete;
  }
  if (o.exit_code == kExitBadInput) return kExitBadInput;  // nothing to print but the message
  if (where.summary_on_stdout && o.located) {
    write_text(locate_summary(*o.located), stdout);
    write_text(bounds_line(o.result), stdout);
  }
  if (where.json_on_stdout || !options.output.empty()) {
    try {
      write_text(dump_json(o.result, options.compact ? -1 : 2) + "\n", sink.get());
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "%s: %s\n", name.c_str(), kMemoryLost);
      std::fputs(kMemoryLostLine, sink.get());  // compact, as every such line
      sink.close();
      return kExitIncomplete;
    }
  }
  sink.close();
  return o.picture_exit != kExitOk ? o.picture_exit : o.exit_code;
}

int run_single(const LocateCommandOptions& options, std::FILE* in, const std::string& name) {
  std::string text;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, in)) > 0) {
    text.append(buf, n);
    if (text.size() > (std::size_t{64} << 20))
      throw InvalidInput(name + ": scene larger than 64 MiB");
  }
  // A read that failed (a directory, a closed descriptor) is no empty scene.
  if (std::ferror(in) != 0) throw InvalidInput(name + ": read error: " + std::strerror(errno));
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InvalidInput(name + ": empty input, expected a scene object");
  return run_text(options, text, name);
}

struct Line {
  std::string text;
  std::size_t number = 0;
  Outcome outcome;
};

int run_jsonl(const LocateCommandOptions& options, std::FILE* in, const std::string& name) {
  JsonSink sink(options.output);
  std::FILE* const out = sink.get();
  LineReader reader(in);
  LineChunk chunk;
  std::size_t next = 0;
  bool have_chunk = false;
  std::string_view rest;
  int exit_code = kExitOk;
  std::size_t done = 0;
  std::atomic<bool> write_failed{false};  // set by the writer, which runs beside the reader
  const bool progress = isatty(2);
  auto last = std::chrono::steady_clock::now();
  LocateCommandOptions inner = options;
  inner.engine.threads = 1;  // parallel over scenes instead
  // Blank lines read but not yet passed on: they get their "empty line" result only when a line
  // with text follows, so blank lines at the end of the input (an extra line end) are no scenes.
  std::deque<std::unique_ptr<Line>> held;
  const auto is_blank = [](const std::string& text) {
    return text.find_first_not_of(" \t") == std::string::npos;
  };
  // The three stages: read a line (nullptr at the end), solve it, write its result in order.
  const auto read = [&]() -> Line* {
    for (;;) {
      if (write_failed) {  // no reader for the rest of the results: stop reading
        return nullptr;
      }
      if (!held.empty() && !is_blank(held.back()->text)) {
        Line* l = held.front().release();
        held.pop_front();
        return l;
      }
      if (!have_chunk || rest.empty()) {
        if (!reader.next(&chunk)) {
          return nullptr;  // what is held is blank lines at the end
        }
        have_chunk = true;
        next = chunk.first_line;
        rest = chunk.text;
        if (chunk.overlong) {
          auto l = std::make_unique<Line>();
          l->number = next;
          l->text = "\x01";  // marks an overlong line
          const bool hold = !held.empty();
          if (hold) held.emplace_back();  // its room, before the line is taken
          rest = {};
          if (!hold) return l.release();
          held.back() = std::move(l);
          continue;
        }
      }
      const std::size_t nl = rest.find('\n');
      auto l = std::make_unique<Line>();
      l->text = std::string(rest.substr(0, nl));
      if (!l->text.empty() && l->text.back() == '\r') l->text.pop_back();
      const bool pass_on = held.empty() && !is_blank(l->text);
      if (!pass_on) held.emplace_back();  // every allocation before the line is taken
      l->number = next++;
      rest.remove_prefix(nl + 1);
      if (pass_on) return l.release();
      held.back() = std::move(l);  // passed on at the next line with text
    }
  };
  const auto solve = [&](Line* l) {
    restore_memory_reserve();  // after a line that ran out of memory freed it
    try {
      const std::string where = name + ": line " + std::to_string(l->number) + ": ";
      if (l->text == "\x01") {
        l->outcome.exit_code = kExitBadInput;
        l->outcome.messages.push_back(where + "line longer than 1 MiB");
        l->outcome.result = {{"status", "invalid"}, {"error", where + "line longer than 1 MiB"}};
      } else if (is_blank(l->text)) {
        l->outcome.exit_code = kExitBadInput;
        l->outcome.messages.push_back(where + "empty line, expected a scene object");
        l->outcome.result = {{"status", "invalid"}, {"error", where + "empty line"}};
      } else {
        l->outcome = solve_text(l->text, inner, where);
      }
    } catch (const std::bad_alloc&) {
      l->outcome.memory_lost = true;  // the line keeps its place (ordered_pipeline.hpp)
      l->outcome.exit_code = kExitIncomplete;
    }
    return l;
  };
  const auto write = [&](Line* l) {
    std::unique_ptr<Line> owned(l);
    print_messages(owned->outcome);
    int line_exit = owned->outcome.exit_code;
    bool lost = owned->outcome.memory_lost;
    if (!lost) {
      try {
        write_text(dump_json(owned->outcome.result, -1) + "\n", out);
      } catch (const std::bad_alloc&) {
        lost = true;  // the text of the result found no room: the line still gets its place
      }
    }
    if (lost) {
      std::fputs(kMemoryLostLine, out);
      std::fprintf(stderr, "%s: line %zu: %s\n", name.c_str(), owned->number, kMemoryLost);
      line_exit = worst(line_exit, kExitIncomplete);
      // Not destroyed here, where memory has just run out (a JSON value's destructor allocates):
      // kept, up to 64 of them. write() runs on one thread at a time.
      static json graveyard[64];
      static std::size_t buried = 0;
      if (buried < std::size(graveyard)) graveyard[buried++] = std::move(owned->outcome.result);
    }
    if (std::ferror(out) != 0) write_failed = true;
    exit_code = worst(exit_code, line_exit);
    ++done;
    if (progress && std::chrono::steady_clock::now() - last > std::chrono::seconds(1)) {
      last = std::chrono::steady_clock::now();
      std::fprintf(stderr, "\rsetloc locate: %zu scenes", done);
    }
  };
  ordered_pipeline<Line>(options.engine.threads, 16, read, solve, write);
  if (progress) std::fprintf(stderr, "\rsetloc locate: %zu scenes\n", done);
  std::fflush(out);
  sink.close();
  // A read that failed (a directory, a closed descriptor) ends the batch: said, not taken as its
  // end (it gave exit 0 and no output).
  if (reader.error()) {
    std::fprintf(stderr, "setloc: %s: read error after line %zu: %s\n", name.c_str(),
                 reader.lines_read(), std::strerror(reader.read_errno()));
    exit_code = worst(exit_code, kExitBadInput);
  } else if (done == 0) {
    // A batch of no scene is a batch (exit 0, as an empty list), but said: it is most often a
    // wrong file or an empty pipe.
    std::fprintf(stderr, "setloc: %s: warning: no scene in the input (empty or blank lines only)\n",
                 name.c_str());
  }
  return exit_code;
}

}  // namespace

json result_to_json(const LocateResult& r) {
  json stops = json::array();
  for (const StopResult& s : r.stops) {
    json cands = json::array();
    for (const Candidate& c : s.candidates) cands.push_back(candidate_json(c));
    json js = {{"boxes", s.boxes}, {"candidates", std::move(cands)}};
    if (s.planar) {
      js["planar"] = true;
      json fixes = json::array();
      for (const PlanarFix& f : s.planar_fixes) {
        json jf = {{"association", association_json(f.association)},
                   {"status", f.ok ? "ok" : "singular"}};
        if (f.ok) {
          jf["consistent"] = f.consistent;
          jf["pose"] = pose_json(f.world_T_vehicle, vec_json(f.r), association_json(f.association));
          jf["reliability"] = f.reliability;
        }
        fixes.push_back(std::move(jf));
      }
      js["planar_fixes"] = std::move(fixes);
    }
    stops.push_back(std::move(js));
  }
  json j = {{"status", to_string(r.status)},
            {"stops", std::move(stops)},
            {"stats",
             {{"boxes_evaluated", r.stats.boxes_evaluated},
              {"bisections", r.stats.bisections},
              {"uncovered_roots", r.stats.uncovered_roots},
              {"empty_rechecked", r.stats.empty_rechecked},
              {"empty_overturned", r.stats.empty_overturned},
              {"paving_ms", r.stats.paving_ms},
              {"total_ms", r.stats.total_ms}}}};
  if (r.stats.bases_pruned + r.stats.bases_refuted + r.stats.bases_paved > 0) {
    j["stats"]["bases"] = {{"pruned", r.stats.bases_pruned},
                           {"refuted", r.stats.bases_refuted},
                           {"paved", r.stats.bases_paved}};
  }
  if (const Candidate* c = r.unique_candidate()) {
    j["pose"] = pose_json(*r.world_T_vehicle, doubles_json(c->r_all), ints_json(c->matching),
                          c->covariance);
    j["pose"]["stop"] = r.pose_stop;
  }
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

json result_to_json(const Scene& scene, const LocateResult& r) {
  json j = result_to_json(r);
  j["angle_bounds"] = angle_bounds_json(scene);
  if (std::any_of(scene.beacon_error.begin(), scene.beacon_error.end(),
                  [](double e) { return e != 0.0; })) {
    j["beacon_error"] = scene.beacon_error;
  }
  return j;
}

LocateOutput choose_output(const LocateCommandOptions& o, bool stdout_is_terminal) {
  LocateOutput out;
  out.summary_on_stdout = !o.jsonl && (o.summary || (stdout_is_terminal && !o.json));
  out.json_on_stdout = o.output.empty() && !out.summary_on_stdout;
  return out;
}

CLI::App* add_locate_command(CLI::App& app, LocateCommandOptions* o) {
  auto* cmd = app.add_subcommand(
      "locate",
      "Guaranteed 3-D initial pose from the azimuth/elevation of indistinguishable beacons\n"
      "(three or more, some unseen, up to the scene's \"outliers\" directions of none;\n"
      "Bouvet & Garcia 2001): every pose consistent with the error bounds, as candidates,\n"
      "pruned over the scene's stops until one remains. Input: a scene as JSON\n"
      "(setloc help scene). Output: on a terminal a short summary; piped, or with --json,\n"
      "the JSON result (with --jsonl: one line per scene; setloc help output).\n"
      "Full description: docs/cli.md; works cited: docs/references.md.");
  cmd->add_option("--epsilon", o->epsilon,
                  "Paving precision in metres (default: the scene's, else 0.1)")
      ->transform(decimal("must be a finite number > 0 (metres)", 0.0,
                          std::numeric_limits<double>::max(), true));
  add_choice(cmd, "--method", &o->engine.method,
             {std::begin(kPavingMethodNames), std::end(kPavingMethodNames)},
             "contract: the distance set's separator before bisection; bisect: plain SIVIA, as in "
             "Bouvet & Garcia (2001); hc4: HC4Revise contraction, an independent cross-check");
  add_choice(
      cmd, "--prediction", &o->engine.prediction,
      {std::begin(kPredictionNames), std::end(kPredictionNames)},
      "boxes: predict every box; hull: one hull per candidate, as in Bouvet & Garcia (2001)");
  auto* jsonl = cmd->add_flag(
      "--jsonl", o->jsonl, "One scene per input line, one JSON result per output line, in order");
  auto* as_json = cmd->add_flag(
      "--json", o->json, "The JSON result on standard output even on a terminal (piped: always)");
  cmd->add_flag("--summary", o->summary,
                "A short summary for a person on standard output even when piped (on a terminal: "
                "the default)")
      ->excludes(as_json)
      ->excludes(jsonl);
  cmd->add_flag("--compact", o->compact, "The JSON result on one line instead of indented");
  cmd->add_option("--output", o->output,
                  "Write the JSON result to this file; standard output then gets the summary on a "
                  "terminal or with --summary, else nothing")
      ->check(non_empty_name());
  cmd->add_flag("--all-stops", o->engine.all_stops,
                "Process every stop, even after a unique candidate");
  add_threads_option(cmd, &o->engine.threads);
  cmd->add_option("--max-boxes", o->engine.max_boxes,
                  "Stop with status incomplete (exit 3) after evaluating this many boxes")
      ->transform(whole_number(1, SIZE_MAX, "must be a whole number >= 1"));
  cmd->add_option("--deadline", o->engine.deadline_seconds,
                  "Stop with status incomplete (exit 3) after this many seconds per scene "
                  "(1e9 or more, or inf: no deadline)")
      ->transform(positive_seconds());
  cmd->add_option(
         "--picture", o->picture,
         "Also draw the run to this file (SVG; PNG or PDF when its name ends in .png or .pdf): "
         "a top view of the beacons, the candidates' position boxes stop by stop, the path "
         "and the final pose with its heading and box; per stop, the subpaving on (r0,r1), "
         "(r0,r2), (r1,r2) coloured by candidate; with many beacons, lines to the beacons each "
         "stop matched, unmatched beacons hollow, the rows on a base triple's r(Bk) (not with "
         "--jsonl)")
      ->check(non_empty_name());
  add_recording_options(cmd, &o->recording, false);
  cmd->add_option("input", o->input,
                  "Scene file (JSON, or JSON lines with --jsonl), or with --site a GSI or CSV "
                  "recording; - for standard input")
      ->check(non_empty_name());
  return cmd;
}

int run_locate(const LocateCommandOptions& options) {
  if (!options.recording.site.empty()) {
    if (options.jsonl) throw InvalidInput("--site: reads one recording, not with --jsonl");
    std::vector<std::string> warnings;
    nlohmann::json scene;
    try {
      scene = import_recording(options.recording, options.input, &warnings);
    } catch (const InvalidInput& e) {
      std::fprintf(stderr, "%s\n", e.what());  // FILE:LINE:COLUMN: reason, as the contract has it
      return kExitBadInput;
    }
    for (const auto& w : warnings) std::fprintf(stderr, "%s\n", w.c_str());
    return run_text(options, scene.dump(), display_name(options.input));
  }
  if (options.recording.per_stop > 0 || options.recording.format != RecordingFormat::kFromName ||
      !options.recording.odometry.empty()) {
    throw InvalidInput("--format, --per-stop, --odometry: only with --site (a recording)");
  }
  FilePtr in = open_input(options.input);
  const std::string name = display_name(options.input);
  if (options.jsonl) {
    if (!options.picture.empty()) throw InvalidInput("--picture: not available with --jsonl");
    // The scenes run in parallel on TBB's workers: the limit holds them to --threads.
    const ThreadLimit limit(options.engine.threads);
    return run_jsonl(options, in.get(), name);
  }
  // One scene: the engine gets the thread count itself (LocateOptions::threads, a task arena of
  // that size when a paving goes parallel), and a run on one thread never starts TBB, which a
  // global limit would (docs/benchmarks.md, "A fresh process").
  return run_single(options, in.get(), name);
}

}  // namespace setloc::cli
