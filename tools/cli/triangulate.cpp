#include "cli/triangulate.hpp"

#include <tbb/info.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/choice.hpp"
#include "cli/common.hpp"
#include "cli/csv.hpp"
#include "cli/exit_codes.hpp"
#include "cli/line_reader.hpp"
#include "cli/ordered_pipeline.hpp"
#include "setloc/planar/bearings_check.hpp"
#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"

namespace setloc::cli {
namespace {

constexpr std::array<const char*, 3> kBearingColumns = {"lambda1", "lambda2", "lambda3"};

// A field as split_csv_line leaves it, to the output: byte for byte, but a quoted field without
// the blanks around its quotes, which a reader would take as part of an unquoted field.
void append_field(std::string* out, std::string_view field) {
  const std::size_t first = field.find_first_not_of(" \t");
  if (first != std::string_view::npos && field[first] == '"') {
    field.remove_prefix(first);
    field = field.substr(0, field.find_last_not_of(" \t") + 1);
  }
  out->append(field);
}

struct Layout {
  std::size_t fields = 0;                // columns in the header
  std::array<std::size_t, 3> bearing{};  // column of lambda1..3
  std::vector<std::size_t> passthrough;  // the other columns, in input order
};

Layout parse_header(const std::string& header, const std::string& input_name, std::FILE* out) {
  // A file with CR-only line ends reads as one line: say so, not "missing column".
  if (const std::size_t cr = header.find('\r'); cr != std::string::npos) {
    throw InvalidInput(input_name + ": line 1: column " + std::to_string(cr + 1) +
                       ": a carriage return inside a line: lines end with LF or CRLF, not with "
                       "CR alone");
  }
  std::vector<std::string_view> fields;
  std::string error;
  std::size_t error_at = 0;
  if (!split_csv_line(header, &fields, &error, &error_at)) {
    throw InvalidInput(input_name + ": line 1: column " + std::to_string(error_at + 1) + ": " +
                       error);
  }
  Layout layout;
  layout.fields = fields.size();
  std::array<bool, 3> seen{};
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string name = unquote(fields[i]);
    bool is_bearing = false;
    for (std::size_t k = 0; k < 3; ++k) {
      if (name == kBearingColumns[k]) {
        if (seen[k]) {
          throw InvalidInput(input_name + ": line 1: column " + name + " appears twice");
        }
        seen[k] = true;
        layout.bearing[k] = i;
        is_bearing = true;
      }
    }
    if (is_bearing) continue;
    layout.passthrough.push_back(i);
    for (const char* result : {"x", "y", "theta", "status"}) {
      if (name == result) {
        std::fprintf(stderr,
                     "warning: %s: line 1: copied column %s has the name of a result column: "
                     "the output header names it twice, the copy first\n",
                     input_name.c_str(), result);
      }
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (!seen[k]) {
      throw InvalidInput(input_name + ": line 1: missing column " + kBearingColumns[k] +
                         " (the header must name lambda1, lambda2, lambda3)");
    }
  }
  std::string line;
  for (std::size_t i : layout.passthrough) {
    append_field(&line, fields[i]);
    line.push_back(',');
  }
  line.append("x,y,theta,status\n");
  std::fwrite(line.data(), 1, line.size(), out);
  return layout;
}

// Headings within this of -180 degrees are a half turn that rounding put on the open end.
constexpr double kHalfTurnSnapDeg = 1e-10;

double wrap_degrees(double deg) {
  // (-180, 180]; a heading of 180 that rounding leaves a hair above -180 (-179.99999999999997)
  // is written 180, not 360 degrees away from a true 180 (1e-10 degree is far below the fixes'
  // precision).
  if (deg < -180.0 + kHalfTurnSnapDeg) deg += 360.0;
  if (deg > 180.0) deg = deg - 360.0 < -180.0 + kHalfTurnSnapDeg ? 180.0 : deg - 360.0;
  return deg;
}

}  // namespace

planar::Bearings bearings_from_degrees(const std::array<double, 3>& degrees) {
  planar::Bearings b{};
  for (std::size_t k = 0; k < 3; ++k)
    b[k] = std::fmod(degrees[k], 360.0) * (std::numbers::pi / 180.0);
  return b;
}

double heading_degrees(const planar::Fix& fix) {
  return wrap_degrees(fix.theta * (180.0 / std::numbers::pi));
}

void solve_fixes(PlanarMethod method, const planar::Beacons& beacons,
                 std::span<const planar::Bearings> bearings, std::span<planar::Fix> fixes) {
  if (method == PlanarMethod::kGgt) {
    planar::ggt_batch(beacons, bearings, fixes);
  } else {
    planar::total_batch(beacons, bearings, fixes);
  }
}

namespace {

// Why a fix is no fix: "(from the fix, beacon 3 is at 280 deg, not 100 deg)", for the beacon k
// (0, 1, 2) planar::unseen_bearing names; bearings in radians, written in [0, 360) degrees.
std::string describe_unseen(const planar::Beacons& beacons, const planar::Fix& fix,
                            const planar::Bearings& measured, int k) {
  const auto degrees = [](double rad) {
    double deg = std::fmod(rad * (180.0 / std::numbers::pi), 360.0);
    if (deg < 0.0) deg += 360.0;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", deg >= 360.0 ? 0.0 : deg);
    return std::string(buf);
  };
  return "(from the fix, beacon " + std::to_string(k + 1) + " is at " +
         degrees(planar::bearing_from_fix(beacons, fix, k)) + " deg, not " +
         degrees(measured[static_cast<std::size_t>(k)]) + " deg)";
}

// A chunk of rows in three passes: parse each row, staging its passthrough
// columns; solve the rows that parsed in one batch (four fixes per vector);
// then write every row, in order, with its fix or its reason.
struct StagedRow {
  std::size_t staged_end = 0;  // its passthrough columns end here in Scratch::staged
  std::size_t line_no = 0;
  std::size_t solved = kUnsolved;  // index into Scratch::bearings, or kUnsolved
  std::size_t reason = 0;          // index into Scratch::reasons when unsolved
  static constexpr std::size_t kUnsolved = static_cast<std::size_t>(-1);
};

// The three passes' scratch, one per thread and reused from chunk to chunk:
// memory freshly mapped for every chunk costs more here than the fixes.
struct Scratch {
  std::string staged;
  std::vector<StagedRow> rows;
  std::vector<std::string> reasons;
  std::vector<planar::Bearings> bearings;
  std::vector<planar::Fix> fixes;

  void clear() {  // keeps the capacity
    staged.clear();
    rows.clear();
    reasons.clear();
    bearings.clear();
    fixes.clear();
  }
};

struct Work {
  LineChunk in;
  std::string out;
  std::string err;
};

class RowSolver {
 public:
  RowSolver(const TriangulateOptions& options, const Layout& layout)
      : options_(options), layout_(layout) {}

  void solve_chunk(Work* w) const {
    thread_local Scratch scratch;
    Scratch* s = &scratch;
    s->clear();
    w->out.clear();
    w->err.clear();
    if (w->in.overlong) {
      stage_unsolved(s, {}, w->in.first_line,
                     "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    } else {
      std::vector<std::string_view> fields;
      std::string error;
      std::string_view text(w->in.text);
      std::size_t line_no = w->in.first_line;
      while (!text.empty()) {
        // The chunk holds whole records (LineReader), each ending in '\n'.
        const std::size_t size = csv_record_size(text, true, kMaxLineBytes);
        std::string_view record = text.substr(0, size - 1);
        text.remove_prefix(size);
        if (!record.empty() && record.back() == '\r') record.remove_suffix(1);
        stage_line(s, record, line_no, &fields, &error);
        line_no += static_cast<std::size_t>(std::count(record.begin(), record.end(), '\n')) + 1;
      }
    }
    s->fixes.resize(s->bearings.size());
    solve_fixes(options_.method, options_.beacons, s->bearings, s->fixes);
    write_rows(*s, w);
  }

 private:
  void stage_line(Scratch* s, std::string_view line, std::size_t line_no,
                  std::vector<std::string_view>* fields, std::string* error) const {
    if (line.empty()) {
      stage_unsolved(s, {}, line_no, "empty row");
      return;
    }
    std::size_t error_at = 0;
    if (!split_csv_line(line, fields, error, &error_at)) {
      // Its fields are unknown: the passthrough columns stay empty.
      stage_unsolved(s, {}, line_no,
                     error_at < line.size()
                         ? "column " + std::to_string(error_at + 1) + ": " + *error
                         : *error);
      return;
    }
    if (fields->size() != layout_.fields) {
      stage_unsolved(s, *fields, line_no,
                     "expected " + std::to_string(layout_.fields) + " fields, found " +
                         std::to_string(fields->size()));
      return;
    }
    std::array<double, 3> degrees{};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string_view field = (*fields)[layout_.bearing[k]];
      NumberProblem problem = NumberProblem::kNone;
      const auto v = parse_number(field, &problem);
      if (!v) {
        const char* why = problem == NumberProblem::kEmpty        ? " is empty"
                          : problem == NumberProblem::kOutOfRange ? " is out of range (beyond "
                                                                    "the largest double): '"
                                                                  : " is not a number: '";
        stage_unsolved(s, *fields, line_no,
                       std::string(kBearingColumns[k]) + why +
                           (problem == NumberProblem::kEmpty ? "" : field_excerpt(field) + "'"));
        return;
      }
      if (!std::isfinite(*v)) {
        stage_unsolved(
            s, *fields, line_no,
            std::string(kBearingColumns[k]) + " is not finite: '" + field_excerpt(field) + "'");
        return;
      }
      degrees[k] = *v;
    }
    append_passthrough(&s->staged, *fields);
    s->rows.push_back({s->staged.size(), line_no, s->bearings.size(), 0});
    s->bearings.push_back(bearings_from_degrees(degrees));
  }

  // A row that has no fix to compute: "invalid", with its reason.
  void stage_unsolved(Scratch* s, const std::vector<std::string_view>& fields, std::size_t line_no,
                      std::string reason) const {
    append_passthrough(&s->staged, fields);
    s->rows.push_back({s->staged.size(), line_no, StagedRow::kUnsolved, s->reasons.size()});
    s->reasons.push_back(std::move(reason));
  }

  void write_rows(const Scratch& s, Work* w) const {
    std::size_t staged_begin = 0;
    for (const StagedRow& row : s.rows) {
      w->out.append(s.staged, staged_begin, row.staged_end - staged_begin);
      staged_begin = row.staged_end;
      if (row.solved == StagedRow::kUnsolved) {
        row_without_fix(w, row.line_no, "invalid", s.reasons[row.reason]);
        continue;
      }
      const planar::Fix& fix = s.fixes[row.solved];
      if (fix.status == planar::FixStatus::kOk) {
        const planar::Bearings& measured = s.bearings[row.solved];
        if (const int k = planar::unseen_bearing(options_.beacons, fix, measured); k >= 0) {
          const std::string why = "no pose sees the beacons at these bearings " +
                                  describe_unseen(options_.beacons, fix, measured, k);
          if (options_.inconsistent_invalid) {
            row_without_fix(w, row.line_no, "invalid", why);
            continue;
          }
          // `invalid` is a missing or non-numeric value (docs/cli.md): the fix is given, `ok`,
          // with the warning.
          note(w, row.line_no,
               "warning: " + why +
                   "; the fix reproduces them up to half a turn (ok; "
                   "--inconsistent invalid refuses such rows)");
        }
      }
      if (fix.status != planar::FixStatus::kOk) {
        row_without_fix(w, row.line_no, planar::to_string(fix.status),
                        fix.status == planar::FixStatus::kSingular
                            ? "singular: no unique fix (robot on the circle or line through the "
                              "beacons, or on a beacon)"
                            : "invalid: the solver rejected the bearings");
        continue;
      }
      append_number(&w->out, fix.x);
      w->out.push_back(',');
      append_number(&w->out, fix.y);
      w->out.push_back(',');
      append_number(&w->out, heading_degrees(fix));
      w->out.append(",ok\n");
    }
  }

  void append_passthrough(std::string* out, const std::vector<std::string_view>& fields) const {
    for (std::size_t i : layout_.passthrough) {
      if (i < fields.size()) append_field(out, fields[i]);
      out->push_back(',');
    }
  }

  // The result columns of a row without a fix (after its passthrough columns), and its reason.
  static void row_without_fix(Work* w, std::size_t line_no, const char* status,
                              const std::string& reason) {
    w->out.append(",,,");
    w->out.append(status);
    w->out.push_back('\n');
    note(w, line_no, reason);
  }

  // "line N: what" on standard error.
  static void note(Work* w, std::size_t line_no, const std::string& reason) {
    w->err.append("line ");
    w->err.append(std::to_string(line_no));
    w->err.append(": ");
    w->err.append(reason);
    w->err.push_back('\n');
  }

  const TriangulateOptions& options_;
  const Layout& layout_;
};

planar::Beacons beacons_from(const std::vector<double>& v) {
  if (v.size() != 6) {
    throw InvalidInput("--beacons: expected 6 numbers X1,Y1,X2,Y2,X3,Y3, got " +
                       std::to_string(v.size()));
  }
  planar::Beacons b{};
  for (std::size_t k = 0; k < 3; ++k) b[k] = {v[2 * k], v[2 * k + 1]};
  // Not finite, coincident, too close together or too far apart for the solvers: every row
  // would be invalid.
  planar::check_beacons(b, "--beacons");
  return b;
}

}  // namespace

CLI::App* add_triangulate_command(CLI::App& app, TriangulateOptions* options) {
  auto* cmd = app.add_subcommand(
      "triangulate",
      "Planar three-beacon fix (x, y, heading) for every row of a CSV of bearings.\n"
      "Input columns lambda1,lambda2,lambda3: bearing of beacon 1, 2, 3 in degrees,\n"
      "counterclockwise from the robot heading. Other columns are copied to the output.\n"
      "Output: the copied columns, then x,y,theta,status (theta in degrees, (-180, 180];\n"
      "status ok | invalid | singular; reasons on standard error as 'line N: reason').");
  auto beacons_text = std::make_shared<std::string>();
  cmd->add_option("--beacons", *beacons_text, "Beacon positions X1,Y1,X2,Y2,X3,Y3 (metres)")
      ->required();
  add_choice(cmd, "--method", &options->method,
             {std::begin(planar::kMethodNames), std::end(planar::kMethodNames)},
             "ggt: improved Generalized Geometric Triangulation (Esteves, Carvalho & Couto "
             "2006); total: ToTal (Pierlot & Van Droogenbroeck 2014)");
  add_choice(cmd, "--inconsistent", &options->inconsistent_invalid,
             {std::begin(kInconsistentNames), std::end(kInconsistentNames)},
             "rows whose bearings no pose gives (the fix sees a beacon half a turn off: noise next "
             "to a beacon or the circle, a swapped beacon): ok, the fix with a warning on standard "
             "error 'line N: warning: ...', or invalid, no fix");
  add_threads_option(cmd, &options->threads);
  cmd->add_option("input", options->input, "CSV file, or - for standard input (default)")
      ->check(non_empty_name());
  cmd->final_callback([options, beacons_text] {
    if (beacons_text->find(',') == std::string::npos) {
      // Also what an empty --beacons= gives: the parser then takes the next argument as the value.
      throw InvalidInput("--beacons: expected 6 numbers X1,Y1,X2,Y2,X3,Y3, got '" + *beacons_text +
                         "' (an empty --beacons= takes the next argument as its value)");
    }
    options->beacons = beacons_from(parse_number_list(*beacons_text, "--beacons"));
  });
  return cmd;
}

int triangulate_stream(const TriangulateOptions& options, std::FILE* in,
                       const std::string& input_name, std::FILE* out, std::FILE* err) {
  LineReader reader(in, LineReader::Unit::kCsvRecords);
  std::string header;
  bool have_header = false;
  try {
    have_header = reader.read_header(&header);
  } catch (const InvalidInput& e) {
    throw InvalidInput(input_name + ": " + e.what());
  }
  if (!have_header) {
    if (reader.error()) throw InvalidInput(input_name + ": read error");
    throw InvalidInput(input_name +
                       ": empty input: expected a header row with lambda1,lambda2,lambda3");
  }
  const Layout layout = parse_header(header, input_name, out);
  const RowSolver solver(options, layout);
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  bool done = false;                      // the reader's own
  std::atomic<bool> write_failed{false};  // set by the writer, which runs beside the reader
  // The three stages: read a chunk of rows (nullptr at the end), solve it, write it in order.
  const auto read = [&]() -> Work* {
    auto w = std::make_unique<Work>();
    if (done || write_failed.load() || !reader.next(&w->in)) {
      done = true;
      return nullptr;
    }
    return w.release();
  };
  const auto solve = [&](Work* w) {
    solver.solve_chunk(w);
    return w;
  };
  const auto write = [&](Work* w) {
    std::unique_ptr<Work> owned(w);
    std::fwrite(owned->out.data(), 1, owned->out.size(), out);
    if (!owned->err.empty()) std::fwrite(owned->err.data(), 1, owned->err.size(), err);
    if (std::ferror(out) != 0) write_failed = true;  // no reader for the rest: stop
  };
  ordered_pipeline<Work>(threads, static_cast<std::size_t>(2 * threads + 2), read, solve, write);
  if (reader.error())
    throw InvalidInput(input_name + ": read error: " + std::strerror(reader.read_errno()));
  std::fflush(out);
  return kExitOk;
}

int run_triangulate(const TriangulateOptions& options) {
  const ThreadLimit limit(options.threads);
  FilePtr in = open_input(options.input);
  return triangulate_stream(options, in.get(), display_name(options.input), stdout, stderr);
}

}  // namespace setloc::cli
