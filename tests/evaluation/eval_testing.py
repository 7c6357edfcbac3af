"""Shared helpers for the evaluation tests: a synthetic flapping-wing flight,
TUM/GPS writers and a runner for scripts/evaluate_ate.py. Fixed seeds."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

SOURCE_DIR = os.environ.get(
    "FWSLAM_SOURCE_DIR",
    os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
SCRIPTS_DIR = os.path.join(SOURCE_DIR, "scripts")
EVALUATE_ATE = os.path.join(SCRIPTS_DIR, "evaluate_ate.py")
BIN_DIR = os.environ.get("FWSLAM_BIN_DIR", os.path.join(SOURCE_DIR, "build", "bin"))
GEODETIC_TOOL = os.path.join(BIN_DIR, "fw_geodetic")
PYTHON = "/usr/bin/python3"
# Zurich, roughly: any mid-latitude origin exercises the ellipsoid.
ORIGIN = (47.3769, 8.5417, 408.0)

sys.path.insert(0, SCRIPTS_DIR)


def flight(seconds=20.0, rate_hz=30.0, speed_mps=4.0, turn_rate_dps=9.0, flap_hz=6.0,
           flap_amplitude_m=0.05, start_s=100.0):
    """A level turn with a flapping bob: t (N,), p (N, 3) ENU metres, q (N, 4)
    x y z w with the body heading along the velocity and pitching with the flap."""
    t = start_s + np.arange(int(round(seconds * rate_hz))) / rate_hz
    tau = t - start_s
    yaw = np.radians(turn_rate_dps) * tau
    radius = speed_mps / np.radians(turn_rate_dps)
    p = np.stack([radius * np.sin(yaw), radius * (1.0 - np.cos(yaw)),
                  20.0 + flap_amplitude_m * np.sin(2 * np.pi * flap_hz * tau)], axis=1)
    pitch = 0.1 * np.sin(2 * np.pi * flap_hz * tau)
    q = np.stack([-np.sin(pitch / 2) * np.sin(yaw / 2), np.sin(pitch / 2) * np.cos(yaw / 2),
                  np.cos(pitch / 2) * np.sin(yaw / 2), np.cos(pitch / 2) * np.cos(yaw / 2)], axis=1)
    return t, p, q


def rotation(axis, angle_rad):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle_rad) * k + (1 - np.cos(angle_rad)) * k @ k


def matrix_to_quaternion(r):
    """3x3 rotation -> x y z w (for rotations well away from 180 degrees)."""
    w = np.sqrt(max(1.0 + np.trace(r), 0.0)) / 2.0
    return np.array([(r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w),
                     (r[1, 0] - r[0, 1]) / (4 * w), w])


def quaternion_multiply(a, b):
    """Row-wise Hamilton product of x y z w quaternions."""
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def transform_poses(p, q, scale, r, translation):
    """Applies x -> s R x + t to positions and R to orientations."""
    qr = np.broadcast_to(matrix_to_quaternion(r), q.shape)
    return scale * p @ r.T + translation, quaternion_multiply(qr, q)


def write_tum(path, t, p, q):
    with open(path, "w", encoding="utf-8") as f:
        f.write("# timestamp tx ty tz qx qy qz qw\n")
        for ti, pi, qi in zip(t, p, q):
            f.write(f"{ti:.9f} " + " ".join(f"{v:.9f}" for v in pi) + " "
                    + " ".join(f"{v:.12f}" for v in qi) + "\n")


def write_gps(path, t, p, origin=ORIGIN, nanoseconds=False):
    """ENU -> geodetic CSV 'timestamp,latitude,longitude,altitude' via fw_geodetic."""
    enu = path + ".enu.txt"
    with open(enu, "w", encoding="utf-8") as f:
        for ti, pi in zip(t, p):
            f.write(f"{ti:.9f} {pi[0]:.9f} {pi[1]:.9f} {pi[2]:.9f}\n")
    command = [GEODETIC_TOOL, "to-geodetic", enu, "--origin", ",".join(map(str, origin)),
               "--out", path] + (["--ns"] if nanoseconds else [])
    subprocess.run(command, check=True, capture_output=True)
    os.remove(enu)


def read_gps_rows(path):
    """The CSV written by write_gps, as (header, rows of strings)."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    return lines[0].split(","), [line.split(",") for line in lines[1:]]


class EvalTestCase(unittest.TestCase):
    """A temporary folder per test and a runner for evaluate_ate.py."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def run_script(self, *args, tool=True, script=EVALUATE_ATE, env=None):
        """Runs the script; tool=True passes --geodetic-tool; env replaces the
        environment's FWSLAM_* variables (None: inherit)."""
        command = [PYTHON, script] + list(args)
        if tool:
            command += ["--geodetic-tool", GEODETIC_TOOL]
        environment = dict(os.environ)
        if env is not None:
            environment = {k: v for k, v in environment.items() if not k.startswith("FWSLAM_")}
            environment.update(env)
        return subprocess.run(command, capture_output=True, text=True, check=False,
                              env=environment)

    def evaluate(self, *args):
        """Runs the script with --json; asserts success; returns the JSON."""
        out = self.path("result.json")
        result = self.run_script(*args, "--json", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out, encoding="utf-8") as f:
            return json.load(f)

    def assert_input_error(self, expected_message, *args, **kwargs):
        """The script fails with status 2 and exactly this one line on stderr."""
        result = self.run_script(*args, **kwargs)
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertEqual(result.stderr, f"evaluate_ate.py: {expected_message}\n")
        self.assertEqual(result.stdout, "")
