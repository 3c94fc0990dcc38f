"""The Python module against the command: the same JSON content, the same fixes.

Run by ctest (tests/python/CMakeLists.txt) with PYTHONPATH at the built module,
SETLOC_BINARY the command and SETLOC_SOURCE_DIR the repository.
"""

import csv
import io
import itertools
import json
import math
import os
import subprocess
import unittest

import numpy as np

import setloc

SOURCE = os.environ.get("SETLOC_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ.get("SETLOC_BINARY", "setloc")
EXAMPLES = os.path.join(SOURCE, "examples")
BUNDLED_SCENES = ["paper001_scene.json", "paper001_stop0.json"]


def run_cli(*args, stdin=None):
    return subprocess.run([BINARY, *args], input=stdin, capture_output=True, text=True, check=False)


def without_times(result):
    """The result without its timings, which differ from run to run."""
    out = json.loads(json.dumps(result))
    for key in ("paving_ms", "total_ms"):
        out["stats"].pop(key, None)
    return out


def read_scene(name):
    with open(os.path.join(EXAMPLES, name), encoding="utf-8") as f:
        return f.read()


class LocateGivesTheCommandsJson(unittest.TestCase):
    def test_bundled_scenes_match_the_command_field_for_field(self):
        for name in BUNDLED_SCENES:
            with self.subTest(scene=name):
                cli = run_cli("locate", "--json", "--threads", "1", os.path.join(EXAMPLES, name))
                self.assertEqual(cli.returncode, 0, cli.stderr)
                ours = setloc.locate(read_scene(name), threads=1)
                self.assertEqual(without_times(ours), without_times(json.loads(cli.stdout)))

    def test_a_dict_and_json_text_give_the_same_result(self):
        text = read_scene("paper001_scene.json")
        from_text = setloc.locate(text)
        from_dict = setloc.locate(json.loads(text))
        self.assertEqual(without_times(from_text), without_times(from_dict))

    def test_the_unique_pose_carries_the_hand_off_fields(self):
        pose = setloc.locate(read_scene("paper001_scene.json"))["pose"]
        self.assertEqual(pose["covariance_from"], "bound/sqrt(3)")
        cov = np.array(pose["covariance"])
        self.assertEqual(cov.shape, (6, 6))
        np.testing.assert_array_equal(cov, cov.T)
        self.assertGreater(np.linalg.eigvalsh(cov).min(), 0.0)
        ros = pose["ros"]
        self.assertEqual(ros["frame"], "world")
        w, x, y, z = pose["quaternion"]
        self.assertEqual(ros["orientation_xyzw"], [x, y, z, w])
        np.testing.assert_array_equal(np.array(ros["covariance"]).reshape(6, 6), cov)
        self.assertTrue(math.isclose(np.linalg.norm(ros["orientation_xyzw"]), 1.0, rel_tol=1e-12))

    def test_numpy_values_in_a_dict_are_accepted(self):
        scene = json.loads(read_scene("paper001_scene.json"))
        scene["beacons"] = np.array(scene["beacons"])
        self.assertEqual(setloc.locate(scene)["status"], "unique")

    def test_epsilon_and_all_stops_are_passed_on(self):
        text = read_scene("paper001_scene.json")
        result = setloc.locate(text, all_stops=True)
        self.assertEqual(len(result["stops"]), len(json.loads(text)["stops"]))
        with self.assertRaisesRegex(ValueError, "^epsilon: must be a finite number > 0"):
            setloc.locate(text, epsilon=-1.0)


class BadInputRaisesValueErrorWithThePath(unittest.TestCase):
    def scene(self):
        return json.loads(read_scene("paper001_scene.json"))

    def test_a_wrong_type_names_its_json_path(self):
        scene = self.scene()
        scene["stops"][1]["measurements"][2]["azimuth_deg"] = "north"
        with self.assertRaisesRegex(ValueError, r"^stops\[1\]\.measurements\[2\]\.azimuth_deg: "):
            setloc.locate(scene)

    def test_a_non_finite_number_names_its_json_path(self):
        scene = self.scene()
        scene["beacons"][1][2] = float("nan")
        with self.assertRaisesRegex(ValueError, r"^beacons\[1\]\[2\]: "):
            setloc.locate(scene)

    def test_a_missing_key_is_named(self):
        scene = self.scene()
        del scene["stops"]
        with self.assertRaisesRegex(ValueError, "^stops: "):
            setloc.locate(scene)

    def test_the_command_and_the_module_name_the_same_place(self):
        scene = self.scene()
        scene["stops"][0]["odometry"] = 1.0
        cli = run_cli("locate", "-", stdin=json.dumps(scene))
        self.assertEqual(cli.returncode, 2)
        with self.assertRaises(ValueError) as caught:
            setloc.locate(scene)
        self.assertIn(str(caught.exception), cli.stderr)

    def test_malformed_json_text_gives_line_and_column(self):
        with self.assertRaisesRegex(ValueError, "^line 1, column"):
            setloc.locate('{"beacons": [1, 2,')

    def test_something_not_json_is_named(self):
        scene = self.scene()
        scene["range"] = object()
        with self.assertRaisesRegex(ValueError, "^range: expected a JSON value"):
            setloc.locate(scene)

    def test_an_object_whose_tolist_returns_itself_raises_instead_of_crashing(self):
        class Endless:
            def tolist(self):
                return self

        scene = self.scene()
        scene["beacons"] = Endless()
        with self.assertRaisesRegex(ValueError, r"^beacons: nesting deeper than 64 levels"):
            setloc.locate(scene)

    def test_an_integer_beyond_a_double_names_its_json_path(self):
        scene = self.scene()
        scene["stops"][0]["measurements"][1]["azimuth_deg"] = 10**400
        with self.assertRaisesRegex(
                ValueError,
                r"^stops\[0\]\.measurements\[1\]\.azimuth_deg: integer out of the range of a "
                r"double$"):
            setloc.locate(scene)
        scene = self.scene()
        scene["beacons"][0][0] = -(10**400)
        with self.assertRaisesRegex(ValueError, r"^beacons\[0\]\[0\]: integer out of the range"):
            setloc.locate(scene)

    def test_a_large_integer_within_a_double_is_a_number(self):
        scene = self.scene()
        scene["stops"][0]["measurements"][1]["azimuth_deg"] = [2**70]
        with self.assertRaisesRegex(ValueError, r"^stops\[0\]\.measurements\[1\]\.azimuth_deg: "
                                    r"expected a number, got an array"):
            setloc.locate(scene)

    def test_text_that_is_not_utf8_is_named(self):
        scene = self.scene()
        scene["\ud800"] = 1
        with self.assertRaisesRegex(ValueError, "^scene: a key is not valid UTF-8 text$"):
            setloc.locate(scene)
        scene = self.scene()
        scene["stops"][1]["\udfff"] = 1
        with self.assertRaisesRegex(ValueError, r"^stops\[1\]: a key is not valid UTF-8 text$"):
            setloc.locate(scene)
        scene = self.scene()
        scene["stops"][0]["measurements"][1]["azimuth_deg"] = "\ud800"
        with self.assertRaisesRegex(
                ValueError,
                r"^stops\[0\]\.measurements\[1\]\.azimuth_deg: the string is not valid UTF-8 text$"):
            setloc.locate(scene)
        with self.assertRaisesRegex(ValueError, "^scene: the JSON text is not valid UTF-8 text$"):
            setloc.locate('{"beacons": "\ud800"}')


class TriangulateIsTheCommandVectorised(unittest.TestCase):
    BEACONS = [0.0, 0.0, 30.0, 0.0, 15.0, 20.0]

    def cli_rows(self, method):
        cli = run_cli("triangulate", "--beacons", ",".join(map(str, self.BEACONS)), "--method",
                      method, os.path.join(EXAMPLES, "triangulate.csv"))
        self.assertEqual(cli.returncode, 0, cli.stderr)
        return list(csv.DictReader(io.StringIO(cli.stdout)))

    def bearings(self):
        with open(os.path.join(EXAMPLES, "triangulate.csv"), encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
        return np.array([[float(r[k]) for k in ("lambda1", "lambda2", "lambda3")] for r in rows])

    def test_shape_dtype_and_values_match_the_command(self):
        for method in ("ggt", "total"):
            with self.subTest(method=method):
                out = setloc.triangulate(self.BEACONS, self.bearings(), method=method)
                self.assertEqual(out.dtype, np.float64)
                self.assertEqual(out.shape, (len(self.bearings()), 4))
                for row, ref in zip(out, self.cli_rows(method)):
                    if ref["status"] == "ok":
                        self.assertEqual(row[3], setloc.STATUS_OK)
                        for k, name in enumerate(("x", "y", "theta")):
                            self.assertTrue(math.isclose(row[k], float(ref[name]), rel_tol=1e-12,
                                                         abs_tol=1e-12), (row, ref))
                    else:
                        self.assertNotEqual(row[3], setloc.STATUS_OK)

    def test_a_fix_recovers_the_pose_it_was_made_from(self):
        beacons = np.array(self.BEACONS).reshape(3, 2)
        rng = np.random.default_rng(17)
        n = 1000
        truth = np.column_stack([rng.uniform(2, 28, n), rng.uniform(-20, -2, n),
                                 rng.uniform(-180, 180, n)])
        bearings = np.degrees(np.arctan2(beacons[None, :, 1] - truth[:, None, 1],
                                         beacons[None, :, 0] - truth[:, None, 0])) - truth[:, 2:3]
        out = setloc.triangulate(beacons, bearings)
        self.assertTrue((out[:, 3] == setloc.STATUS_OK).all())
        np.testing.assert_allclose(out[:, :2], truth[:, :2], atol=1e-8)
        dtheta = (out[:, 2] - truth[:, 2] + 180.0) % 360.0 - 180.0
        np.testing.assert_allclose(dtheta, 0.0, atol=1e-8)

    def test_singular_and_invalid_rows_are_marked_not_dropped(self):
        # Three equal bearings have no fix; NaN and infinity are invalid.
        bearings = np.array([[0.0, 0.0, 0.0], [np.nan, 10.0, 20.0], [np.inf, 1.0, 2.0]])
        out = setloc.triangulate(self.BEACONS, bearings)
        self.assertEqual(out.shape, (3, 4))
        self.assertEqual(out[1, 3], setloc.STATUS_INVALID)
        self.assertEqual(out[2, 3], setloc.STATUS_INVALID)
        self.assertTrue(np.isnan(out[1:, :3]).all())
        self.assertNotEqual(out[0, 3], setloc.STATUS_OK)

    def test_an_empty_array_gives_an_empty_result(self):
        self.assertEqual(setloc.triangulate(self.BEACONS, np.zeros((0, 3))).shape, (0, 4))

    def test_bearings_no_pose_gives_are_ok_or_invalid_as_in_the_command(self):
        # The command: "from the fix, beacon 3 is at 280 deg, not 100 deg".
        bearings = np.array([[0.0, 200.0, 100.0], [300.0, 200.0, 100.0], [0.0, 200.0, 280.0]])
        beacons = ",".join(map(str, self.BEACONS))
        cli = run_cli("triangulate", "--beacons", beacons,
                      stdin="lambda1,lambda2,lambda3\n0,200,100\n")
        self.assertIn("line 2: warning: no pose sees the beacons at these bearings", cli.stderr)
        for method in ("ggt", "total"):
            with self.subTest(method=method):
                out = setloc.triangulate(self.BEACONS, bearings, method=method)
                self.assertTrue((out[:, 3] == setloc.STATUS_OK).all())
                self.assertTrue(np.isfinite(out[:, :3]).all())
                out = setloc.triangulate(self.BEACONS, bearings, method=method,
                                         inconsistent="invalid")
                self.assertEqual(out[0, 3], setloc.STATUS_INVALID)
                self.assertEqual(out[1, 3], setloc.STATUS_INVALID)
                self.assertTrue(np.isnan(out[:2, :3]).all())
                self.assertEqual(out[2, 3], setloc.STATUS_OK)
        with self.assertRaises(ValueError):
            setloc.triangulate(self.BEACONS, bearings, inconsistent="maybe")
        self.assertIn("no pose gives", setloc.triangulate.__doc__)

    def test_random_bearings_get_the_commands_statuses(self):
        rng = np.random.default_rng(5)
        bearings = rng.uniform(-360.0, 720.0, size=(2000, 3))
        bearings[:50] = np.round(bearings[:50])
        text = "lambda1,lambda2,lambda3\n" + "".join(
            ",".join(repr(float(v)) for v in row) + "\n" for row in bearings)
        names = {"ok": setloc.STATUS_OK, "singular": setloc.STATUS_SINGULAR,
                 "invalid": setloc.STATUS_INVALID}
        for method, inconsistent in itertools.product(("ggt", "total"), ("ok", "invalid")):
            with self.subTest(method=method, inconsistent=inconsistent):
                cli = run_cli("triangulate", "--beacons", ",".join(map(str, self.BEACONS)),
                              "--method", method, "--inconsistent", inconsistent, stdin=text)
                self.assertEqual(cli.returncode, 0, cli.stderr)
                ref = list(csv.DictReader(io.StringIO(cli.stdout)))
                out = setloc.triangulate(self.BEACONS, bearings, method=method,
                                         inconsistent=inconsistent)
                statuses = [names[r["status"]] for r in ref]
                if inconsistent == "invalid":
                    self.assertIn(setloc.STATUS_INVALID, statuses)
                else:
                    self.assertNotIn(setloc.STATUS_INVALID, statuses)
                np.testing.assert_array_equal(out[:, 3], statuses)
                ok = out[:, 3] == setloc.STATUS_OK
                np.testing.assert_array_equal(
                    out[ok, :3], [[float(r["x"]), float(r["y"]), float(r["theta"])]
                                  for r in ref if r["status"] == "ok"])

    def test_beacons_the_command_rejects_raise_value_error_with_its_reason(self):
        nan, inf = float("nan"), float("inf")
        cases = [
            ([0.0, 0.0, 30.0, 0.0, nan, 20.0], "beacon 3 .* not finite"),
            ([0.0, 0.0, inf, 0.0, 15.0, 20.0], "beacon 2 .* not finite"),
            ([0.0, 0.0, 0.0, 0.0, 15.0, 20.0], "beacons 1 and 2 coincide"),
            ([0.0, 0.0, 1e200, 0.0, 0.0, 1e200], "the largest distance between two beacons is"),
            ([0.0, 0.0, 1e-13, 0.0, 0.0, 1.0], "beacons 1 and 2 are 1e-13 apart, .*nearly coincide"),
        ]
        for beacons, reason in cases:
            with self.subTest(beacons=beacons):
                with self.assertRaisesRegex(ValueError, "^beacons: " + reason):
                    setloc.triangulate(beacons, np.zeros((1, 3)))
        # The same reason as the command's (finite beacons: the command rejects NaN earlier).
        for beacons in ([0, 0, 0, 0, 15, 20], [0, 0, 1e200, 0, 0, 1e200], [0, 0, 1e-13, 0, 0, 1]):
            with self.subTest(beacons=beacons):
                cli = run_cli("triangulate", "--beacons", ",".join(map(str, beacons)),
                              stdin="lambda1,lambda2,lambda3\n1,2,3\n")
                self.assertEqual(cli.returncode, 2)
                with self.assertRaises(ValueError) as caught:
                    setloc.triangulate(beacons, np.zeros((1, 3)))
                reason = str(caught.exception)[len("beacons: "):]
                self.assertIn("--beacons: " + reason, cli.stderr)

    def test_beacons_are_six_numbers_or_three_rows_of_x_y(self):
        flat = setloc.triangulate(self.BEACONS, [[10.0, 100.0, 200.0]])
        rows = setloc.triangulate(np.array(self.BEACONS).reshape(3, 2), [[10.0, 100.0, 200.0]])
        np.testing.assert_array_equal(flat, rows)
        for bad in (np.array(self.BEACONS).reshape(3, 2).T, np.array(self.BEACONS).reshape(1, 6),
                    np.array(self.BEACONS).reshape(6, 1), "abc"):
            with self.subTest(beacons=bad):
                with self.assertRaisesRegex(
                        ValueError, r"^beacons: expected 6 numbers .* or a 3x2 array \(3 rows of x, "
                        r"y\), got"):
                    setloc.triangulate(bad, [[10.0, 100.0, 200.0]])
        with self.assertRaisesRegex(ValueError, r"got shape \(2, 3\)"):
            setloc.triangulate([[0.0, 30.0, 15.0], [0.0, 0.0, 20.0]], [[10.0, 100.0, 200.0]])

    def test_wrong_shapes_and_methods_raise_value_error(self):
        with self.assertRaisesRegex(ValueError, "^bearings: "):
            setloc.triangulate(self.BEACONS, np.zeros((4, 2)))
        with self.assertRaisesRegex(ValueError, "^beacons: "):
            setloc.triangulate([0.0, 1.0], np.zeros((4, 3)))
        with self.assertRaisesRegex(ValueError, "^method: "):
            setloc.triangulate(self.BEACONS, np.zeros((4, 3)), method="best")



class LocateOptionsAndInterrupts(unittest.TestCase):
    SCENE = read_scene("paper001_scene.json")

    @staticmethod
    def long_scene():
        """A scene whose paving at epsilon 2e-4 takes minutes: 3600-arcsecond bounds, range to 10 km."""
        scene = json.loads(read_scene("paper001_stop0.json"))
        scene["angle_error_arcsec"] = {"azimuth": 3600, "elevation": 3600}
        scene["range"] = [0.001, 10000]
        return scene

    def test_ctrl_c_stops_a_long_run_and_raises_keyboard_interrupt(self):
        # Before, the call ran to its end (up to the deadline) and only then raised.
        import signal
        import threading
        import time
        timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        start = time.monotonic()
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            setloc.locate(self.long_scene(), epsilon=2e-4, max_boxes=10**9,
                          deadline_seconds=60, threads=1)
        timer.join()
        self.assertLess(time.monotonic() - start, 30)  # the deadline was 60 s
        # The module is usable after it.
        self.assertEqual(setloc.locate(self.SCENE)["status"], "unique")

    def test_progress_is_reported_on_the_calling_thread_and_what_it_raises_stops_the_run(self):
        import threading
        seen = []
        site = json.loads(read_scene("site8_scene.json"))
        n = len(site["beacons"])
        plain = setloc.locate(site, all_stops=True)

        def note(stop, stops, done, total):
            seen.append((threading.get_ident(), stop, stops, done, total))

        r = setloc.locate(site, all_stops=True, progress=note)
        self.assertEqual(r["status"], plain["status"])
        self.assertEqual(r["stats"]["boxes_evaluated"], plain["stats"]["boxes_evaluated"])
        self.assertGreaterEqual(len(seen), 1)  # once at the end at least
        for ident, stop, stops, done, total in seen:
            self.assertEqual(ident, threading.get_ident())
            self.assertEqual(stops, len(site["stops"]))
            self.assertTrue(0 <= stop < stops)
            self.assertEqual(total, n * (n - 1) * (n - 2) // 6)
            self.assertTrue(0 <= done < total)
        # Three beacons: stops only, each report at most once a poll, the last one at the end.
        seen.clear()
        setloc.locate(self.SCENE, progress=note)
        self.assertGreaterEqual(len(seen), 1)
        self.assertTrue(all(s[3:] == (0, 0) for s in seen), seen)
        self.assertTrue(all(0 <= s[1] < s[2] for s in seen), seen)

        class Stop(Exception):
            pass

        def refuse(*args):
            raise Stop("enough")

        import time
        start = time.monotonic()
        with self.assertRaises(Stop):
            setloc.locate(self.long_scene(), epsilon=2e-4, max_boxes=10**9,
                          deadline_seconds=60, threads=1, progress=refuse)
        self.assertLess(time.monotonic() - start, 30)  # stopped, not run to its 60 s deadline
        with self.assertRaisesRegex(TypeError, r"^progress: expected a callable or None, got int"):
            setloc.locate(self.SCENE, progress=3)
        self.assertEqual(setloc.locate(self.SCENE)["status"], "unique")

    def test_options_of_the_wrong_type_or_range_name_themselves(self):
        for kwargs, error, pattern in [
                ({"max_boxes": -1}, ValueError, r"^max_boxes: must be a whole number from 1 to "),
                ({"max_boxes": 0}, ValueError, r"^max_boxes: "),
                ({"threads": 2**40}, ValueError, r"^threads: must be a whole number from 0 to 1024"),
                ({"threads": 2**70}, ValueError, r"^threads: "),
                ({"max_boxes": 1e6}, TypeError, r"^max_boxes: expected a whole number, got a Python float"),
                ({"threads": True}, TypeError, r"^threads: expected a whole number, got a Python bool"),
                ({"epsilon": "0.1"}, TypeError, r"^epsilon: expected a number, got a Python str"),
                ({"deadline_seconds": None}, TypeError, r"^deadline_seconds: "),
                ({"epsilon": 0.0}, ValueError, r"epsilon"),
                ({"method": "fastest"}, ValueError, r"^method: expected contract, bisect or hc4")]:
            with self.subTest(**{k: repr(v) for k, v in kwargs.items()}):
                with self.assertRaisesRegex(error, pattern):
                    setloc.locate(self.SCENE, **kwargs)

    def test_every_method_of_the_command_is_taken_with_its_result(self):
        # hc4 was the command's only --method the module refused.
        for method in ("contract", "bisect", "hc4"):
            with self.subTest(method=method):
                cli = run_cli("locate", "--json", "--threads", "1", "--method", method,
                              os.path.join(EXAMPLES, "paper001_scene.json"))
                self.assertEqual(cli.returncode, 0, cli.stderr)
                self.assertEqual(without_times(setloc.locate(self.SCENE, method=method.upper(), threads=1)),
                                 without_times(json.loads(cli.stdout)))

    def test_numpy_scalars_and_names_in_any_case_are_taken(self):
        reference = without_times(setloc.locate(self.SCENE, method="bisect"))
        result = setloc.locate(self.SCENE, method="Bisect", max_boxes=np.int64(10**6),
                               epsilon=np.float64(0.1), threads=np.int32(1))
        self.assertEqual(without_times(result), reference)
        fixes = setloc.triangulate([0, 0, 30, 0, 15, 20], [[198.66, 330.91, 37.995]],
                                   method="GGT", inconsistent="Invalid")
        self.assertEqual(fixes[0][3], setloc.STATUS_OK)

    def test_bearings_that_are_not_numbers_are_refused(self):
        beacons = [0, 0, 30, 0, 15, 20]
        for bad in ([[True, False, True]], np.array([[1 + 2j, 3, 4]]), [["1", "2", "3"]]):
            with self.subTest(bearings=repr(bad)):
                with self.assertRaisesRegex(ValueError, r"^bearings: expected numbers, got "):
                    setloc.triangulate(beacons, bad)
        with self.assertRaisesRegex(ValueError, r"^beacons: expected numbers"):
            setloc.triangulate([True] * 6, [[10.0, 100.0, 200.0]])
        # None is a missing value, as an empty field in the command's CSV: an invalid row.
        self.assertEqual(setloc.triangulate(beacons, [[10.0, 100.0, None]])[0][3],
                         setloc.STATUS_INVALID)


class TriangulateTakesRealNumbersOnly(unittest.TestCase):
    """A bool, a string or a complex number anywhere is refused, naming the argument.

    Before, only homogeneous bool, str and complex arrays were: a list's True was read as 1 and
    strings were cast to numbers.
    """
    BEACONS = [0, 0, 30, 0, 15, 20]
    GOOD = [[198.66, 330.91, 37.995]]

    def test_a_bool_among_numbers_is_refused(self):
        for bad in ([[True, 330.91, 37.995]], np.array([[True, 330.91, 37.995]], dtype=object),
                    [[np.bool_(True), 330.91, 37.995]]):
            with self.subTest(bearings=repr(bad)):
                with self.assertRaisesRegex(ValueError, r"^bearings: expected numbers, got a "
                                            r"(bool|bool_) \(True\) at \[0, 0\]: booleans are "
                                            r"not numbers here$"):
                    setloc.triangulate(self.BEACONS, bad)
        # numpy reads these as floats (True as 1.0): a bool array or a bool among float rows.
        for bad in ([np.array([True, False, True]), [1.0, 2.0, 3.0]],
                    ([1.0, 2.0, 3.0], (4.0, 5.0, False))):
            with self.subTest(bearings=repr(bad)):
                with self.assertRaisesRegex(ValueError, r"^bearings: expected numbers, got a "
                                            r"(bool|bool_) \((True|False)\) at \[[01], [02]\]"):
                    setloc.triangulate(self.BEACONS, bad)
        with self.assertRaisesRegex(ValueError, r"^beacons: expected numbers, got a bool \(True\) "
                                    r"at \[0\]"):
            setloc.triangulate([True, 0, 30, 0, 15, 20], self.GOOD)
        with self.assertRaisesRegex(ValueError, r"^beacons: .* at \[2, 1\]"):
            setloc.triangulate([[0, 0], [30, 0], [15, False]], self.GOOD)

    def test_text_is_refused(self):
        for bad in (np.array([["198.66", 330.91, 37.995]], dtype=object), [["198.66", 330.91, 37.995]],
                    [[b"198.66", 330.91, 37.995]], np.array(self.GOOD).astype(str)):
            with self.subTest(bearings=repr(bad)):
                with self.assertRaisesRegex(ValueError, r"^bearings: expected numbers, got "):
                    setloc.triangulate(self.BEACONS, bad)
        for bad in (["0", 0, 30, 0, 15, 20], [str(v) for v in self.BEACONS],
                    np.array(self.BEACONS).astype(str), [str(v).encode() for v in self.BEACONS],
                    np.array(self.BEACONS).astype(bytes)):
            with self.subTest(beacons=repr(bad)):
                with self.assertRaisesRegex(ValueError, r"^beacons: expected "):
                    setloc.triangulate(bad, self.GOOD)

    def test_a_complex_number_is_named_as_not_a_real_number(self):
        # Before: "cannot be copied as a C-contiguous float64 array (1 rows)", as if memory.
        bad = np.array([[198.66 + 5j, 330.91, 37.995]], dtype=object)
        with self.assertRaisesRegex(ValueError, r"^bearings: expected numbers, got a complex "
                                    r"\(\(198.66\+5j\)\) at \[0, 0\]: not a real number$"):
            setloc.triangulate(self.BEACONS, bad)
        with self.assertRaisesRegex(ValueError, r"^beacons: .*not a real number"):
            setloc.triangulate([0, 0, 30, 1j, 15, 20], self.GOOD)

    def test_an_integer_beyond_a_double_is_named(self):
        with self.assertRaisesRegex(ValueError, r"^bearings: .* at \[0, 1\]: integer out of the "
                                    r"range of a double$"):
            setloc.triangulate(self.BEACONS, [[1, 10**400, 2]])

    def test_ragged_beacons_and_bearings_name_the_argument(self):
        with self.assertRaisesRegex(ValueError, r"^beacons: rows of different lengths"):
            setloc.triangulate([[0, 0], [30, 0], [15]], self.GOOD)
        with self.assertRaisesRegex(ValueError, r"^bearings: rows of different lengths"):
            setloc.triangulate(self.BEACONS, [[1.0, 2.0, 3.0], [1.0, 2.0]])

    def test_a_masked_array_is_refused_not_read_without_its_mask(self):
        masked = np.ma.array(self.GOOD, mask=[[1, 0, 0]])
        with self.assertRaisesRegex(TypeError, r"^bearings: a masked array is not taken"):
            setloc.triangulate(self.BEACONS, masked)
        with self.assertRaisesRegex(TypeError, r"^beacons: a masked array is not taken"):
            setloc.triangulate(np.ma.array(self.BEACONS), self.GOOD)
        # In a list, its mask was lost too; numpy.ma.masked itself was "rows of different lengths".
        with self.assertRaisesRegex(TypeError, r"^bearings: a masked array in a list is not taken"):
            setloc.triangulate(self.BEACONS, [masked[0]])
        with self.assertRaisesRegex(TypeError, r"^bearings: a masked value at \[0, 0\] is not taken"):
            setloc.triangulate(self.BEACONS, np.array([[np.ma.masked, 1.0, 2.0]], dtype=object))
        # What the message suggests: the masked value as missing, an invalid row.
        self.assertEqual(setloc.triangulate(self.BEACONS, masked.filled(np.nan))[0][3],
                         setloc.STATUS_INVALID)

    def test_numbers_of_any_real_type_give_the_same_fixes(self):
        import fractions
        reference = setloc.triangulate(np.array(self.BEACONS, dtype=float), np.array(self.GOOD))
        self.assertEqual(reference[0][3], setloc.STATUS_OK)
        row = self.GOOD[0]
        for beacons, bearings in [
                ([np.int64(v) for v in self.BEACONS], [[np.float64(v) for v in row]]),
                (tuple(self.BEACONS), (tuple(row),)),
                (np.array(self.BEACONS, dtype=object), np.array(self.GOOD, dtype=object)),
                ([fractions.Fraction(v) for v in self.BEACONS], [list(row)]),
                (np.array(self.BEACONS, dtype=np.int32), [[np.longdouble(v) for v in row]])]:
            with self.subTest(beacons=repr(beacons), bearings=repr(bearings)):
                np.testing.assert_array_equal(setloc.triangulate(beacons, bearings), reference)


class LocateOptionsAreCheckedByName(unittest.TestCase):
    SCENE = read_scene("paper001_scene.json")

    def test_numbers_beyond_a_double_raise_value_error_naming_the_option(self):
        # Before: RuntimeError "Unable to cast Python instance".
        for name in ("epsilon", "deadline_seconds"):
            with self.subTest(option=name):
                with self.assertRaisesRegex(ValueError, "^" + name + ": out of the range of a double$"):
                    setloc.locate(self.SCENE, **{name: 10**400})

    def test_a_bool_is_no_number_option(self):
        # numpy's bool was taken as 1.0 where Python's is refused.
        for bad in (True, np.bool_(True)):
            with self.subTest(epsilon=repr(bad)):
                with self.assertRaisesRegex(TypeError, r"^epsilon: expected a number, got a Python "):
                    setloc.locate(self.SCENE, epsilon=bad)
            for name in ("threads", "max_boxes"):
                with self.subTest(option=name, value=repr(bad)):
                    with self.assertRaisesRegex(TypeError, "^" + name + ": expected a whole number"):
                        setloc.locate(self.SCENE, **{name: bad})

    def test_all_stops_takes_a_bool_only(self):
        # Before: None was taken as False, 0.5 and 2 as True.
        for bad in (None, 0.5, 2, 0, "yes"):
            with self.subTest(all_stops=repr(bad)):
                with self.assertRaisesRegex(TypeError, r"^all_stops: expected a bool, got a Python "):
                    setloc.locate(self.SCENE, all_stops=bad)
        n = len(json.loads(self.SCENE)["stops"])
        self.assertEqual(len(setloc.locate(self.SCENE, all_stops=np.bool_(True))["stops"]), n)
        self.assertEqual(without_times(setloc.locate(self.SCENE, all_stops=False)),
                         without_times(setloc.locate(self.SCENE)))

    def test_range_errors_start_with_the_option_not_options(self):
        for kwargs, pattern in [({"epsilon": -1.0}, r"^epsilon: must be a finite number > 0$"),
                                ({"epsilon": float("inf")}, r"^epsilon: "),
                                ({"deadline_seconds": 0}, r"^deadline_seconds: must be > 0$"),
                                ({"deadline_seconds": float("nan")}, r"^deadline_seconds: ")]:
            with self.subTest(**{k: repr(v) for k, v in kwargs.items()}):
                with self.assertRaisesRegex(ValueError, pattern):
                    setloc.locate(self.SCENE, **kwargs)

    def test_names_that_are_not_str_raise_type_error_naming_the_option(self):
        for kwargs in ({"method": None}, {"prediction": 1}):
            name = next(iter(kwargs))
            with self.subTest(option=name):
                with self.assertRaisesRegex(TypeError, "^" + name + ": expected a str"):
                    setloc.locate(self.SCENE, **kwargs)
        with self.assertRaisesRegex(TypeError, "^inconsistent: expected a str"):
            setloc.triangulate([0, 0, 30, 0, 15, 20], [[1.0, 2.0, 3.0]], inconsistent=True)

    def test_prediction_is_the_commands_option(self):
        results = {}
        for prediction in ("boxes", "hull"):
            with self.subTest(prediction=prediction):
                cli = run_cli("locate", "--json", "--threads", "1", "--all-stops", "--prediction",
                              prediction, os.path.join(EXAMPLES, "paper001_scene.json"))
                self.assertEqual(cli.returncode, 0, cli.stderr)
                ours = setloc.locate(self.SCENE, prediction=prediction.upper(), all_stops=True,
                                     threads=1)
                self.assertEqual(without_times(ours), without_times(json.loads(cli.stdout)))
                results[prediction] = without_times(ours)
        # The hull predicts more (66 bisections here, 65 with boxes): the option is passed on.
        self.assertNotEqual(results["boxes"], results["hull"])
        # The default is the command's: boxes.
        self.assertEqual(without_times(setloc.locate(self.SCENE, threads=1)),
                         without_times(setloc.locate(self.SCENE, prediction="boxes", threads=1)))
        with self.assertRaisesRegex(ValueError, r"^prediction: expected boxes or hull, got 'hulls'$"):
            setloc.locate(self.SCENE, prediction="hulls")
        self.assertIn("prediction", setloc.locate.__doc__)


if __name__ == "__main__":
    unittest.main()
