#include "cli/locate_summary.hpp"

#include <algorithm>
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

// Text broken after a comma or semicolon so that no line passes kLineWidth columns, the first
// line starting at `column`, the others at `indent`.
constexpr std::size_t kLineWidth = 100;

std::string wrapped(const std::string& text, std::size_t column, const std::string& indent) {
  std::string out;
  std::size_t from = 0;
  while (from < text.size()) {
    std::size_t to = text.size();
    for (std::size_t at = text.find_first_of(",;", from); at != std::string::npos;
         at = text.find_first_of(",;", at + 1)) {
      if (at + 1 < text.size() && text[at + 1] == ' ') {
        to = at + 2;  // the piece up to and with the blank after its comma
        break;
      }
    }
    const std::string piece = text.substr(from, to - from);
    if (from > 0 && column + piece.size() > kLineWidth) {
      while (!out.empty() && out.back() == ' ') out.pop_back();
      out += "\n" + indent;
      column = indent.size();
    }
    out += piece;
    column += piece.size();
    from = to;
  }
  return out;
}

std::string candidate_line(const Candidate& c, std::size_t column) {
  static const char* const kXyz[3] = {"x", "y", "z"};
  std::string out = wrapped(matching_in_words(c), column, "        ") + "\n      position box";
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

bool described_by_association(const Candidate& c) {
  if (c.matching.empty()) return true;
  if (c.matching.size() != 3 || !c.spurious.empty()) return false;
  return std::all_of(c.matching.begin(), c.matching.end(), [](int m) { return m >= 0; });
}

std::string matching_in_words(const Candidate& c) {
  if (c.matching.empty()) return association_in_words(c.association);
  if (described_by_association(c))
    return association_in_words({c.matching[0], c.matching[1], c.matching[2]});
  std::string matched, unseen;
  std::size_t unseen_count = 0;
  for (std::size_t k = 0; k < c.matching.size(); ++k) {
    const std::string beacon = "B" + std::to_string(k);
    if (c.matching[k] >= 0) {
      matched += (matched.empty() ? "" : ", ") + beacon + " = m" + std::to_string(c.matching[k]);
    } else {
      unseen += (unseen.empty() ? "" : ", ") + beacon;
      ++unseen_count;
    }
  }
  std::string out = matched + "; ";
  if (c.spurious.empty()) {
    out += "no spurious";
  } else {
    out += "spurious";
    for (std::size_t i = 0; i < c.spurious.size(); ++i)
      out += (i == 0 ? " m" : ", m") + std::to_string(c.spurious[i]);
  }
  if (unseen_count > kUnseenListed) {
    out += "; " + std::to_string(unseen_count) + " beacons unseen";
  } else if (unseen_count > 0) {
    out += "; " + unseen + " unseen";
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
  bool by_matching = false;  // some candidate described as Bk = mj
  if (const Candidate* c = r.unique_candidate()) {
    static const char* const kXyz[3] = {"x", "y", "z"};
    static const char* const kRpy[3] = {"roll", "pitch", "yaw"};
    const Pose& p = *r.world_T_vehicle;
    out += "pose at stop " + std::to_string(r.pose_stop) +
           " (world frame; [lo, hi]: every pose consistent with the data is inside)\n";
    out += components(kXyz, p.translation(), c->enclosure.position, "m");
    out += components(kRpy, p.rpy_deg(), c->enclosure.rpy_deg, "deg");
    out += "  " + wrapped(matching_in_words(*c), 2, "    ") + "\n";
    by_matching = !described_by_association(*c);
  } else if (r.status == LocateStatus::kAmbiguous || r.status == LocateStatus::kIncomplete) {
    if (!r.stops.empty()) {
      const auto& cands = r.stops.back().candidates;
      for (std::size_t i = 0; i < cands.size(); ++i) {
        const std::string head = "  candidate " + std::to_string(i) + ": ";
        out += head + candidate_line(cands[i], head.size()) + "\n";
        by_matching = by_matching || !described_by_association(cands[i]);
      }
    }
  }
  out += std::string("indices from 0, as in the scene") +
         (by_matching ? " (Bk = mj: beacon k is measurement j)" : "") + "; " +
         count_of(r.stats.boxes_evaluated, "box", "boxes") + " evaluated in " +
         format("%.0f", r.stats.total_ms) + " ms\n" +
         "the full result as JSON: --json, --output FILE or a pipe (docs/cli.md)\n";
  return out;
}

}  // namespace setloc::cli
