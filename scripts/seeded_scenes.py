#!/usr/bin/env python3
"""Seeded random scenes for `setloc locate --jsonl`, written independently of the
engine's own simulator (tests and benchmarks use src/sim): three beacons 15 to
60 m apart, a level sensor within 80 m of their centroid, straight 1 m moves
along its heading, angle errors uniform within 99.9 % of the stated bound.

  scripts/seeded_scenes.py --count N --seed S [--stops K] [--untracked-share F]
      > scenes.jsonl          one scene per line
  --truth FILE               also write, per line, the true distances per stop
                             and the true association ({"r": [...], "m": [...]})

The companion scripts/compare_candidates.py compares two runs on such a file.
"""
import argparse
import json
import math
import random


def direction(p):
    x, y, z = p
    return {"azimuth_deg": math.degrees(math.atan2(y, x)),
            "elevation_deg": math.degrees(math.atan2(z, math.hypot(x, y)))}


def beacons(rng):
    while True:
        b = [[rng.uniform(0, 50), rng.uniform(0, 50), rng.uniform(0, 6)] for _ in range(3)]
        d = [math.dist(b[i], b[j]) for i, j in ((0, 1), (1, 2), (2, 0))]
        if not all(15 <= x <= 60 for x in d):
            continue
        # not collinear seen from above: the triangle's area
        ax, ay = b[1][0] - b[0][0], b[1][1] - b[0][1]
        bx, by = b[2][0] - b[0][0], b[2][1] - b[0][1]
        if abs(ax * by - ay * bx) > 50:
            return b


def scene(rng, stops, tracked, bound_arcsec):
    b = beacons(rng)
    cx = sum(p[0] for p in b) / 3
    cy = sum(p[1] for p in b) / 3
    while True:
        ang, dist = rng.uniform(0, 2 * math.pi), 80 * math.sqrt(rng.uniform(0, 1))
        x, y, z = cx + dist * math.cos(ang), cy + dist * math.sin(ang), rng.uniform(1, 3)
        if min(math.dist((x, y, z), p) for p in b) > 3:
            break
    heading = rng.uniform(-math.pi, math.pi)
    err = bound_arcsec / 3600.0 * 0.999
    order = [0, 1, 2]
    out = {"beacons": b, "range": [1.0, 200.0],
           "angle_error_arcsec": {"azimuth": bound_arcsec, "elevation": bound_arcsec},
           "odometry_error": 0.01, "model_noise": 0.0, "tracked": tracked, "stops": []}
    truth = {"r": [], "m": []}
    for k in range(stops):
        if k > 0:
            x += math.cos(heading)
            y += math.sin(heading)
            if not tracked:
                rng.shuffle(order)
        c, s = math.cos(heading), math.sin(heading)
        meas = [None] * 3
        r = []
        m = [0] * 3
        for slot, beacon in enumerate(order):
            dx, dy, dz = b[beacon][0] - x, b[beacon][1] - y, b[beacon][2] - z
            d = direction((c * dx + s * dy, -s * dx + c * dy, dz))
            d["azimuth_deg"] += rng.uniform(-err, err)
            d["elevation_deg"] += rng.uniform(-err, err)
            meas[slot] = d
            m[beacon] = slot
        for p in b:
            r.append(math.dist((x, y, z), p))
        st = {"measurements": meas}
        if k > 0:
            st["odometry"] = 1.0 + rng.uniform(-0.0099, 0.0099)
        out["stops"].append(st)
        truth["r"].append(r)
        truth["m"].append(m)
    return out, truth


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--count", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stops", type=int, default=3)
    ap.add_argument("--untracked-share", type=float, default=0.25)
    ap.add_argument("--bound-arcsec", type=float, default=100.0)
    ap.add_argument("--truth")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    truth_file = open(a.truth, "w") if a.truth else None
    for _ in range(a.count):
        tracked = rng.uniform(0, 1) >= a.untracked_share
        s, t = scene(rng, a.stops, tracked, a.bound_arcsec)
        print(json.dumps(s))
        if truth_file:
            truth_file.write(json.dumps(t) + "\n")


if __name__ == "__main__":
    main()
