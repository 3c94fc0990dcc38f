#!/usr/bin/env python3
"""Seeded random many-beacon scenes for `setloc locate --jsonl`, written
independently of the engine: NB beacons on a 200 m x 200 m square (heights 0 to
10 m, at least 2 m apart, no triangle of three below 1 m^2), a sensor 1 to 3 m
up, rolled and pitched by up to 3 degrees (constant over the scene), moving
1 to 3 m (or --step) along its own xS axis between stops and turning by up to
20 degrees at each stop. At each stop it measures M - K of the beacons within
--visibility metres plus K spurious directions (uniform on the sphere, at least
0.5 degree from every beacon's direction).

  scripts/seeded_sites.py --count N --seed S [--beacons NB | --beacons-min A
      --beacons-max B] [--measurements M|auto] [--spurious K] [--outliers Q]
      [--stops S] [--step D] [--untracked-share F] [--bound-arcsec B]
      [--visibility V] [--near-pass-share F] [--errors uniform|bound] [--truth FILE]
      > sites.jsonl          one scene per line
  --truth FILE               also write, per line, per stop: "position",
                             "rpy_deg" (world_R_sensor = Rz Ry Rx), "matching"
                             (per beacon: its measurement index or -1),
                             "spurious" (measurement indices of no beacon), "r"
                             (true distance to every beacon)
  --self-check               generate the same scenes, check them from their
                             JSON (directions from the true pose within the
                             bound, spurious far from beacons, moves, site)
                             and print a report instead of the scenes

Defaults: count 10, seed 1, 8 beacons, M 5, K 1, Q = K, 3 stops, moves drawn
uniform in [1, 3] m (--step D: every move D metres, D in [1, 3]), untracked
share 0.25, bound 20", visibility 120, near-pass share 0, errors uniform.
--measurements auto: M - K = min(visible, 3 + random 0..3) per scene. Tracked
scenes measure the same beacons in the same slots at every stop (spurious at
fixed slots); untracked ones pick and shuffle anew at each stop. A near pass
drives a level-pitched sensor (roll kept) straight, without turns, at a
beacon's height past it at 0.5 to 3 m; its range is [0.1, V], else [1, V].
The companion scripts/check_sites.py checks `setloc locate` results on them.
"""
import argparse
import itertools
import json
import math
import random
import sys


def rot(rpy_deg):  # world_R_sensor = Rz(yaw) Ry(pitch) Rx(roll)
    (cr, sr), (cp, sp), (cy, sy) = ((math.cos(math.radians(v)), math.sin(math.radians(v))) for v in rpy_deg)
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def to_sensor(R, pos, p):  # R^T (p - pos)
    d = [p[i] - pos[i] for i in range(3)]
    return [sum(R[i][j] * d[i] for i in range(3)) for j in range(3)]


def wrap(deg):
    return (deg + 180.0) % 360.0 - 180.0


def direction(v):
    return math.degrees(math.atan2(v[1], v[0])), math.degrees(math.atan2(v[2], math.hypot(v[0], v[1])))


def unit(az, el):
    a, e = math.radians(az), math.radians(el)
    return [math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)]


def angle_deg(u, v):
    c = sum(a * b for a, b in zip(u, v)) / (math.hypot(*u) * math.hypot(*v))
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def area(a, b, c):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    return 0.5 * math.hypot(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def site_problems(b):
    for i, j in itertools.combinations(range(len(b)), 2):
        if math.dist(b[i], b[j]) < 2:
            return f"beacons {i}, {j} closer than 2 m"
    for i, j, k in itertools.combinations(range(len(b)), 3):
        if area(b[i], b[j], b[k]) < 1:
            return f"beacons {i}, {j}, {k}: triangle below 1 m^2"
    return None


def site(rng, nb):
    while True:
        b = [[rng.uniform(0, 200), rng.uniform(0, 200), rng.uniform(0, 10)] for _ in range(nb)]
        if site_problems(b) is None:
            return b


def attempt(rng, a, b, tracked, near, spurious_n, measured_n):
    """One placement and path on site b; None when a constraint fails."""
    nb, vis, stops = len(b), a.visibility, a.stops
    rmin = 0.1 if near is not None else 1.0
    roll, pitch = rng.uniform(-3, 3), (0.0 if near is not None else rng.uniform(-3, 3))
    yaws = [rng.uniform(-180, 180)]
    steps = [a.step if a.step is not None else rng.uniform(1, 3) for _ in range(stops - 1)]
    for _ in steps:
        yaws.append(yaws[-1] + (0.0 if near is not None else rng.uniform(-20, 20)))
    if near is None:
        pos = [rng.uniform(0, 200), rng.uniform(0, 200), rng.uniform(1, 3)]
    else:
        s, off, side = rng.uniform(0, sum(steps)), rng.uniform(0.5, 3), rng.choice((-1, 1))
        c, sn = math.cos(math.radians(yaws[0])), math.sin(math.radians(yaws[0]))
        bx, by, bz = b[near]
        pos = [bx - s * c - side * off * sn, by - s * sn + side * off * c, bz]
    Rs, path = [rot((roll, pitch, y)) for y in yaws], [pos]
    for i, d in enumerate(steps):  # along xS of the previous stop
        path.append([path[-1][j] + d * Rs[i][j][0] for j in range(3)])
    dist = [[math.dist(p, q) for q in b] for p in path]
    ok = [[k for k in range(nb) if (rmin if i == 0 or near is None else 0) <= dist[i][k] <= vis]
          for i in range(stops)]
    if len(ok[0]) < (measured_n or 3):
        return None
    measured_n = measured_n or min(len(ok[0]), 3 + rng.randint(0, 3))  # None: auto
    slots, chosen = rng.sample(range(measured_n + spurious_n), measured_n + spurious_n), None
    scene = {"beacons": b, "range": [rmin, vis],
             "angle_error_arcsec": {"azimuth": a.bound_arcsec, "elevation": a.bound_arcsec},
             "odometry_error": 0.01, "outliers": a.outliers if a.outliers is not None else spurious_n,
             "tracked": tracked, "epsilon": 0.1, "stops": []}
    truth = {"stops": []}
    bound = a.bound_arcsec / 3600.0
    for i in range(stops):
        pool, forced = [k for k in ok[i] if k != near], ([] if near is None else [near])
        if tracked and chosen is not None and not all(k in ok[i] for k in chosen):
            return None
        if not tracked or chosen is None:
            if len(pool) + len(forced) < measured_n:
                return None
            chosen = forced + rng.sample(pool, measured_n - len(forced))
            rng.shuffle(chosen)
            if not tracked:
                rng.shuffle(slots)
        sensor = [to_sensor(Rs[i], path[i], p) for p in b]
        meas, matching = [None] * len(slots), [-1] * nb
        for j, k in enumerate(chosen):
            az, el = direction(sensor[k])
            daz, del_ = ((rng.choice((-1, 1)) if a.errors == "bound" else rng.uniform(-1, 1)) * 0.999 * bound
                         for _ in range(2))
            meas[slots[j]] = {"azimuth_deg": wrap(az + daz), "elevation_deg": el + del_}
            matching[k] = slots[j]
        spur = sorted(slots[measured_n:])
        for j in spur:
            while True:
                az, el = rng.uniform(-180, 180), math.degrees(math.asin(rng.uniform(-1, 1)))
                u = unit(az, el)
                if all(angle_deg(u, v) >= 0.5 for v in sensor):
                    break
            meas[j] = {"azimuth_deg": az, "elevation_deg": el}
        st = {"measurements": meas}
        if i > 0:
            st["odometry"] = steps[i - 1] + rng.uniform(-0.999, 0.999) * 0.01
        scene["stops"].append(st)
        truth["stops"].append({"position": path[i], "rpy_deg": [roll, pitch, wrap(yaws[i])],
                               "matching": matching, "spurious": spur, "r": dist[i]})
    return scene, truth


def make_scene(rng, a):
    nb = a.beacons if a.beacons is not None else rng.randint(a.beacons_min, a.beacons_max)
    tracked = rng.uniform(0, 1) >= a.untracked_share
    near_pass = rng.uniform(0, 1) < a.near_pass_share
    measured_n = None if a.measurements == "auto" else int(a.measurements) - a.spurious
    for _ in range(1000):
        b = site(rng, nb)
        for _ in range(200):
            near = rng.randrange(nb) if near_pass else None
            out = attempt(rng, a, b, tracked, near, a.spurious, measured_n)
            if out:
                return out
    sys.exit("seeded_sites.py: no scene meets the constraints in 200000 tries (visibility? measurements?)")


def check(scene, truth, stats):
    """Problems of one scene against its truth, from their JSON alone."""
    b, rng_, bound = scene["beacons"], scene["range"], scene["angle_error_arcsec"]["azimuth"] / 3600.0
    pr, ts = [p for p in [site_problems(b)] if p], truth["stops"]
    if len(ts) != len(scene["stops"]):
        return pr + ["stop counts differ"]
    for i, (st, t) in enumerate(zip(scene["stops"], ts)):
        R, pos, meas = rot(t["rpy_deg"]), t["position"], st["measurements"]
        used = sorted([m for m in t["matching"] if m >= 0] + t["spurious"])
        if used != list(range(len(meas))):
            pr.append(f"stop {i}: matching and spurious do not partition the measurements")
            continue
        sensor = [to_sensor(R, pos, q) for q in b]
        for k, m in enumerate(t["matching"]):
            if abs(t["r"][k] - math.dist(pos, b[k])) > 1e-9:
                pr.append(f"stop {i}: r[{k}] wrong")
            if m < 0:
                continue
            az, el = direction(sensor[k])
            if abs(wrap(meas[m]["azimuth_deg"] - az)) > bound or abs(meas[m]["elevation_deg"] - el) > bound:
                pr.append(f"stop {i}: measurement {m} of beacon {k} beyond the bound")
            if t["r"][k] > rng_[1] + 1e-9 or (i == 0 or rng_[0] >= 1) and t["r"][k] < rng_[0] - 1e-9:
                pr.append(f"stop {i}: measured beacon {k} at {t['r'][k]:.3f} m, out of range")
        for m in t["spurious"]:
            u = unit(meas[m]["azimuth_deg"], meas[m]["elevation_deg"])
            stats["sep"] = min(stats["sep"], *(angle_deg(u, v) for v in sensor))
            if min(angle_deg(u, v) for v in sensor) < 0.5 - 1e-9:
                pr.append(f"stop {i}: spurious {m} within 0.5 deg of a beacon")
        if len(t["spurious"]) > scene["outliers"]:
            pr.append(f"stop {i}: more spurious than outliers")
        roll, pitch, yaw = t["rpy_deg"]
        if abs(roll) > 3 or abs(pitch) > 3 or [roll, pitch] != ts[0]["rpy_deg"][:2]:
            pr.append(f"stop {i}: roll/pitch not constant within 3 deg")
        if i > 0:
            R0, p0 = rot(ts[i - 1]["rpy_deg"]), ts[i - 1]["position"]
            d = [pos[j] - p0[j] for j in range(3)]
            x = [r[0] for r in R0]
            along = sum(d[j] * x[j] for j in range(3))
            across = math.hypot(*[d[j] - along * x[j] for j in range(3)])
            if across > 1e-9 or abs(along - st["odometry"]) > scene["odometry_error"] or not 1 <= along <= 3:
                pr.append(f"stop {i}: move not along xS within the odometry bound")
            if abs(wrap(yaw - ts[i - 1]["rpy_deg"][2])) > 20 + 1e-9:
                pr.append(f"stop {i}: turn beyond 20 deg")
            if scene["tracked"] and (t["matching"] != ts[0]["matching"] or t["spurious"] != ts[0]["spurious"]):
                pr.append(f"stop {i}: tracked scene changes its matching")
    return pr


def closest_approach(scene, truth):
    """Smallest distance from the path (segments between stops) to a beacon."""
    best = math.inf
    path = [t["position"] for t in truth["stops"]]
    for q in scene["beacons"]:
        for p0, p1 in zip(path, path[1:] or path):
            d = [p1[j] - p0[j] for j in range(3)]
            dd = sum(v * v for v in d) or 1.0
            s = max(0.0, min(1.0, sum((q[j] - p0[j]) * d[j] for j in range(3)) / dd))
            best = min(best, math.dist(q, [p0[j] + s * d[j] for j in range(3)]))
    return best


def self_check(rng, a):
    n = dict.fromkeys(("stops", "measurements", "spurious", "tracked"), 0)
    problems, near, stats = [], [], {"sep": math.inf}
    for i in range(a.count):
        s, t = (json.loads(json.dumps(x)) for x in make_scene(rng, a))
        problems += [f"scene {i}: {p}" for p in check(s, t, stats)]
        n["stops"] += len(s["stops"])
        n["measurements"] += sum(len(st["measurements"]) for st in s["stops"])
        n["spurious"] += sum(len(st["spurious"]) for st in t["stops"])
        n["tracked"] += s["tracked"]
        near += [closest_approach(s, t)] if s["range"][0] < 1 else []
    print(f"self-check: {a.count} scenes, {len(near)} near passes, " + ", ".join(f"{v} {k}" for k, v in n.items()))
    if n["spurious"]:
        print(f"  spurious: at least {stats['sep']:.3f} deg from every beacon's direction")
    if near:
        print(f"  near passes: closest approach of the path to a beacon in [{min(near):.3f}, {max(near):.3f}] m")
    for p in problems[:20]:
        print("  " + p)
    print(f"  {len(problems)} problems")
    return 1 if problems else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    for name, default in (("count", 10), ("seed", 1), ("beacons", None), ("beacons-min", None),
                          ("beacons-max", None), ("spurious", 1), ("outliers", None), ("stops", 3)):
        ap.add_argument("--" + name, type=int, default=default)
    ap.add_argument("--measurements", default="5", help="M per stop, or auto")
    for name, default in (("untracked-share", 0.25), ("bound-arcsec", 20.0), ("visibility", 120.0),
                          ("near-pass-share", 0.0), ("step", None)):
        ap.add_argument("--" + name, type=float, default=default)
    ap.add_argument("--errors", choices=("uniform", "bound"), default="uniform")
    ap.add_argument("--truth")
    ap.add_argument("--self-check", action="store_true")
    a = ap.parse_args()
    if (a.beacons_min is None) != (a.beacons_max is None) or (a.beacons and a.beacons_min):
        ap.error("--beacons NB, or --beacons-min A and --beacons-max B")
    a.beacons = a.beacons or (None if a.beacons_min else 8)
    lo, hi = (a.beacons, a.beacons) if a.beacons else (a.beacons_min, a.beacons_max)
    auto = a.measurements == "auto"
    if not auto and (not a.measurements.isdigit() or not 1 <= int(a.measurements) - a.spurious <= lo):
        ap.error("--measurements: auto, or M with 1 <= M - spurious <= beacons")
    if a.spurious < 0 or a.stops < 1 or not 3 <= lo <= hi:
        ap.error("need --spurious >= 0, --stops >= 1, 3 <= beacons-min <= beacons-max")
    if a.step is not None and not 1 <= a.step <= 3:
        ap.error("--step: D in [1, 3] metres")
    rng = random.Random(a.seed)
    if a.self_check:
        sys.exit(self_check(rng, a))
    truth_file = open(a.truth, "w") if a.truth else None
    for _ in range(a.count):
        s, t = make_scene(rng, a)
        print(json.dumps(s))
        if truth_file:
            truth_file.write(json.dumps(t) + "\n")


if __name__ == "__main__":
    main()
