#include "cli/study3d.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/SVD>

#include "cli/charts.hpp"
#include "cli/common.hpp"
#include "cli/exit_codes.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"
#include "sivia/parallel.hpp"

namespace setloc::cli {
namespace {

struct SceneRow {
  int candidates0 = 0;
  int stops_used = 0;
  bool unique = false;
  bool covered = true;      // truth in a candidate of its association at every stop
  double pose_error = NAN;  // metres, when unique
  double gdop = NAN;        // ||J^-1||_2 of a = g(r) at the true r, stop 0
  double ms = 0.0;
  const char* status = "";
};

SceneRow run_scene(const Study3dOptions& o, int index) {
  std::mt19937_64 rng(o.seed * 1000003ULL + static_cast<std::uint64_t>(index));
  SimulationOptions so;
  so.stops = o.stops;
  so.tracked = !o.untracked;
  so.azimuth_error_arcsec = so.elevation_error_arcsec = o.angle_error_arcsec;
  const SimulatedScene sim = simulate_scene(so, &rng);
  LocateOptions lo;
  lo.threads = 1;
  lo.keep_boxes = true;
  lo.epsilon = o.epsilon;
  const auto t0 = std::chrono::steady_clock::now();
  const LocateResult r = locate(sim.scene, lo);
  SceneRow row;
  row.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  row.status = to_string(r.status);
  row.candidates0 = static_cast<int>(r.stops[0].candidates.size());
  row.stops_used = static_cast<int>(r.stops.size());
  for (std::size_t s = 0; s < r.stops.size(); ++s) {
    bool found = false;
    for (const auto& c : r.stops[s].candidates)
      found = found || (c.association == sim.association[s] && c.contains(sim.r[s]));
    row.covered = row.covered && found;
  }
  if (r.status == LocateStatus::kUnique && r.world_T_vehicle) {
    row.unique = true;
    row.pose_error =
        (r.world_T_vehicle->translation() - sim.world_T_vehicle[r.pose_stop].translation()).norm();
  }
  Eigen::Vector3d d2;
  for (int p = 0; p < 3; ++p) {
    d2[p] = (sim.scene.beacons[kBeaconPairs[p][0]] - sim.scene.beacons[kBeaconPairs[p][1]])
                .squaredNorm();
  }
  const auto sv =
      Eigen::JacobiSVD<Eigen::Matrix3d>(distance_jacobian(sim.r[0], d2)).singularValues();
  row.gdop = sv[2] > 0 ? 1.0 / sv[2] : INFINITY;
  return row;
}

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

}  // namespace

CLI::App* add_study3d_command(CLI::App& app, Study3dOptions* o) {
  auto* cmd = app.add_subcommand(
      "study3d",
      "3-D Monte Carlo study: over N seeded random scenes (beacons 15-60 m apart, sensor 1-3 m\n"
      "high, one-metre moves), the containment rate of the truth (must be 100%), candidate\n"
      "counts at the first stop, stops needed to reach one, pose error against GDOP, timings.\n"
      "Writes DIR/scenes.csv, DIR/summary.csv, DIR/candidates.png, DIR/stops.png,\n"
      "DIR/error_vs_gdop.png. Progress on standard error when it is a terminal.\n"
      "Exit 1 if the truth was ever missed.");
  cmd->add_option("--out", o->out_dir, "Output directory (created)")
      ->required()
      ->check(non_empty_name());
  cmd->add_option("--scenes", o->scenes, "Number of scenes, 1 to 10000000")
      ->transform(whole_number(1, 10000000, "must be a whole number from 1 to 10000000"));
  cmd->add_option("--stops", o->stops, "Stops per scene, 1 to 40 (one-metre moves between them)")
      ->transform(whole_number(1, 40, "must be a whole number from 1 to 40"));
  cmd->add_option("--seed", o->seed, "Seed of the first scene (scene i uses seed * 1000003 + i)")
      ->transform(whole_number(0, UINT64_MAX, "must be a whole number >= 0"));
  cmd->add_option("--angle-error-arcsec", o->angle_error_arcsec,
                  "Bound on azimuth and elevation errors, 0 to 36000")
      ->transform(decimal("must be a number from 0 to 36000", 0.0, 36000.0));
  cmd->add_option("--epsilon", o->epsilon, "Paving precision (metres)")
      ->transform(decimal("must be a finite number > 0 (metres)", 0.0,
                          std::numeric_limits<double>::max(), true));
  cmd->add_flag("--untracked", o->untracked, "Measurements in arbitrary order at every stop");
  add_threads_option(cmd, &o->threads);
  return cmd;
}

int run_study3d(const Study3dOptions& o) {
  const ThreadLimit limit(o.threads);
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw InvalidInput("--out " + o.out_dir + ": cannot create: " + ec.message());
  std::vector<SceneRow> rows(static_cast<std::size_t>(o.scenes));
  // Progress on a terminal, at most once a second, by whichever worker finishes a scene.
  const bool progress = isatty(fileno(stderr)) != 0;
  const auto start = std::chrono::steady_clock::now();
  std::atomic<int> done{0};
  std::atomic<std::int64_t> last_print_ms{0};
  sivia::for_each_index(static_cast<std::size_t>(o.scenes), [&](std::size_t i) {
    rows[i] = run_scene(o, static_cast<int>(i));
    const int n = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (!progress) return;
    const std::int64_t now = std::chrono::duration_cast<std::chrono::milliseconds>(
                                 std::chrono::steady_clock::now() - start)
                                 .count();
    std::int64_t last = last_print_ms.load(std::memory_order_relaxed);
    if (now - last >= 1000 && last_print_ms.compare_exchange_strong(last, now)) {
      std::fprintf(stderr, "\rsetloc study3d: %d / %d scenes, %.0f s", n, o.scenes, now / 1000.0);
    }
  });
  if (progress) std::fprintf(stderr, "\rsetloc study3d: %d / %d scenes\n", o.scenes, o.scenes);

  const std::string scenes_path = o.out_dir + "/scenes.csv";
  std::ofstream csv(scenes_path);
  csv << "scene,status,covered,candidates_stop0,stops_used,pose_error_m,gdop,ms\n";
  int covered = 0, unique = 0;
  std::vector<double> ms, err, gdop, stops_to_one;
  std::vector<int> cand, stops_hist;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const SceneRow& r = rows[i];
    csv << i << ',' << r.status << ',' << (r.covered ? 1 : 0) << ',' << r.candidates0 << ','
        << r.stops_used << ',';
    if (std::isfinite(r.pose_error)) csv << r.pose_error;
    csv << ',' << r.gdop << ',' << r.ms << '\n';
    covered += r.covered ? 1 : 0;
    ms.push_back(r.ms);
    cand.push_back(r.candidates0);
    if (r.unique) {
      ++unique;
      stops_hist.push_back(r.stops_used - 1);  // moves needed
      stops_to_one.push_back(r.stops_used - 1);
      err.push_back(r.pose_error);
      gdop.push_back(r.gdop);
    }
  }
  csv.close();  // the buffered rows are written here: a full disk shows only now
  if (!csv) throw InvalidInput(scenes_path + ": cannot write: " + std::strerror(errno));
  std::vector<double> candd(cand.begin(), cand.end());
  const std::string summary_path = o.out_dir + "/summary.csv";
  std::ofstream sum(summary_path);
  sum << "scenes,containment_rate,unique_rate,median_candidates_stop0,max_candidates_stop0,"
         "median_moves_to_one,median_pose_error_m,p95_pose_error_m,median_ms,p95_ms,max_ms\n";
  sum << rows.size() << ',' << static_cast<double>(covered) / rows.size() << ','
      << static_cast<double>(unique) / rows.size() << ',' << quantile(candd, 0.5) << ','
      << *std::max_element(cand.begin(), cand.end()) << ',' << quantile(stops_to_one, 0.5) << ','
      << quantile(err, 0.5) << ',' << quantile(err, 0.95) << ',' << quantile(ms, 0.5) << ','
      << quantile(ms, 0.95) << ',' << *std::max_element(ms.begin(), ms.end()) << '\n';
  sum.close();
  if (!sum) throw InvalidInput(summary_path + ": cannot write: " + std::strerror(errno));
  write_bar_chart(cand, "Candidates at the first stop", "candidates",
                  o.out_dir + "/candidates.png");
  write_bar_chart(stops_hist, "Moves until one candidate remains", "one-metre moves",
                  o.out_dir + "/stops.png");
  write_scatter(gdop, err, "Pose error against GDOP", "GDOP = 1 / smallest singular value of dg/dr",
                "position error (m)", o.out_dir + "/error_vs_gdop.png");
  // The medians over unique scenes: none when no scene became unique.
  char moves[32] = "-", error[32] = "-";
  if (unique > 0) {
    std::snprintf(moves, sizeof moves, "%.0f", quantile(stops_to_one, 0.5));
    std::snprintf(error, sizeof error, "%.4f m", quantile(err, 0.5));
  }
  std::printf(
      "scenes %zu, truth contained in %d (%.1f%%), unique %d, median candidates at stop 0 %.0f, "
      "median moves to one %s, median pose error %s, median %.2f ms\n",
      rows.size(), covered, 100.0 * covered / rows.size(), unique, quantile(candd, 0.5), moves,
      error, quantile(ms, 0.5));
  if (covered != static_cast<int>(rows.size())) {
    std::fprintf(stderr,
                 "setloc study3d: internal error: the truth was missed in %zu scenes (see %s)\n",
                 rows.size() - covered, scenes_path.c_str());
    return kExitInternal;
  }
  // A scene cut short by a limit is a result marked incomplete, as for locate: exit 3.
  const auto incomplete = std::count_if(rows.begin(), rows.end(), [](const SceneRow& r) {
    return std::string_view(r.status) == "incomplete";
  });
  if (incomplete > 0) {
    std::fprintf(stderr, "setloc study3d: %td of %zu scenes incomplete (a limit was hit; see %s)\n",
                 incomplete, rows.size(), scenes_path.c_str());
    return kExitIncomplete;
  }
  return kExitOk;
}

}  // namespace setloc::cli
