#!/usr/bin/env python3
"""The hand-off: a guaranteed initial pose starts an extended Kalman filter.

A simulated vehicle (sensor 1.8 m above its origin) drives 200 m on flat ground in
straight one-metre steps, turning at some stops, past three look-alike beacons, and
its theodolite measures the three directions (azimuth and elevation, errors uniform
within +-100 arc seconds) at every stop; odometry gives each step's length (error
within +-1 cm) and a gyro the turn at a stop.

1. setloc.locate on the first stops of the recording gives the unique pose, its
   6x6 covariance and the association (which measurement is which beacon).
2. An error-state EKF starts from that pose and covariance: state world_T_vehicle,
   error (dt, dtheta) with R = exp([dtheta]x) R_hat (the covariance's convention,
   docs/handoff.md); prediction by the odometry, update by the six angles with the
   associations known from then on (the sensor keeps the order: tracked).
3. Every 50 m setloc.locate runs again on three stops of the recording: its
   guaranteed boxes are drawn beside the filter's 3-sigma ellipses.

Consistency criterion (--check): at >= 95% of the steps, each of the six error
components (x, y, z, rotation about world X, Y, Z) is within 3 sigma of the EKF's
own covariance.

Usage: ekf_handoff.py [--seed S] [--svg FILE] [--check]
(setloc importable: installed, or PYTHONPATH=build/python.)
"""

import argparse
import math
import sys

import numpy as np

import setloc

ARCSEC = math.pi / (180.0 * 3600.0)
BEACONS = np.array([[0.0, 0.0, 0.5], [70.0, 10.0, 6.0], [25.0, 60.0, 3.0]])
MOUNT_T = np.array([0.0, 0.0, 1.8])  # vehicle_T_sensor: the sensor 1.8 m up, axes aligned
ANGLE_BOUND = 100.0  # arc seconds, each azimuth and elevation
ODOMETRY_BOUND = 0.01  # metres, each step
GYRO_SIGMA = math.radians(0.05)  # each turn at a stop
STEP = 1.0
DRIVE = 200  # steps the EKF tracks, from the stop of the located pose
STEPS = DRIVE + 6  # stops of the recording after the first
LOCATE_STOPS = 6  # stops given to the first setloc.locate
CHECK_EVERY = 50  # steps between the guaranteed re-localisations drawn


def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def exp_so3(w):
    theta = np.linalg.norm(w)
    if theta < 1e-12:
        return np.eye(3) + skew(w)
    k = skew(w / theta)
    return np.eye(3) + math.sin(theta) * k + (1.0 - math.cos(theta)) * (k @ k)


def log_so3(R):
    c = max(-1.0, min(1.0, 0.5 * (np.trace(R) - 1.0)))
    theta = math.acos(c)
    v = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    if theta < 1e-9:
        return 0.5 * v
    return theta / (2.0 * math.sin(theta)) * v


def rot_z(a):
    return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0],
                     [0.0, 0.0, 1.0]])


def quat_xyzw_to_matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def directions(R, t, beacons=BEACONS):
    """Azimuth and elevation (radians) of each beacon in the sensor frame, and the points."""
    p = (beacons - t) @ R - MOUNT_T  # rows: R^T (B - t) - t_mount
    az = np.arctan2(p[:, 1], p[:, 0])
    el = np.arctan2(p[:, 2], np.hypot(p[:, 0], p[:, 1]))
    return az, el, p


def simulate(rng):
    """The truth (rotation, position per stop), the turns, the odometry and the readings."""
    turns = np.zeros(STEPS + 1)  # heading change at stop i, before the step to stop i + 1
    for i, angle in ((40, 80.0), (75, 60.0), (110, 100.0), (150, -70.0), (175, 45.0)):
        turns[i] = math.radians(angle)
    R, t = rot_z(math.radians(15.0)), np.array([5.0, -30.0, 0.0])
    truth, odometry, readings = [], [], []
    order = rng.permutation(3)  # measurement m is of beacon order[m]: unknown to the filter
    for i in range(STEPS + 1):
        if i > 0:
            t = t + R @ np.array([STEP, 0.0, 0.0])
            odometry.append(STEP + rng.uniform(-ODOMETRY_BOUND, ODOMETRY_BOUND))
        R = R @ rot_z(turns[i]) if i > 0 else R
        truth.append((R.copy(), t.copy()))
        az, el, _ = directions(R, t)
        az = az + rng.uniform(-ANGLE_BOUND, ANGLE_BOUND, 3) * ARCSEC
        el = el + rng.uniform(-ANGLE_BOUND, ANGLE_BOUND, 3) * ARCSEC
        readings.append((az[order], el[order]))
    gyro = turns + rng.normal(0.0, GYRO_SIGMA, STEPS + 1) * (turns != 0.0)
    return truth, turns, gyro, odometry, readings


def scene_of(readings, odometry, first, count):
    """A setloc scene of `count` stops from stop `first`: the heading may change only at a
    stop, and the odometry is the step straight along the sensor's x axis."""
    stops = []
    for i in range(first, first + count):
        az, el = readings[i]
        stop = {"measurements": [{"azimuth_deg": math.degrees(a), "elevation_deg": math.degrees(e)}
                                 for a, e in zip(az, el)]}
        if i > first:
            stop["odometry"] = odometry[i - 1]
        stops.append(stop)
    return {"beacons": BEACONS.tolist(), "range": [1.0, 200.0],
            "angle_error_arcsec": {"azimuth": ANGLE_BOUND, "elevation": ANGLE_BOUND},
            "odometry_error": ODOMETRY_BOUND,
            "sensor_in_vehicle": {"translation": MOUNT_T.tolist(), "rpy_deg": [0, 0, 0]},
            "tracked": True, "stops": stops}


class ErrorStateEkf:
    """world_T_vehicle (R, t) with P over (dt, dtheta), R = exp([dtheta]x) R_hat."""

    def __init__(self, R, t, P):
        self.R, self.t, self.P = R, t, P

    def predict(self, ds, ds_sigma, turn, turn_sigma):
        """The step straight along the vehicle's x axis, then the turn at the stop it ends at."""
        move = self.R @ np.array([ds, 0.0, 0.0])
        F = np.eye(6)
        F[:3, 3:] = -skew(move)
        G = np.zeros((6, 6))
        G[:3, :3] = self.R  # the step's noise, in the vehicle frame
        self.t = self.t + move
        self.R = self.R @ rot_z(turn)
        G[3:, 3:] = self.R  # the turn's noise, about the vehicle axes
        Q = np.diag([ds_sigma ** 2, 1e-6, 1e-6, 1e-8, 1e-8, turn_sigma ** 2 + 1e-8])
        self.P = F @ self.P @ F.T + G @ Q @ G.T

    def update(self, az_meas, el_meas, sigma):
        az, el, p = directions(self.R, self.t)
        pw = BEACONS - self.t
        H = np.zeros((6, 6))
        for k in range(3):
            px, py, pz = p[k]
            rho2 = px * px + py * py
            rho = math.sqrt(rho2)
            r2 = rho2 + pz * pz
            daz = np.array([-py / rho2, px / rho2, 0.0])
            delv = np.array([-px * pz / (rho * r2), -py * pz / (rho * r2), rho / r2])
            dp = np.hstack([-self.R.T, self.R.T @ skew(pw[k])])  # d p_sensor / d(dt, dtheta)
            H[k] = daz @ dp
            H[3 + k] = delv @ dp
        residual = np.concatenate([np.angle(np.exp(1j * (az_meas - az))), el_meas - el])
        Rz = np.eye(6) * sigma ** 2
        S = H @ self.P @ H.T + Rz
        K = np.linalg.solve(S, H @ self.P).T
        dx = K @ residual
        IKH = np.eye(6) - K @ H
        self.P = IKH @ self.P @ IKH.T + K @ Rz @ K.T
        self.t = self.t + dx[:3]
        self.R = exp_so3(dx[3:]) @ self.R


def error_of(R, t, R_true, t_true):
    """(dt, dtheta) with the truth = (exp([dtheta]x) R, t + dt)."""
    return np.concatenate([t_true - t, log_so3(R_true @ R.T)])


def ellipse(P2, n=3.0):
    vals, vecs = np.linalg.eigh(P2)
    vals = np.maximum(vals, 0.0)
    angle = math.degrees(math.atan2(vecs[1, 1], vecs[0, 1]))
    return n * math.sqrt(vals[1]), n * math.sqrt(vals[0]), angle


def write_svg(path, truth, track, boxes):
    """Top view: beacons, true and EKF paths, 3-sigma ellipses (magnified), guaranteed boxes."""
    pts = np.array([t[:2] for _, t in truth] + [b[:2] for b in BEACONS])
    lo, hi = pts.min(axis=0) - 8.0, pts.max(axis=0) + 8.0
    scale = 760.0 / max(hi - lo)
    w, h = (hi - lo) * scale

    def xy(p):
        return (p[0] - lo[0]) * scale, (hi[1] - p[1]) * scale

    magnify = 20.0
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0f}" height="{h + 40:.0f}" '
           f'font-family="DejaVu Sans, sans-serif" font-size="12">',
           '<rect width="100%" height="100%" fill="white"/>']
    path_true = " ".join("%.1f,%.1f" % xy(t) for _, t in truth)
    out.append(f'<polyline points="{path_true}" fill="none" stroke="#999" stroke-width="3"/>')
    path_ekf = " ".join("%.1f,%.1f" % xy(t) for _, t, _ in track)
    out.append(f'<polyline points="{path_ekf}" fill="none" stroke="#1f5fbf" stroke-width="1.2"/>')
    for i, (_, t, P) in enumerate(track):
        if i % 10 == 0:
            a, b, ang = ellipse(P[:2, :2])
            cx, cy = xy(t)
            out.append(f'<ellipse cx="{cx:.1f}" cy="{cy:.1f}" rx="{a * scale * magnify:.2f}" '
                       f'ry="{b * scale * magnify:.2f}" transform="rotate({-ang:.1f} {cx:.1f} '
                       f'{cy:.1f})" fill="none" stroke="#1f5fbf"/>')
    for box in boxes:
        (x0, x1), (y0, y1) = box[0], box[1]
        cx, cy = xy(((x0 + x1) / 2, (y0 + y1) / 2))
        bw, bh = (x1 - x0) * scale * magnify, (y1 - y0) * scale * magnify
        out.append(f'<rect x="{cx - bw / 2:.1f}" y="{cy - bh / 2:.1f}" width="{bw:.1f}" '
                   f'height="{bh:.1f}" fill="none" stroke="#c0392b" stroke-width="1.5"/>')
    for k, b in enumerate(BEACONS):
        cx, cy = xy(b)
        out.append(f'<path d="M{cx:.1f},{cy - 7:.1f} l6,11 h-12 z" fill="black"/>')
        out.append(f'<text x="{cx + 8:.1f}" y="{cy + 4:.1f}">B{k}</text>')
    out.append(f'<text x="10" y="{h + 16:.0f}">grey: true path; blue: EKF from the setloc pose, '
               f'3-sigma ellipses every 10 m; red: guaranteed position boxes of setloc.locate '
               f'(ellipses and boxes x{magnify:.0f})</text>')
    out.append('</svg>')
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--svg", help="write the picture to this SVG file")
    parser.add_argument("--check", action="store_true",
                        help="exit 1 unless >= 95%% of the steps are within 3 sigma")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    truth, _, gyro, odometry, readings = simulate(rng)

    # 1. The guaranteed pose from the first stops.
    located = setloc.locate(scene_of(readings, odometry, 0, LOCATE_STOPS))
    if located["status"] != "unique":
        print(f"setloc.locate: {located['status']}, no pose to hand off", file=sys.stderr)
        return 1
    pose = located["pose"]
    k0 = pose["stop"]
    ros = pose["ros"]
    R0 = quat_xyzw_to_matrix(ros["orientation_xyzw"])
    P0 = np.array(ros["covariance"]).reshape(6, 6)
    # measurement association[k] is of beacon k
    assoc = pose["association"]
    boxes = [located["stops"][k0]["candidates"][0]["position_box"]]

    # 2. The EKF from that pose: at every step one prediction and one update.
    sigma = ANGLE_BOUND / math.sqrt(3.0) * ARCSEC
    ekf = ErrorStateEkf(R0, np.array(ros["position"]), P0)
    track, within, nees = [], 0, []
    for i in range(k0, k0 + DRIVE + 1):
        if i > k0:
            turn_sigma = GYRO_SIGMA if gyro[i] != 0.0 else 0.0
            ekf.predict(odometry[i - 1], ODOMETRY_BOUND / math.sqrt(3.0), gyro[i], turn_sigma)
            az, el = readings[i]
            ekf.update(az[assoc], el[assoc], sigma)
        e = error_of(ekf.R, ekf.t, *truth[i])
        s = np.sqrt(np.diag(ekf.P))
        within += bool(np.all(np.abs(e) <= 3.0 * s))
        nees.append(float(e @ np.linalg.solve(ekf.P, e)))
        track.append((ekf.R.copy(), ekf.t.copy(), ekf.P.copy()))
        # 3. A guaranteed re-localisation every 50 m, from this stop and the two after it.
        if i % CHECK_EVERY == 0 and i + 3 <= STEPS + 1:
            again = setloc.locate(scene_of(readings, odometry, i, 3))
            for c in again["stops"][-1]["candidates"]:
                boxes.append(c["position_box"])

    steps = len(track)
    share = within / steps
    final = np.linalg.norm(track[-1][1] - truth[k0 + DRIVE][1])
    print(f"setloc.locate: unique at stop {k0}, covariance from {pose['covariance_from']}")
    print(f"EKF over {DRIVE} m: {within} of {steps} steps ({100 * share:.1f}%) with every "
          f"error component within 3 sigma; mean NEES {np.mean(nees):.2f} (6 expected); "
          f"final position error {100 * final:.1f} cm")
    if args.svg:
        write_svg(args.svg, truth[k0:k0 + DRIVE + 1], track, boxes)
    if args.check and share < 0.95:
        print("check failed: fewer than 95% of the steps within 3 sigma", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
