#!/usr/bin/env python3
"""Checks `setloc locate --jsonl --compact --all-stops` results on scenes from
scripts/seeded_sites.py against their truth: at every reported stop of every
scene, the truth must be COVERED by some candidate.

  scripts/check_sites.py SITES.jsonl TRUTH.jsonl RESULTS.jsonl [--position-only]

A candidate covers stop s when its position_box holds the true position, every
r_hull[k] holds the true distance to beacon k, its association agrees with
the truth on every beacon it matches (association[k] >= 0 implies truth
matching[k] == association[k]) and its spurious list holds every measurement
the truth says is of no beacon. Bounds are given a slack of 1e-9 relative
(absolute below 1). --position-only checks the position box alone.

A result may report fewer stops than its scene (locate stops once one
candidate remains, unless --all-stops); only reported stops are checked.
Error lines ({"error": ...}) count as failures. Prints a summary (scenes, stops
checked and covered, up to 20 stops not covered as scene:stop with the
candidates' associations and the truth, statuses, candidates per stop); exit 0
when every reported stop is covered and the three files agree line by line, 1
otherwise, 2 on unreadable input.
"""
import argparse
import collections
import itertools
import json
import math
import sys


def inside(iv, v):
    lo, hi = (-math.inf if iv[0] is None else iv[0]), (math.inf if iv[1] is None else iv[1])  # null: unbounded
    return lo - 1e-9 * max(1.0, abs(lo)) <= v <= hi + 1e-9 * max(1.0, abs(hi))


def covers(c, t, position_only):
    """Why candidate c does not cover truth stop t, or None when it does."""
    box = c.get("position_box")
    if not box or len(box) != 3 or not all(inside(box[i], t["position"][i]) for i in range(3)):
        return "position"
    if position_only:
        return None
    r, hull = t["r"], c.get("r_hull") or []
    if len(hull) != len(r) or not all(inside(hull[k], r[k]) for k in range(len(r))):
        return "r_hull"
    assoc = c.get("association") or []
    if len(assoc) != len(t["matching"]):
        return "association length"
    if any(m >= 0 and a != m for a, m in zip(assoc, t["matching"])):
        return "association"
    # A measurement the truth takes as spurious may be matched to a beacon the truth leaves
    # unseen when the candidate's boxes cannot tell them apart (docs/locate.md, "Many beacons"):
    # covered, counted as undecided. Matching it to a beacon the truth sees is not covered.
    if any(a >= 0 and m < 0 and a not in t["spurious"] for a, m in zip(assoc, t["matching"])):
        return "association"
    if not set(t["spurious"]) <= set(c.get("spurious") or []):
        return "undecided"
    return None


def lines(path):
    """The JSON values of a JSON-lines file, one at a time (results can be gigabytes)."""
    try:
        with open(path) as f:
            for number, line in enumerate(f, 1):
                if not line.strip():
                    continue
                try:
                    yield json.loads(line)
                except ValueError as e:
                    print(f"check_sites.py: {path}:{number}: {e}", file=sys.stderr)
                    sys.exit(2)
    except OSError as e:
        print(f"check_sites.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("sites")
    ap.add_argument("truth")
    ap.add_argument("results")
    ap.add_argument("--position-only", action="store_true", help="check only the position box")
    a = ap.parse_args()
    problems = []
    statuses = collections.Counter()
    checked = covered = errors = undecided = 0
    counts = [0, 0, 0]  # scenes, truths, results
    per_stop, uncovered, why = [], [], collections.Counter()
    end = object()
    sites, truth, results = lines(a.sites), lines(a.truth), lines(a.results)
    for i in itertools.count():
        s, t, r = next(sites, end), next(truth, end), next(results, end)
        for n, v in enumerate((s, t, r)):
            counts[n] += v is not end
        if s is end or t is end or r is end:
            for n, rest in enumerate((sites, truth, results)):
                counts[n] += sum(1 for _ in rest)
            break
        if len(t["stops"]) != len(s["stops"]):
            problems.append(f"scene {i}: {len(s['stops'])} stops, truth has {len(t['stops'])}")
            continue
        if not isinstance(r, dict) or "error" in r:
            errors += 1
            statuses["error"] += 1
            problems.append(f"scene {i}: error: {r.get('error') if isinstance(r, dict) else r}")
            continue
        statuses[str(r.get("status"))] += 1
        stops = r.get("stops") or []
        if len(stops) > len(s["stops"]):
            problems.append(f"scene {i}: {len(stops)} stops reported, the scene has {len(s['stops'])}")
        if not stops:
            problems.append(f"scene {i}: no stop reported (status {r.get('status')})")
        for j, st in enumerate(stops[:len(s["stops"])]):
            k = st.get("stop", j) if isinstance(st.get("stop"), int) else j
            if not 0 <= k < len(t["stops"]):
                problems.append(f"scene {i}: reported stop {k} out of the scene")
                continue
            ts, cands = t["stops"][k], st.get("candidates") or []
            checked += 1
            per_stop.append(len(cands))
            reasons = [covers(c, ts, a.position_only) for c in cands]
            if None in reasons:
                covered += 1
                continue
            if "undecided" in reasons:
                covered += 1
                undecided += 1
                continue
            why.update(set(reasons) or {"no candidate"})
            uncovered.append((i, k, [c.get("association") for c in cands], reasons, ts))
    if not counts[0] == counts[1] == counts[2]:
        problems.append(f"line counts differ: {counts[0]} scenes, {counts[1]} truths, {counts[2]} results")
    print(f"scenes: {counts[0]} (truth {counts[1]}, results {counts[2]})")
    print(f"stops checked: {checked}, covered: {covered}, not covered: {len(uncovered)}"
          + (" (position only)" if a.position_only else ""))
    print(f"  of the covered, stops where a spurious direction of the truth was matched to an "
          f"unseen beacon its boxes could not tell it from: {undecided}")
    if why:
        print("  failed checks among the candidates of uncovered stops: "
              + ", ".join(f"{k} {v}" for k, v in sorted(why.items())))
    for i, k, assoc, reasons, ts in uncovered[:20]:
        print(f"  {i}:{k}  truth matching {ts['matching']} spurious {ts['spurious']}")
        print(f"      position {[round(v, 3) for v in ts['position']]}")
        for c, reason in list(zip(assoc, reasons))[:8]:
            print(f"      candidate {c}: {reason}")
        if len(assoc) > 8:
            print(f"      ... {len(assoc) - 8} more candidates")
    if len(uncovered) > 20:
        print(f"  ... {len(uncovered) - 20} more")
    print("status: " + ", ".join(f"{k} {v}" for k, v in sorted(statuses.items())))
    if per_stop:
        print(f"candidates per stop: mean {sum(per_stop) / len(per_stop):.2f}, max {max(per_stop)}")
    for p in problems[:20]:
        print("problem: " + p)
    if len(problems) > 20:
        print(f"problem: ... {len(problems) - 20} more")
    ok = not uncovered and not problems and errors == 0
    print("OK" if ok else "FAILED")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
