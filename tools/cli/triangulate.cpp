#include "cli/triangulate.hpp"

#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>

#include <array>
#include <cmath>
#include <cstddef>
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
#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"

namespace setloc::cli {
namespace {

constexpr std::array<const char*, 3> kBearingColumns = {"lambda1", "lambda2", "lambda3"};

struct Layout {
  std::size_t fields = 0;                // columns in the header
  std::array<std::size_t, 3> bearing{};  // column of lambda1..3
  std::vector<std::size_t> passthrough;  // the other columns, in input order
};

Layout parse_header(const std::string& header, const std::string& input_name, std::FILE* out) {
  std::vector<std::string_view> fields;
  std::string error;
  if (!split_csv_line(header, &fields, &error)) {
    throw InvalidInput(input_name + ": line 1: " + error);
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
    if (!is_bearing) layout.passthrough.push_back(i);
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (!seen[k]) {
      throw InvalidInput(input_name + ": line 1: missing column " + kBearingColumns[k] +
                         " (the header must name lambda1, lambda2, lambda3)");
    }
  }
  std::string line;
  for (std::size_t i : layout.passthrough) {
    line.append(fields[i]);
    line.push_back(',');
  }
  line.append("x,y,theta,status\n");
  std::fwrite(line.data(), 1, line.size(), out);
  return layout;
}

double wrap_degrees(double deg) {
  // (-180, 180]
  if (deg <= -180.0) deg += 360.0;
  if (deg > 180.0) deg -= 360.0;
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
        const std::size_t nl = text.find('\n');
        std::string_view line = text.substr(0, nl);
        text.remove_prefix(nl + 1);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        stage_line(s, line, line_no, &fields, &error);
        ++line_no;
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
    if (!split_csv_line(line, fields, error)) {
      stage_unsolved(s, *fields, line_no, *error);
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
      const auto v = parse_number(field);
      if (!v) {
        stage_unsolved(
            s, *fields, line_no,
            std::string(kBearingColumns[k]) +
                (unquote(field).empty() ? " is empty"
                                        : " is not a number: '" + std::string(field) + "'"));
        return;
      }
      if (!std::isfinite(*v)) {
        stage_unsolved(
            s, *fields, line_no,
            std::string(kBearingColumns[k]) + " is not finite: '" + std::string(field) + "'");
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
      if (i < fields.size()) out->append(fields[i]);
      out->push_back(',');
    }
  }

  // The result columns of a row without a fix (after its passthrough columns), and its reason.
  static void row_without_fix(Work* w, std::size_t line_no, const char* status,
                              const std::string& reason) {
    w->out.append(",,,");
    w->out.append(status);
    w->out.push_back('\n');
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
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = i + 1; j < 3; ++j) {
      if (b[i].x == b[j].x && b[i].y == b[j].y) {
        throw InvalidInput("--beacons: beacons " + std::to_string(i + 1) + " and " +
                           std::to_string(j + 1) + " coincide");
      }
    }
  }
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
             {{"ggt", PlanarMethod::kGgt}, {"total", PlanarMethod::kTotal}},
             "ggt: improved Generalized Geometric Triangulation (Esteves, Carvalho & Couto "
             "2006); total: ToTal (Pierlot & Van Droogenbroeck 2014)");
  cmd->add_option("--threads", options->threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("input", options->input, "CSV file, or - for standard input (default)");
  cmd->final_callback([options, beacons_text] {
    options->beacons = beacons_from(parse_number_list(*beacons_text, "--beacons"));
  });
  return cmd;
}

int triangulate_stream(const TriangulateOptions& options, std::FILE* in,
                       const std::string& input_name, std::FILE* out, std::FILE* err) {
  LineReader reader(in);
  std::string header;
  if (!reader.read_header(&header)) {
    throw InvalidInput(input_name +
                       ": empty input: expected a header row with lambda1,lambda2,lambda3");
  }
  const Layout layout = parse_header(header, input_name, out);
  const RowSolver solver(options, layout);
  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  bool done = false;
  tbb::parallel_pipeline(
      static_cast<std::size_t>(2 * threads + 2),
      tbb::make_filter<void, Work*>(tbb::filter_mode::serial_in_order,
                                    [&](tbb::flow_control& fc) -> Work* {
                                      auto w = std::make_unique<Work>();
                                      if (done || !reader.next(&w->in)) {
                                        done = true;
                                        fc.stop();
                                        return nullptr;
                                      }
                                      return w.release();
                                    }) &
          tbb::make_filter<Work*, Work*>(tbb::filter_mode::parallel,
                                         [&](Work* w) {
                                           solver.solve_chunk(w);
                                           return w;
                                         }) &
          tbb::make_filter<Work*, void>(tbb::filter_mode::serial_in_order, [&](Work* w) {
            std::unique_ptr<Work> owned(w);
            std::fwrite(owned->out.data(), 1, owned->out.size(), out);
            if (!owned->err.empty()) std::fwrite(owned->err.data(), 1, owned->err.size(), err);
          }));
  if (reader.error()) throw InvalidInput(input_name + ": read error");
  std::fflush(out);
  return kExitOk;
}

int run_triangulate(const TriangulateOptions& options) {
  const ThreadLimit limit(options.threads);
  FilePtr in = open_input(options.input);
  return triangulate_stream(options, in.get(), display_name(options.input), stdout, stderr);
}

}  // namespace setloc::cli
