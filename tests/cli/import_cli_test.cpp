// `setloc import` and `setloc locate --site`: recordings written by the test's
// own GSI and CSV writers from seeded scenes come back as the same angles
// within the format's resolution; the pose found from the recording holds the
// truth; every malformed word or row is named FILE:LINE:COLUMN with exit 2.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/gsi.hpp"
#include "cli/recording_csv.hpp"
#include "cli/scene_json.hpp"
#include "run_command.hpp"
#include "setloc/simulation.hpp"

namespace setloc::testing {
namespace {

using nlohmann::json;

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct GsiUnit {
  char code;
  AngleUnit unit;
  double turn;        // in the unit (degrees for dms)
  double resolution;  // of the last digit, in the unit (dms: 0.1 arc second, in degrees)
};
const GsiUnit kGsiUnits[] = {{'2', AngleUnit::kGon, 400.0, 1e-5},
                             {'3', AngleUnit::kDeg, 360.0, 1e-5},
                             {'4', AngleUnit::kDms, 360.0, 0.1 / 3600.0},
                             {'5', AngleUnit::kMil, 6400.0, 1e-4}};

// The instrument's reading of a direction: clockwise from hz_zero, zenith angle, in the unit.
struct Instrument {
  double hz_zero_deg = 0.0;  // hz_zero, in degrees (a whole number of the unit's digits)
};
double hz_of(const Direction& d, const Instrument& in) {
  return std::fmod(std::fmod(in.hz_zero_deg - d.azimuth_deg, 360.0) + 720.0, 360.0);
}
double v_of(const Direction& d) { return 90.0 - d.elevation_deg; }

// The data digits of an angle in degrees, for a unit code and a word length.
std::string angle_digits(double deg, const GsiUnit& u, int width) {
  char buf[40];
  if (u.unit == AngleUnit::kDms) {
    const long long t = std::llround(deg * 36000.0);  // tenths of arc seconds
    std::snprintf(buf, sizeof buf, "%0*lld%02lld%03lld", width - 5, t / 36000, (t % 36000) / 600,
                  t % 600);
  } else {
    const double x = deg * u.turn / 360.0;
    std::snprintf(buf, sizeof buf, "%0*lld", width, std::llround(x / u.resolution));
  }
  return buf;
}

// Writes a scene's stops as a GSI file: a code block (41) with the odometry
// (42) before every stop but the first, and one block per measurement.
std::string write_gsi(const Scene& s, const GsiUnit& u, bool gsi16, const Instrument& in) {
  const int width = gsi16 ? 16 : 8;
  const std::string star = gsi16 ? "*" : "";
  std::string out;
  int block = 1, point = 1;
  char buf[64];
  for (std::size_t i = 0; i < s.stops.size(); ++i) {
    if (i > 0) {
      std::snprintf(buf, sizeof buf, "41%04d+%0*d", block++ % 10000, width, static_cast<int>(i));
      out += star + buf;
      std::snprintf(buf, sizeof buf, " 42....+%0*.3f", width, *s.stops[i].odometry);
      out += std::string(buf) + "\n";
    }
    for (const Direction& d : s.stops[i].measurements) {
      std::snprintf(buf, sizeof buf, "11%04d+%0*d", block++ % 10000, width, point++);
      out += star + buf;
      out += " 21.10" + std::string(1, u.code) + "+" + angle_digits(hz_of(d, in), u, width);
      out += " 22.10" + std::string(1, u.code) + "+" + angle_digits(v_of(d), u, width) + "\n";
    }
  }
  return out;
}

json site_of(const Scene& s, const std::string& unit, double hz_zero) {
  json site = {{"beacons", json::array()},
               {"range", {s.range_min, s.range_max}},
               {"angle_error_arcsec", {{"azimuth", 100}, {"elevation", 100}}},
               {"odometry_error", s.odometry_error},
               {"angles", {{"horizontal", "cw"}, {"vertical", "zenith"}, {"hz_zero", hz_zero}}}};
  if (!unit.empty()) site["angles"]["unit"] = unit;
  for (const auto& b : s.beacons) site["beacons"].push_back({b[0], b[1], b[2]});
  return site;
}

// The imported scene's directions, back in degrees, against the originals.
void expect_same_angles(const std::string& scene_text, const Scene& s, double resolution_deg) {
  const cli::SceneInput in = cli::scene_from_json(cli::parse_json_text(scene_text));
  ASSERT_EQ(in.scene.stops.size(), s.stops.size());
  for (std::size_t i = 0; i < s.stops.size(); ++i) {
    for (int m = 0; m < 3; ++m) {
      const Direction& got = in.scene.stops[i].measurements[m];
      const Direction& want = s.stops[i].measurements[m];
      ASSERT_TRUE(got.reading.has_value());
      EXPECT_LE(std::fabs(std::remainder(got.azimuth_deg - want.azimuth_deg, 360.0)),
                resolution_deg * 0.5 + 1e-9);
      EXPECT_LE(std::fabs(got.elevation_deg - want.elevation_deg), resolution_deg * 0.5 + 1e-9);
    }
    if (i > 0) {
      ASSERT_TRUE(in.scene.stops[i].odometry.has_value());
      EXPECT_NEAR(*in.scene.stops[i].odometry, *s.stops[i].odometry, 0.0005 + 1e-12);
    }
  }
}

bool truth_covered(const json& result, const SimulatedScene& sim) {
  for (std::size_t i = 0; i < result["stops"].size(); ++i) {
    bool found = false;
    for (const json& c : result["stops"][i]["candidates"]) {
      bool in = true;
      for (int k = 0; k < 3; ++k) {
        in = in && c["association"][k].get<int>() == sim.association[i][k] &&
             c["r_hull"][k][0].get<double>() <= sim.r[i][k] &&
             sim.r[i][k] <= c["r_hull"][k][1].get<double>();
      }
      found = found || in;
    }
    if (!found) return false;
  }
  return true;
}

TEST(Import, GsiRecordingsInEveryUnitAndWordLengthComeBackWithinTheirResolution) {
  std::mt19937_64 rng(1616);
  SimulationOptions o;
  o.stops = 3;
  o.azimuth_error_arcsec = o.elevation_error_arcsec = 90.0;
  int runs = 0;
  for (const GsiUnit& u : kGsiUnits) {
    for (bool gsi16 : {false, true}) {
      const SimulatedScene sim = simulate_scene(o, &rng);
      Scene s = sim.scene;
      for (auto& st : s.stops) {
        if (st.odometry) st.odometry = std::round(*st.odometry * 1000.0) / 1000.0;
      }
      const Instrument instrument{u.unit == AngleUnit::kMil ? 22.5 : 45.0};
      const double hz_zero =
          u.unit == AngleUnit::kDms ? 45.0 : instrument.hz_zero_deg * u.turn / 360.0;
      const std::string gsi = scratch_path("rec.gsi"), site = scratch_path("site.json");
      write_file(gsi, write_gsi(s, u, gsi16, instrument));
      write_file(site, site_of(s, "", hz_zero).dump());
      const auto r = run_setloc("import --site " + site + " " + gsi);
      ASSERT_EQ(r.exit_code, 0) << r.err;
      EXPECT_TRUE(has(r.out, std::string("\"unit\": \"") + to_string(u.unit) + "\""));
      expect_same_angles(r.out, s, u.resolution * 360.0 / u.turn);
      // One command from the file to the pose; the truth is in a candidate at every stop.
      const auto l = run_setloc("locate --all-stops --json --site " + site + " " + gsi);
      ASSERT_EQ(l.exit_code, 0) << l.err;
      EXPECT_TRUE(truth_covered(json::parse(l.out), sim)) << to_string(u.unit) << gsi16;
      ++runs;
    }
  }
  EXPECT_EQ(runs, 8);
}

TEST(Import, CsvRecordingsComeBackAsWrittenAndLocateInOneCommand) {
  std::mt19937_64 rng(2016);
  SimulationOptions o;
  o.stops = 3;
  o.azimuth_error_arcsec = o.elevation_error_arcsec = 90.0;
  const SimulatedScene sim = simulate_scene(o, &rng);
  const Scene& s = sim.scene;
  std::string csv = "time,stop,point,hz,v,odometry\n";
  char buf[160];
  for (std::size_t i = 0; i < s.stops.size(); ++i) {
    for (int m = 0; m < 3; ++m) {
      const Direction& d = s.stops[i].measurements[m];
      const double hz = hz_of(d, Instrument{90.0}) * 400.0 / 360.0;
      const double v = v_of(d) * 400.0 / 360.0;
      std::snprintf(buf, sizeof buf, "12:00:%02d,%zu,\"P %d\",%.6f,%.6f,",
                    static_cast<int>(i * 3 + m), i + 1, m, hz, v);
      csv += buf;
      if (i > 0) csv += std::to_string(*s.stops[i].odometry);
      csv += "\n";
    }
  }
  const std::string rec = scratch_path("rec.csv"), site = scratch_path("site.json");
  write_file(rec, csv);
  write_file(site, site_of(s, "gon", 100.0).dump());
  const auto r = run_setloc("import --site " + site + " " + rec);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_same_angles(r.out, s, 1e-6 * 0.9 * 2);
  const json scene = json::parse(r.out);
  EXPECT_EQ(scene["stops"][0]["measurements"][1]["point"], "P 1");
  EXPECT_EQ(scene["stops"][2]["measurements"][2]["time"], "12:00:08");
  const auto l = run_setloc("locate --all-stops --json --site " + site + " " + rec);
  ASSERT_EQ(l.exit_code, 0) << l.err;
  EXPECT_TRUE(truth_covered(json::parse(l.out), sim));
  // the same as importing, then locating
  const std::string imported = scratch_path("scene.json");
  write_file(imported, r.out);
  const auto two_step = run_setloc("locate --all-stops --json " + imported);
  json a = json::parse(l.out), b = json::parse(two_step.out);
  a.erase("stats");
  b.erase("stats");
  EXPECT_EQ(a, b);
}

// A measurement block's words the scene does not take (a hunt's reflector height 87, ppm 51,
// target coordinates 81-83) were dropped without a word: now each word index is said once.
TEST(Import, UnusedWordsOfAMeasurementAreReportedOncePerWord) {
  const std::string site = scratch_path("site.json");
  Scene s;
  s.beacons = {Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(32, 6, 2.5),
               Eigen::Vector3d(9, 27, 1.2)};
  write_file(site, site_of(s, "gon", 0.0).dump());
  const std::string gsi = scratch_path("unused.gsi");
  write_file(gsi,
             "110001+00000001 21.102+33184202 22.102+10085188 87..10+00001000\n"
             "110002+00000002 21.102+29681645 22.102+10364692 87..10+00001000\n"
             "110003+00000003 21.102+37984612 22.102+09854122 81..10+00001000 "
             "82..10+00002000 83..10+00000100\n");
  const auto r = run_setloc("import --site " + site + " " + gsi);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.err, "warning: " + gsi + ":1:49: word 87 in a measurement block: not used"))
      << r.err;
  EXPECT_FALSE(has(r.err, gsi + ":2:49: word 87")) << "said once per word: " << r.err;
  for (const char* w : {":3:49: word 81", ":3:65: word 82", ":3:81: word 83"})
    EXPECT_TRUE(has(r.err, gsi + w)) << w << ": " << r.err;
  EXPECT_EQ(json::parse(r.out)["stops"][0]["measurements"].size(), 3u);
  // In a code block and in a station block too (a hunt's 43 and 87 after 41/42, 87 and 25 in a
  // station block went without a word).
  const std::string m3 =
      "110001+00000001 21.102+33184202 22.102+10085188\n"
      "110002+00000002 21.102+29681645 22.102+10364692\n"
      "110003+00000003 21.102+37984612 22.102+09854122\n";
  write_file(gsi,
             "110100+0000STN1 84..10+00001000 85..10-00002000 86..10+00000100 "
             "87..10+00001000\n" +
                 m3 + "410000+00000001 42....+0001.000 43....+00000007\n" + m3);
  const auto r2 = run_setloc("import --site " + site + " " + gsi);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_TRUE(has(r2.err, gsi + ":1:65: word 87 in a station block: not used")) << r2.err;
  EXPECT_TRUE(has(r2.err, gsi + ":5:33: word 43 in a code block: not used")) << r2.err;
}

TEST(Import, StopsAreCodeBlocksStationBlocksOrAFixedCount) {
  const std::string site = scratch_path("site.json");
  Scene s;
  s.beacons = {Eigen::Vector3d(0, 0, 0.5), Eigen::Vector3d(32, 6, 2.5),
               Eigen::Vector3d(9, 27, 1.2)};
  s.odometry_error = 0.01;
  write_file(site, site_of(s, "gon", 0.0).dump());
  const std::string m3 =
      "110001+00000001 21.102+33184202 22.102+10085188 31..00+00023456\n"
      "110002+00000002 21.102+29681645 22.102+10364692\n"
      "110003+00000003 21.102+37984612 22.102+09854122\n";
  const std::string gsi = scratch_path("rec.gsi");
  // a station block (84-86) begins a stop; --odometry gives the distances
  write_file(gsi, "110100+0000STN1 84..10+00001000 85..10-00002000 86..10+00000100\n" + m3 +
                      "110101+0000STN2 84..10+00002000 85..10-00002000 86..10+00000100\n" + m3);
  auto r = run_setloc("import --odometry 1.0 --site " + site + " " + gsi);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json scene = json::parse(r.out);
  ASSERT_EQ(scene["stops"].size(), 2u);
  EXPECT_EQ(scene["stops"][1]["odometry"], 1.0);
  EXPECT_EQ(scene["stops"][0]["station"], json::array({1.0, -2.0, 0.1}));
  EXPECT_EQ(scene["stops"][0]["measurements"][0]["slope_distance"], 23.456);
  EXPECT_EQ(scene["stops"][0]["measurements"][0]["hz"], 331.84202);
  EXPECT_EQ(scene["stops"][0]["measurements"][0]["point"], "1");
  // a fixed count per stop
  write_file(gsi, m3 + m3 + m3);
  r = run_setloc("import --per-stop 3 --odometry 1,2 --site " + site + " " + gsi);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  scene = json::parse(r.out);
  ASSERT_EQ(scene["stops"].size(), 3u);
  EXPECT_EQ(scene["stops"][2]["odometry"], 2.0);
  // as many distances as stops: the message says how many the recording takes
  r = run_setloc("import --per-stop 3 --odometry 1,2,3 --site " + site + " " + gsi);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--odometry: 3 distances for 3 stops: expected 2 (one per stop "
                        "after the first)",
                        0),
            0u)
      << r.err;
  // a count that does not divide the recording
  r = run_setloc("import --per-stop 2 --odometry 1,2,3,4 --site " + site + " " + gsi);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, gsi + ":9:1: 1 measurements left over")) << r.err;
  // a stop of other than three
  r = run_setloc("import --per-stop 9 --site " + site + " " + gsi);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, gsi + ":1:1: stop 0 has 9 measurements")) << r.err;
  // with a count, a station block's coordinates go to the stop the next measurements make
  write_file(gsi, m3 + "110101+0000STN2 84..10+00002000 85..10-00002000 86..10+00000100\n" + m3);
  r = run_setloc("import --per-stop 3 --odometry 1 --site " + site + " " + gsi);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  scene = json::parse(r.out);
  ASSERT_EQ(scene["stops"].size(), 2u);
  EXPECT_FALSE(scene["stops"][0].contains("station"));
  EXPECT_EQ(scene["stops"][1]["station"], json::array({2.0, -2.0, 0.1}));
  // a code or station block after the last measurement is not dropped
  const std::string code2 = "410002+00000002 42....+0001.000\n";
  const std::string station = "110101+0000STN2 84..10+00002000 85..10-00002000 86..10+00000100\n";
  const struct {
    std::string text, options, error;
  } refused[] = {
      {m3 + code2 + m3 + "410003+00000003 42....+0002.000\n", "--per-stop 3",
       ":8:17: odometry after the last measurement"},
      {m3 + code2 + m3 + "410003+00000003 42....+0002.000\n", "",
       ":8:1: stop 2 has 0 measurements"},
      {m3 + "410002+00000002\n", "", ":4:1: stop 1 has 0 measurements"},
      {m3 + station, "--per-stop 3 --odometry 1", ":4:1: station block after the last measurement"},
      // inside a group of K, which stop a block means is a guess
      {m3.substr(0, m3.find('\n') + 1) + code2 + m3.substr(m3.find('\n') + 1) + m3, "--per-stop 3",
       ":2:1: a code block (41) inside a stop of 3 measurements (--per-stop 3)"},
      {m3 + m3.substr(0, m3.find('\n') + 1) + station + m3.substr(m3.find('\n') + 1),
       "--per-stop 3 --odometry 1", ":5:1: a station block (84-86) inside a stop of 3"},
  };
  for (const auto& c : refused) {
    write_file(gsi, c.text);
    r = run_setloc("import " + c.options + " --site " + site + " " + gsi);
    EXPECT_EQ(r.exit_code, 2) << c.text;
    EXPECT_TRUE(has(r.err, gsi + c.error)) << r.err;
  }
  // a zero distance with the sign '-' is 0, not -0
  write_file(gsi, m3 + "410002+00000002 42....-00000000\n" + m3);
  r = run_setloc("import --site " + site + " " + gsi);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "\"odometry\": 0.0")) << r.out;
}

TEST(Import, ManyBeaconSitesTakeTheirStopsCountsAndLocateAsTheScene) {
  // The bundled eight-beacon site with one outlier: its stops hold five directions each.
  json scene =
      json::parse(read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/site8_scene.json"));
  json site = scene;
  site.erase("stops");
  const std::string site_file = scratch_path("site8.json"), csv = scratch_path("rec8.csv");
  write_file(site_file, site.dump());
  std::string rows = "stop,hz,v,odometry\n";
  for (std::size_t i = 0; i < scene["stops"].size(); ++i) {
    const json& stop = scene["stops"][i];
    for (const json& m : stop["measurements"]) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%zu,%.17g,%.17g,", i, m["azimuth_deg"].get<double>(),
                    m["elevation_deg"].get<double>());
      rows += buf;
      if (i > 0) rows += json(stop["odometry"]).dump();
      rows += "\n";
    }
  }
  write_file(csv, rows);
  const int directions = static_cast<int>(scene["stops"][0]["measurements"].size());
  ASSERT_GT(directions, 3);
  auto r = run_setloc("import --site " + site_file + " " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json imported = json::parse(r.out);
  EXPECT_EQ(imported["stops"][0]["measurements"].size(), static_cast<std::size_t>(directions));
  // The same candidates as the scene itself (hz, v in degrees are azimuth, elevation).
  r = run_setloc("locate --json --threads 1 --site " + site_file + " " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json from_recording = json::parse(r.out);
  r = run_setloc("locate --json --threads 1 -", scene.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json from_scene = json::parse(r.out);
  EXPECT_EQ(from_recording["status"], from_scene["status"]);
  ASSERT_EQ(from_recording["stops"].size(), from_scene["stops"].size());
  for (std::size_t i = 0; i < from_scene["stops"].size(); ++i) {
    const json& a = from_recording["stops"][i]["candidates"];
    const json& b = from_scene["stops"][i]["candidates"];
    ASSERT_EQ(a.size(), b.size()) << "stop " << i;
    for (std::size_t c = 0; c < a.size(); ++c) {
      EXPECT_EQ(a[c]["association"], b[c]["association"]) << "stop " << i;
      EXPECT_EQ(a[c]["spurious"], b[c]["spurious"]) << "stop " << i;
    }
  }
  // Fewer directions than the outliers allow: the count names the site's numbers.
  std::string short_rows = "stop,hz,v,odometry\n";
  for (const json& m : std::vector<json>(scene["stops"][0]["measurements"].begin(),
                                         scene["stops"][0]["measurements"].begin() + 3)) {
    short_rows += "0," + m["azimuth_deg"].dump() + "," + m["elevation_deg"].dump() + ",\n";
  }
  write_file(csv, short_rows);
  r = run_setloc("import --site " + site_file + " " + csv);
  EXPECT_EQ(r.exit_code, 2);
  const int q = site.value("outliers", 0);
  EXPECT_TRUE(has(r.err, csv + ":2:1: stop 0 has 3 measurements; a stop needs " +
                             std::to_string(3 + q) + " to "))
      << r.err;
}

// A site with four beacons on a line takes stops of at least q + 4 + 1 measurements: fewer are
// named in the recording, with the site's numbers.
TEST(Import, ASiteWithBeaconsOnALineCountsThemInTheStopsSize) {
  const std::string site = scratch_path("line_site.json");
  write_file(site, R"({"beacons": [[0,0,1],[10,0,1],[25,0,1],[37,0,1],[5,30,2],[30,40,3],[60,20,1]],
                      "range": [1, 200], "angle_error_arcsec": {"azimuth": 20, "elevation": 20},
                      "odometry_error": 0.01, "tracked": false})");
  const std::string csv = scratch_path("line.csv");
  write_file(csv, "stop,hz,v,odometry\n0,10,1,\n0,40,1,\n0,80,2,\n0,120,1,\n");
  const auto r = run_setloc("import --site " + site + " " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, csv + ":2:1: stop 0 has 4 measurements; a stop needs 5 to 7 (7 beacons, "
                               "4 of them on one line, at most 0 of no beacon)"))
      << r.err;
  write_file(csv, "stop,hz,v,odometry\n0,10,1,\n0,40,1,\n0,80,2,\n0,120,1,\n0,200,1,\n");
  EXPECT_EQ(run_setloc("import --site " + site + " " + csv).exit_code, 0);
}

struct BadCase {
  std::string text;
  std::string where;  // LINE:COLUMN
  std::string why;
};

// Each case written to `file` and run through every command with --site `site`: exit 2, nothing
// on standard output, and standard error starting with FILE:LINE:COLUMN and holding the reason.
void expect_refused(const std::string& file, const std::string& site,
                    const std::vector<BadCase>& cases, const std::vector<std::string>& commands) {
  for (const BadCase& c : cases) {
    write_file(file, c.text);
    for (const std::string& cmd : commands) {
      const auto r = run_setloc(cmd + " --site " + site + " " + file);
      EXPECT_EQ(r.exit_code, 2) << cmd << ": " << c.text;
      EXPECT_TRUE(r.out.empty()) << cmd << ": " << c.text;
      EXPECT_EQ(r.err.rfind(file + ":" + c.where + ": ", 0), 0u) << cmd << ": " << r.err;
      EXPECT_TRUE(has(r.err, c.why)) << cmd << ": " << r.err;
    }
  }
}

// A site of three beacons for the recordings below.
std::string bad_case_site() {
  const std::string site = scratch_path("site.json");
  write_file(site, R"({"beacons": [[0,0,0.5],[32,6,2.5],[9,27,1.2]], "range": [1, 200],
                      "angle_error_arcsec": {"azimuth": 100, "elevation": 100},
                      "odometry_error": 0.01})");
  return site;
}

TEST(Import, MalformedGsiWordsAreNamedByFileLineAndColumn) {
  const std::string good = "110001+00000001 21.102+33184202 22.102+10085188\n";
  const std::vector<BadCase> cases = {
      {good + "110002+00000002 21.102*29681645 22.102+10364692\n", "2:23", "expected the sign"},
      {good + "110002+00000002 21.109+29681645 22.102+10364692\n", "2:22", "angle unit code '9'"},
      {good + "110002+00000002 21.103+29681645 22.103+10364692\n", "2:22",
       "angle unit deg after gon"},
      {good + "110002+00000002 21.102+2968164 22.102+10364692\n", "2:17", "15 characters"},
      {good + "110002+00000002 21.102+29681x45 22.102+10364692\n", "2:29", "expected digits"},
      {good + "110002+00000002 21.102+29681645\n", "2:1", "Hz (word 21) without V"},
      {good + "1x0002+00000002 21.102+29681645 22.102+10364692\n", "2:1", "word index"},
      {"110001+00000001 21.104+33160202 22.104+10085188\n", "1:27", "60 minutes"},
      {good + "110002+00000002 21.102+29681645 22.102+10364692 31..04+00001000\n", "2:54",
       "distance unit code '4'"},
      {good + "110002+00000002 21.102+29681645 21.102+10364692\n", "2:33", "twice in one block"},
      // a last word cut short, with the blank that ends every word
      {good + "110002+00000002 21.102+29681645 22.102+1036469 \n", "2:33",
       "a GSI-8 word has 15 characters, this one 14"},
      {good + "110002+00000002 21.102+29681645 22.102+10364692 31..00-00001000\n", "2:55",
       "slope distance: must be >= 0"},
      // a '*' alone: a GSI-16 block with nothing in it
      {good + "*\n", "2:1", "a GSI-16 block ('*') with no word after it"},
      {good + "*   \n", "2:1", "a GSI-16 block ('*') with no word after it"},
      // the odometry's sign is position 7, not in the data; a second '.' is no number
      {"410000+00000001 42...0-000-1.25\n" + good, "1:27", "data: expected a number"},
      {"410000+00000001 42...0+0000+1.5\n" + good, "1:28", "data: expected a number"},
      {"410000+00000001 42...0+01.2.500\n" + good, "1:28", "data: expected a number"},
      // a tab or a control character is named where it stands (it was counted into a word of 31
      // or 16 characters)
      {good + "110002+00000002\t21.102+29681645 22.102+10364692\n", "2:16",
       "a tab: the words of a block are separated by blanks"},
      {good + "110002+00000002 21.102+2968" + std::string(1, '\0') + "645 22.102+10364692\n",
       "2:28", "a control character (0x00): a block holds printable ASCII characters and blanks"},
      {good + "110002+00000002 21.102+2968\xc3\xa9" + "45 22.102+10364692\n", "2:28",
       "a byte beyond ASCII (0xC3)"},
      {good + "110002+00000002 21.102+2968\x7f" + "645 22.102+10364692\n", "2:28",
       "a control character (0x7F)"},
      // CR alone as the line end would read the file as one line
      {good.substr(0, good.size() - 1) + "\r" + good, "1:48", "a carriage return inside a line"},
      // a code block's words after a measurement's: the stop's beginning and its odometry were
      // dropped without a word (two stops read as one)
      {good + "110002+00000002 21.102+29681645 22.102+10364692 41....+0000STOP 42....+0002.658\n",
       "2:49", "word 41 (a code block) must begin its block"},
      {good + "110002+00000002 21.102+29681645 22.102+10364692 42....+0002.658\n", "2:49",
       "word 42 (odometry) outside a code block"},
      {good + "840000+00001000 850000+00002000 860000+00000300 42....+0002.658\n", "2:49",
       "word 42 (odometry) outside a code block"},
  };
  expect_refused(scratch_path("bad.gsi"), bad_case_site(), cases, {"import", "locate"});
}

TEST(Import, MalformedCsvRowsAreNamedByFileLineAndColumn) {
  const std::string head = "stop,hz,v,odometry\n";
  const std::string stop0 = "0,331.8,100.8,\n0,296.8,103.6,\n0,379.8,98.5,\n";
  const std::vector<BadCase> cases = {
      {head + "0,331.8,abc,\n", "2:9", "v: expected a finite number"},
      {head + stop0 + "1,331.8,100.8,\n", "5:15", "odometry: missing"},
      // stop values are labels: "00" after "0" begins a stop, which the message says
      {head + stop0 + "00,331.8,100.8,\n", "5:16",
       "odometry: missing (distance from the previous stop; stop '00' begins here)"},
      {head + "0,331.8,100.8,1.0\n", "2:15", "must be empty at the first stop"},
      {head + stop0 + "1,331.8,100.8,1\n1,296.8,103.6,2\n", "6:15",
       "differs from the stop's first"},
      {head + "0,331.8,100.8,\n1,1,1,1\n0,1,1,\n", "4:1", "again after another stop"},
      {head + "0,331.8\n", "2:8", "2 fields, the header has 4"},
      {"stop,hz\n0,1\n", "1:1", "missing column v"},
      {head + "0,331.8,100.8,\n0,296.8,103.6,\n", "2:1", "stop 0 has 2 measurements"},
      {head + "0,\"331.8,100.8,\n", "2:16", "unterminated quoted field"},
      {head + "0,331.8,100.8,\n0,1,1,\xfe\n", "3:7", "not valid UTF-8"},
      {head + "0,331.8,100.8,\n0,1,1,\xc3\n", "3:7", "not valid UTF-8"},
      {head + "0,+-331.8,100.8,\n", "2:3", "hz: expected a finite number"},
      {head + "0,331.8,1e400,\n", "2:9", "v: out of range (beyond the largest double)"},
      {head + "0,33\"1.8,100.8,\n", "2:5", "a quote inside an unquoted field"},
      {head, "2:1", "no measurements: no row after the header"},
      {head + "\n\n\n", "2:1", "no measurements: no row after the header"},
      {"stop,hz,v\r0,1,2\r", "1:10", "a carriage return inside a line"},
  };
  expect_refused(scratch_path("bad.csv"), bad_case_site(), cases, {"import"});
}

TEST(Import, EmptyRecordingsAreNamedByFileLineAndColumn) {
  const std::vector<BadCase> cases = {
      {"", "1:1", "no measurements: the recording holds no GSI word"},
      {"\n   \n\n", "1:1", "no measurements: the recording holds no GSI word"},
      {"\xEF\xBB\xBF", "1:1", "no measurements: the recording holds no GSI word"},
      {"410001+00000001\n", "1:1", "no measurements: no block with Hz and V (words 21, 22)"},
  };
  expect_refused(scratch_path("rec.gsi"), bad_case_site(), cases, {"import"});
}

// A recording that cannot be read is said as such before its name is asked for a format: a
// directory was "cannot tell the format from the name".
TEST(Import, ARecordingThatCannotBeReadIsSaidBeforeItsFormat) {
  const std::string site = bad_case_site();
  const std::string dir = scratch_path("recordings");
  std::filesystem::create_directories(dir);
  for (const std::string command : {"import --site ", "locate --site "}) {
    auto r = run_setloc(command + site + " " + dir);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(dir + ": is a directory, not a file"), std::string::npos) << r.err;
    r = run_setloc(command + site + " " + scratch_path("no_such_recording"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("no_such_recording: cannot open: "), std::string::npos) << r.err;
    // A named pipe is read once: opened twice (to check it, then to read it), its writer's data
    // was lost and the second open waited for a writer that was gone.
    const std::string fifo = scratch_path("recording_fifo.csv");
    const std::string rec = scratch_path("fifo_text.csv");
    write_file(rec, "stop,hz,v\n0,1,2\n");
    std::remove(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string err = scratch_path("fifo_err");
    const int status =
        std::system(("(timeout 20 sh -c 'cat " + rec + " > " + fifo + "' &) ; timeout 20 " +
                     SETLOC_BINARY + " " + command + site + " " + fifo + " >/dev/null 2>" + err)
                        .c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << "124: it waited on the pipe; " << read_file(err);
    EXPECT_NE(read_file(err).find("measurements"), std::string::npos) << read_file(err);
    std::remove(fifo.c_str());
    // A file that can be read and has no format in its name still asks for --format.
    const std::string plain = scratch_path("recording");
    write_file(plain, "stop,hz,v\n0,1,2\n");
    r = run_setloc(command + site + " " + plain);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot tell the format from the name"), std::string::npos) << r.err;
  }
}

TEST(Import, ValuesTheSceneRefusesAreNamedInTheRecording) {
  const std::string site = scratch_path("site.json"), csv = scratch_path("rec.csv");
  write_file(site, R"({"beacons": [[0,0,0.5],[32,6,2.5],[9,27,1.2]], "range": [1, 100],
                      "angle_error_arcsec": {"azimuth": 30, "elevation": 30},
                      "odometry_error": 0.01,
                      "angles": {"unit": "dms", "horizontal": "cw", "vertical": "zenith"}})");
  write_file(csv, "stop,v,hz\n0,84.00558,181.4500\n0,85.51223,82.05043\n0,85.5,10.6000\n");
  auto r = run_setloc("import --site " + site + " " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(r.err, csv + ":4:8: hz: not a DDD.MMSS angle: 60 minutes or more\n");
  // A value of the site is named in the site, not at a reading that uses it.
  json bad_zero = json::parse(read_file(site));
  bad_zero["angles"]["hz_zero"] = 10.6;  // 60 minutes
  const std::string zero_site = scratch_path("zero_site.json");
  write_file(zero_site, bad_zero.dump());
  write_file(csv, "stop,v,hz\n0,84.00558,181.4500\n0,85.51223,82.05043\n0,85.5,10.5000\n");
  r = run_setloc("import --site " + zero_site + " " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, zero_site + " with " + csv +
                       ": angles.hz_zero: not a DDD.MMSS angle: 60 minutes or more\n");
  bad_zero["stops"] =
      json::array({json::object({{"measurements", json::array({{{"hz", 181.45}, {"v", 84.0}},
                                                               {{"hz", 82.05}, {"v", 85.5}},
                                                               {{"hz", 10.5}, {"v", 85.5}}})}})});
  r = run_setloc("locate -", bad_zero.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "angles.hz_zero: not a DDD.MMSS angle")) << r.err;
  EXPECT_FALSE(has(r.err, "stops[")) << r.err;
  // An odometry from the command line is named there.
  write_file(csv,
             "stop,v,hz\n0,84.00558,181.4500\n0,85.51223,82.05043\n0,85.5,10.5000\n"
             "1,84.00558,181.4500\n1,85.51223,82.05043\n1,85.5,10.5000\n");
  r = run_setloc("import --odometry -1 --site " + site + " " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("--odometry: item 1 (before stop 1) is negative", 0), 0u) << r.err;
  // A site file that cannot be opened is named once.
  r = run_setloc("import --site " + site + ".missing " + csv);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, site + ".missing: cannot open: No such file or directory\n");
}

TEST(Import, CountsAndSeedsAreWholeNumbersWithReadableMessages) {
  const std::string site = scratch_path("site.json"), gsi = scratch_path("rec.gsi");
  write_file(site, R"({"beacons": [[0,0,0.5],[32,6,2.5],[9,27,1.2]], "range": [1, 200],
                      "angle_error_arcsec": {"azimuth": 100, "elevation": 100},
                      "odometry_error": 0.01})");
  write_file(gsi, "110001+00000001 21.102+33184202 22.102+10085188\n");
  auto r = run_setloc("import --help");
  EXPECT_TRUE(has(r.out, "--per-stop INT:POSITIVE ")) << r.out;
  EXPECT_FALSE(has(r.out, "--per-stop INT:POSITIVE=")) << r.out;
  for (const char* bad : {"0", "-3", "1.5", "x"}) {
    r = run_setloc("import --per-stop " + std::string(bad) + " --site " + site + " " + gsi);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(
        has(r.err, "--per-stop: must be a positive whole number, not '" + std::string(bad) + "'"))
        << r.err;
  }
  // An empty list was taken as no list.
  r = run_setloc("import --odometry '' --site " + site + " " + gsi);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "--odometry: empty: give the distances D1,D2,... (metres)")) << r.err;
  const std::string out = scratch_path("out");
  for (const char* cmd : {"simulate2d --step 50", "study3d --scenes 1"}) {
    r = run_setloc(std::string(cmd) + " --seed -1 --out " + out);
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_TRUE(has(r.err, "--seed: must be a whole number >= 0, not '-1'")) << r.err;
  }
  r = run_setloc("locate --threads -1 -", "{}");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(
      has(r.err, "--threads: must be a whole number from 0 to 1024 (0: all cores), not '-1'"))
      << r.err;
  EXPECT_FALSE(has(r.err, "17976931348623157")) << r.err;
  // Thread counts past the cap were taken and crashed (SIGSEGV, SIGFPE) or ran out of memory:
  // refused up front by every command that computes.
  for (const std::string& cmd :
       {std::string("locate -"), std::string("locate --jsonl -"),
        std::string("triangulate --beacons 0,0,30,0,15,20 -"), "simulate2d --step 50 --out " + out,
        "study3d --scenes 1 --out " + out,
        "gdop --beacons 0,0,30,0,15,20 --model range --out " + out + ".png"}) {
    for (const char* n : {"1025", "5000000", "1073741824", "2147483647", "2147483648"}) {
      r = run_setloc(cmd + " --threads " + n, "{}");
      EXPECT_EQ(r.exit_code, 2) << cmd << " " << n;
      EXPECT_TRUE(has(r.err, "--threads: '" + std::string(n) +
                                 "' is out of range: the largest allowed is 1024"))
          << r.err;
    }
  }
}

TEST(Import, TheSitesUnitMustAgreeWithTheRecordings) {
  const std::string site = scratch_path("site.json"), gsi = scratch_path("rec.gsi");
  write_file(site, R"({"beacons": [[0,0,0.5],[32,6,2.5],[9,27,1.2]], "range": [1, 200],
                      "angle_error_arcsec": {"azimuth": 100, "elevation": 100},
                      "odometry_error": 0.01, "angles": {"unit": "deg"}})");
  write_file(gsi, "110001+00000001 21.102+33184202 22.102+10085188\n");
  const auto r = run_setloc("import --site " + site + " " + gsi);
  EXPECT_EQ(r.exit_code, 2);
  // named at the first angle word (Hz, word 21 at column 17), whose unit code says gon
  EXPECT_TRUE(has(r.err, gsi + ":1:17: the recording's angles are in gon")) << r.err;
}

}  // namespace
}  // namespace setloc::testing

namespace setloc::testing {
namespace {

TEST(SurveyKeys, TargetAndBeaconErrorsAreReadAndStatedInTheOutput) {
  const std::string scene =
      read_file(std::string(SETLOC_SOURCE_DIR) + "/examples/paper001_scene.json");
  json j = json::parse(scene);
  j["target_error"] = 0.002;
  j["beacon_error"] = {0.005, 0.01, 0.0};
  auto r = run_setloc("locate --json -", j.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json out = json::parse(r.out);
  EXPECT_EQ(out["beacon_error"], json::array({0.005, 0.01, 0.0}));
  EXPECT_EQ(out["angle_bounds"]["target_error"], 0.002);
  EXPECT_EQ(out["status"], "unique");
  j["beacon_error"] = 0.005;
  j.erase("angle_error_arcsec");
  j["angle_sigma"] = {{"hz", 0.3}, {"v", 0.3}, {"unit", "mgon"}};
  r = run_setloc("locate --json -", j.dump());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  out = json::parse(r.out);
  EXPECT_EQ(out["beacon_error"], json::array({0.005, 0.005, 0.005}));
  EXPECT_EQ(out["angle_bounds"]["from"], "angle_sigma");
  EXPECT_EQ(out["angle_bounds"]["bound_sigmas"], 3.0);
  EXPECT_NEAR(out["angle_bounds"]["hz_arcsec"].get<double>(), 3 * 0.3 * 3.24, 1e-9);
  j["beacon_error"] = {0.005, 0.01};
  r = run_setloc("locate --json -", j.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "beacon_error: expected 3 numbers")) << r.err;
  // one number is named as written; one of a list by its index
  j["beacon_error"] = -1;
  r = run_setloc("locate --json -", j.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, ": beacon_error: must be >= 0")) << r.err;
  j["beacon_error"] = {0.005, -1, 0.005};
  r = run_setloc("locate --json -", j.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "beacon_error[1]: must be >= 0")) << r.err;
}

}  // namespace
}  // namespace setloc::testing
