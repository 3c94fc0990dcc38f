#!/usr/bin/env python3
"""Compares two `setloc locate --jsonl --compact` runs on the same scenes, line
by line: status, stops, candidates per stop (count and associations), and the
candidates' r_hull bounds, matched by association and overlap, in units of the
paving's epsilon. With --truth (from scripts/seeded_scenes.py) it also checks
that the true distances lie in a candidate hull of the true association at
every reported stop of both runs.

  scripts/compare_candidates.py OLD.jsonl NEW.jsonl [--truth T.jsonl] [--epsilon E]

Exit 0 when the runs agree (counts, associations, statuses, every hull bound
within --tolerance epsilons, truth covered), 1 otherwise; a summary on stdout.
"""
import argparse
import json
import sys


def hull_distance(a, b):
    return max(max(abs(a[k][0] - b[k][0]), abs(a[k][1] - b[k][1])) for k in range(3))


def holds(hull, r):
    return all(hull[k][0] <= r[k] <= hull[k][1] for k in range(3))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--truth")
    ap.add_argument("--epsilon", type=float, default=0.1)
    ap.add_argument("--tolerance", type=float, default=2.0,
                    help="largest hull bound difference accepted, in epsilons (default 2)")
    a = ap.parse_args()
    old = [json.loads(l) for l in open(a.old)]
    new = [json.loads(l) for l in open(a.new)]
    truth = [json.loads(l) for l in open(a.truth)] if a.truth else None
    problems = []
    if len(old) != len(new):
        problems.append(f"{len(old)} results against {len(new)}")
    n = min(len(old), len(new))
    stops = cands = 0
    worst = 0.0
    within_one = 0
    uncovered = {"old": 0, "new": 0}
    for i in range(n):
        o, w = old[i], new[i]
        if o.get("status") != w.get("status"):
            problems.append(f"scene {i}: status {o.get('status')} against {w.get('status')}")
        so, sw = o.get("stops", []), w.get("stops", [])
        if len(so) != len(sw):
            problems.append(f"scene {i}: {len(so)} stops against {len(sw)}")
        for s in range(min(len(so), len(sw))):
            stops += 1
            co, cw = so[s]["candidates"], sw[s]["candidates"]
            if len(co) != len(cw):
                problems.append(f"scene {i} stop {s}: {len(co)} candidates against {len(cw)}")
                continue
            if sorted(tuple(c["association"]) for c in co) != sorted(tuple(c["association"]) for c in cw):
                problems.append(f"scene {i} stop {s}: other associations")
                continue
            free = list(cw)
            for c in co:
                same = [d for d in free if d["association"] == c["association"]]
                best = min(same, key=lambda d: hull_distance(c["r_hull"], d["r_hull"]))
                free.remove(best)
                dist = hull_distance(c["r_hull"], best["r_hull"]) / a.epsilon
                cands += 1
                worst = max(worst, dist)
                within_one += dist <= 1.0
                if dist > a.tolerance:
                    problems.append(f"scene {i} stop {s}: hulls {dist:.2f} epsilons apart")
        if truth:
            t = truth[i]
            for name, res in (("old", o), ("new", w)):
                for s, st in enumerate(res.get("stops", [])):
                    m = t["m"][s]
                    if not any(c["association"] == m and holds(c["r_hull"], t["r"][s])
                               for c in st["candidates"]):
                        uncovered[name] += 1
                        problems.append(f"scene {i} stop {s}: the truth is in no {name} candidate")
    print(f"scenes {n}, stops compared {stops}, candidates matched {cands}")
    print(f"hull bounds: largest difference {worst:.3f} epsilons; "
          f"{within_one} of {cands} candidates within one epsilon")
    if truth:
        print(f"stops whose truth is in no candidate: old {uncovered['old']}, new {uncovered['new']}")
    kinds = {}
    for p in problems:
        k = ("status" if "status" in p else "stops" if "stops against" in p else
             "candidate count" if "candidates against" in p else
             "associations" if "associations" in p else "hull" if "epsilons apart" in p else
             "truth" if "truth" in p else "results")
        kinds[k] = kinds.get(k, 0) + 1
    for k, n_k in sorted(kinds.items()):
        print(f"differences in {k}: {n_k}")
    for p in problems[:30]:
        print("  " + p)
    if len(problems) > 30:
        print(f"  ... {len(problems) - 30} more")
    print("agree" if not problems else f"{len(problems)} differences")
    return 0 if not problems else 1


if __name__ == "__main__":
    sys.exit(main())
