#include "cli/help_topics.hpp"

#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/choice.hpp"
#include "cli/exit_codes.hpp"

namespace setloc::cli {
namespace {

struct Topic {
  const char* name;
  const char* summary;
  const char* text;
};

const Topic kTopics[] = {
    {"locate", "what setloc locate computes, with examples",
     R"(setloc locate [OPTIONS] [SCENE.json|-]

Finds every pose of the vehicle consistent with the directions (azimuth,
elevation) of look-alike beacons measured at each stop, within their error
bounds (Bouvet & Garcia 2001). The answer is a set of candidates: one per
connected component of a guaranteed subpaving of the sensor-beacon distances,
for each of the six ways the three measurements can be matched to the beacons.
With more beacons (some unseen) and measurements (up to the scene's "outliers"
of no beacon), each candidate also says which beacon every measurement is of.
The odometry of each later stop prunes them; when one is left, its 6-DoF pose
is given. Every pose consistent with the data lies in the candidates' boxes.

  setloc locate examples/paper001_scene.json          a summary on a terminal
  setloc locate --json examples/paper001_scene.json   the JSON result
  setloc locate scene.json > result.json              piped: the JSON result
  setloc locate --jsonl scenes.jsonl                  one JSON line per scene

More: setloc help scene, setloc help output, setloc locate --help, docs/cli.md.
)"},
    {"scene", "the scene file of setloc locate: keys, units, frames",
     R"(A scene is one JSON object (with --jsonl: one per line):

  beacons             [[x,y,z], [x,y,z], [x,y,z], ...]  metres, world frame F0:
                      three or more (up to 64), not all on one line; with L >= 3
                      on a line, every stop needs q + L + 1 measurements or more
  range               [min, max]  metres: every sensor-beacon distance is inside
  angle_error_arcsec  {"azimuth": a, "elevation": e}  bound on |error|, arc seconds
  odometry_error      metres: bound on |error| of each travelled distance
  model_noise         optional, default 0: bound on the prediction model noise
  sensor_in_vehicle   optional {"translation": [x,y,z], "rpy_deg": [r,p,y]}:
                      the sensor frame FS in the vehicle frame FM
  tracked             optional, default true: measurement m is of the same
                      beacon at every stop (false: any order at every stop)
  epsilon             optional, default 0.1 m: paving precision (--epsilon wins)
  stops               [{"measurements": [3 to 16 x {"azimuth_deg": a,
                        "elevation_deg": e}]}, {"odometry": d, ...}, ...]
  outliers            optional, default 0: q, at most q measurements of each stop
                      are of no beacon (q <= M - 3); see "Many beacons" below

Instruments (all optional; docs/cli.md, "Instruments and recordings"):
  angles              {"unit": deg|gon|rad|mil|dms, "horizontal": ccw|cw,
                       "vertical": elevation|zenith, "hz_zero": h}: the
                      conventions of measurements written {"hz": h, "v": v}
  angle_sigma         {"hz": s, "v": s, "unit": arcsec|mgon|mrad}: datasheet
                      sigmas; bound = bound_sigmas (default 3) * sigma, used
                      when angle_error_arcsec is absent
  target_error        metres: bound on the sighted point's distance to its beacon
  beacon_error        metres: bound on each beacon coordinate (or one per beacon)

azimuth = atan2(yS, xS) and elevation = atan(zS / hypot(xS, yS)), in degrees,
of the beacon in the sensor frame. Between two stops the vehicle moves
`odometry` metres along the sensor's xS axis of the previous stop. rpy_deg:
R = Rz(yaw) Ry(pitch) Rx(roll). Unknown keys are warned about and ignored.

Many beacons: a candidate's association has one entry per beacon (its
measurement, or -1 when unseen or not matched), "spurious" lists the
measurements taken as of no beacon, r_hull one interval per beacon.

Examples: examples/paper001_scene.json (three beacons),
examples/site8_scene.json (eight beacons, one spurious direction per stop).
More: docs/cli.md, "Scene" and "Many beacons".
)"},
    {"output", "what setloc locate prints: summary, JSON, --output, --compact",
     R"(Where the result goes:
  standard output a terminal   a short summary (--json: the JSON instead)
  standard output piped        the JSON result, indented (--compact: one line)
  --summary                    the summary, even when piped
  --output FILE                the JSON to FILE (standard output: the summary
                               on a terminal or with --summary, else nothing)
  --jsonl                      one JSON line per scene, in input order

The JSON: "status" (unique, ambiguous, empty, incomplete); "stops", per stop
"boxes" and "candidates" (each with "association" [m0,m1,m2]: m_k is the
measurement of beacon k, "r_hull" in metres, "position_box", "rpy_deg_box");
"stats" (boxes evaluated, times in ms); with status unique, "pose": "stop",
"position" (metres, world frame), "rotation" (world_R_vehicle, row by row),
"rpy_deg" [roll, pitch, yaw], "quaternion" [w,x,y,z], "r", "association",
"covariance" (6x6 over x, y, z, rotation about world X, Y, Z; first order),
"covariance_from" (sigma or bound/sqrt(3)) and "ros" (frame, position,
orientation_xyzw, covariance: 36 numbers row-major, as in
geometry_msgs/PoseWithCovariance); each candidate's "pose" has the same.
The boxes are the guarantee; the covariance is a linearisation (docs/handoff.md).
Messages and warnings go to standard error.

More: docs/cli.md, "setloc locate", "Output".
)"},
    {"exit-codes", "what the exit status of every subcommand means",
     R"(Exit status of every subcommand:
  0  success (for locate: also "ambiguous" and "empty", which are answers)
  1  internal error (a bug, or the build's rounding self-check failed; see
     setloc --version); for study3d also: the truth was missed
  2  unusable input or arguments: the message on standard error names the
     option, the file and line, or the JSON path, and what is wrong
  3  a resource limit was hit (--max-boxes, --deadline, or memory under an
     address-space limit): the results so far are printed, with status
     "incomplete"

More: docs/cli.md, "Exit codes".
)"},
    {"references", "the works setloc implements",
     R"(Works cited by author and year in the help and the documents:
  Bouvet & Garcia (2001): guaranteed 3-D localization with an odometer, an
    automatic theodolite and indistinguishable landmarks (setloc locate)
  Esteves, Carvalho & Couto (2006): an improved Generalized Geometric
    Triangulation algorithm (triangulate --method ggt, simulate2d)
  Kelly (2004): precision dilution in triangulation based mobile robot
    position estimation (gdop, covariances)
  Pierlot & Van Droogenbroeck (2014): a new three object triangulation
    algorithm, ToTal (triangulate --method total)

Full titles and venues: docs/references.md.
)"},
};

std::vector<std::string> topic_names() {
  std::vector<std::string> names;
  for (const Topic& t : kTopics) names.push_back(t.name);
  return names;
}

}  // namespace

CLI::App* add_help_command(CLI::App& app, HelpOptions* options) {
  auto* cmd = app.add_subcommand(
      "help",
      "Short help on a topic (setloc help lists them); the full description is docs/cli.md.");
  cmd->add_option("topic", options->topic, "The topic; none: list the topics")
      ->transform(choice_validator(topic_names()))
      ->type_name(choice_list(topic_names()));
  return cmd;
}

std::string help_text(const std::string& topic) {
  // Any case, as every enumerated name (the option's validator already gives the topic's name).
  const std::vector<std::string> names = topic_names();
  const std::size_t i = find_choice(names, topic);
  if (i < names.size()) return kTopics[i].text;
  std::string out = "setloc help TOPIC, where TOPIC is one of:\n";
  for (const Topic& t : kTopics) {
    char line[160];
    std::snprintf(line, sizeof line, "  %-12s %s\n", t.name, t.summary);
    out += line;
  }
  return out +
         "\nsetloc SUBCOMMAND --help describes every option; docs/cli.md describes the whole "
         "command.\n";
}

int run_help(const HelpOptions& options) {
  const std::string text = help_text(options.topic);
  std::fwrite(text.data(), 1, text.size(), stdout);
  return kExitOk;
}

}  // namespace setloc::cli
