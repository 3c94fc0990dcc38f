#include "cli/locate_summary.hpp"

#include <cstdio>

namespace setloc::cli {
namespace {

std::string format(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, a);
  return buf;
}

std::string interval_text(const Interval& x) {
  return "[" + format("%.3f", x.lo()) + ", " + format("%.3f", x.hi()) + "]";
}

// One line per component: "  x        14.819 m   [14.770, 14.868]".
std::string components(const char* const names[3], const Eigen::Vector3d& value,
                       const IVector3& box, const char* unit) {
  std::string out;
  for (int i = 0; i < 3; ++i) {
    char line[160];
    const Interval& x = box[i];
    std::snprintf(line, sizeof line, "  %-6s %10.3f %-3s [%.3f, %.3f]\n", names[i], value[i], unit,
                  x.lo(), x.hi());
    out += line;
  }
  return out;
}

std::string candidate_line(const Candidate& c) {
  static const char* const kXyz[3] = {"x", "y", "z"};
  std::string out = association_in_words(c.association) + "\n      position box";
  for (int i = 0; i < 3; ++i) {
    out += std::string(" ") + kXyz[i] + " " + interval_text(c.enclosure.position[i]);
  }
  return out + " m";
}

}  // namespace

std::string count_of(std::size_t n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural.empty() ? singular + "s" : plural);
}

std::string association_in_words(const Association& m) {
  std::string out;
  for (int measurement = 0; measurement < 3; ++measurement) {
    for (std::size_t k = 0; k < m.size(); ++k) {
      if (m[k] != measurement) continue;
      if (!out.empty()) out += ", ";
      out += "measurement " + std::to_string(measurement) + " is beacon " + std::to_string(k);
    }
  }
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k] < 0) out += (out.empty() ? "beacon " : ", beacon ") + std::to_string(k) + " unseen";
  }
  return out;
}

std::string locate_summary(const LocateResult& r) {
  std::string out;
  for (std::size_t i = 0; i < r.stops.size(); ++i) {
    const StopResult& s = r.stops[i];
    out += "stop " + std::to_string(i) + ": " + count_of(s.candidates.size(), "candidate") + ", " +
           count_of(s.boxes, "box", "boxes");
    if (s.planar) out += " (elevations all near 0: planar, heights ill-conditioned)";
    out += "\n";
  }
  const std::size_t last = r.stops.empty() ? 0 : r.stops.size() - 1;
  switch (r.status) {
    case LocateStatus::kUnique:
      out += "status: unique: one candidate left at stop " + std::to_string(r.pose_stop) + "\n";
      break;
    case LocateStatus::kAmbiguous:
      out += "status: ambiguous: " + count_of(r.stops.back().candidates.size(), "candidate") +
             " left after the last stop (" + std::to_string(last) +
             "); more stops would separate them\n";
      break;
    case LocateStatus::kEmpty:
      out += "status: empty: no pose is consistent with the measurements within their bounds";
      out += r.message.empty() ? "\n" : " (" + r.message + ")\n";
      break;
    case LocateStatus::kIncomplete:
      out += "status: incomplete: " +
             (r.message.empty() ? std::string("a limit was hit") : r.message) +
             "; the stops above are what was done\n";
      break;
  }
  if (const Candidate* c = r.unique_candidate()) {
    static const char* const kXyz[3] = {"x", "y", "z"};
    static const char* const kRpy[3] = {"roll", "pitch", "yaw"};
    const Pose& p = *r.world_T_vehicle;
    out += "pose at stop " + std::to_string(r.pose_stop) +
           " (world frame; [lo, hi]: every pose consistent with the data is inside)\n";
    out += components(kXyz, p.translation(), c->enclosure.position, "m");
    out += components(kRpy, p.rpy_deg(), c->enclosure.rpy_deg, "deg");
    out += "  " + association_in_words(c->association) + "\n";
  } else if (r.status == LocateStatus::kAmbiguous || r.status == LocateStatus::kIncomplete) {
    if (!r.stops.empty()) {
      const auto& cands = r.stops.back().candidates;
      for (std::size_t i = 0; i < cands.size(); ++i) {
        out += "  candidate " + std::to_string(i) + ": " + candidate_line(cands[i]) + "\n";
      }
    }
  }
  out += "indices from 0, as in the scene; " + count_of(r.stats.boxes_evaluated, "box", "boxes") +
         " evaluated in " + format("%.0f", r.stats.total_ms) + " ms\n" +
         "the full result as JSON: --json, --output FILE or a pipe (docs/cli.md)\n";
  return out;
}

}  // namespace setloc::cli
