"""scripts/evaluate_ate.py end to end against TUM ground truth."""

import json
import unittest

import numpy as np

from eval_testing import (EvalTestCase, flight, quaternion_multiply, rotation, transform_poses,
                          write_tum)


class EvaluateAteGroundTruthTest(EvalTestCase):
    def setUp(self):
        super().setUp()
        self.t, self.p, self.q = flight()
        write_tum(self.path("gt.txt"), self.t, self.p, self.q)
        self.r = rotation([1.0, 2.0, -0.5], 0.8)
        self.shift = np.array([3.0, -1.0, 0.5])

    def write_estimate(self, scale, p=None, t=None, q=None, name="est.txt"):
        """The ground truth moved by x -> scale R x + shift (monocular frame)."""
        p = self.p if p is None else p
        q = self.q if q is None else q
        est_p, est_q = transform_poses(p, q, scale, self.r, self.shift)
        write_tum(self.path(name), self.t if t is None else t, est_p, est_q)
        return self.path(name)

    def test_known_sim3_gives_zero_ate_and_the_scale(self):
        est = self.write_estimate(scale=0.25)
        r = self.evaluate("--est", est, "--gt", self.path("gt.txt"), "--rpe", "10f")
        self.assertLess(r["ate_m"]["max"], 1e-6)
        self.assertAlmostEqual(r["scale"], 4.0, delta=1e-6)
        self.assertEqual(r["pairs"], len(self.t))
        self.assertEqual(r["alignment"], "sim3")
        self.assertAlmostEqual(r["coverage"], 1.0, delta=1e-9)
        self.assertLess(np.abs(np.array(r["transform"]["rotation"]) - self.r.T).max(), 1e-7)
        self.assertEqual(r["rpe"]["mode"], "relative_pose")
        self.assertLess(r["rpe"]["trans_m"]["max"], 1e-6)
        self.assertLess(r["rpe"]["rot_deg"]["max"], 1e-5)

    def test_se3_does_not_fit_a_scaled_estimate(self):
        est = self.write_estimate(scale=0.25)
        r = self.evaluate("--est", est, "--gt", self.path("gt.txt"), "--align", "se3")
        self.assertEqual(r["scale"], 1.0)
        spread = np.sqrt(np.mean(np.sum((self.p - self.p.mean(axis=0)) ** 2, axis=1)))
        self.assertAlmostEqual(r["ate_m"]["rmse"], 0.75 * spread, delta=1e-6 * spread)

    def test_se3_and_none_on_rigid_and_identical_estimates(self):
        est = self.write_estimate(scale=1.0)
        self.assertLess(self.evaluate("--est", est, "--gt", self.path("gt.txt"),
                                      "--align", "se3")["ate_m"]["max"], 1e-6)
        none = self.evaluate("--est", self.path("gt.txt"), "--gt", self.path("gt.txt"),
                             "--align", "none")
        self.assertLess(none["ate_m"]["max"], 1e-8)

    def test_noise_of_known_sigma(self):
        sigma = 0.1
        rng = np.random.default_rng(2024)
        est = self.write_estimate(scale=2.0, p=self.p + rng.normal(0.0, sigma, self.p.shape))
        r = self.evaluate("--est", est, "--gt", self.path("gt.txt"))
        expected = sigma * np.sqrt(3.0)
        self.assertAlmostEqual(r["ate_m"]["rmse"], expected, delta=0.04 * expected)
        self.assertAlmostEqual(r["scale"], 0.5, delta=0.5 * 2e-3)

    def test_printed_report_matches_json(self):
        est = self.write_estimate(scale=1.0, p=self.p + np.array([0.0, 0.0, 0.2]) *
                                  np.sin(np.arange(len(self.t)))[:, None])
        result = self.run_script("--est", est, "--gt", self.path("gt.txt"), "--json",
                                 self.path("r.json"))
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(self.path("r.json"), encoding="utf-8") as f:
            r = json.load(f)
        lines = dict(line.split(None, 1) if not line.startswith(("ATE", "RPE"))
                     else (" ".join(line.split()[:2]), line.split()[2])
                     for line in result.stdout.splitlines())
        for key in ("rmse", "mean", "median", "std", "max"):
            self.assertAlmostEqual(float(lines[f"ATE {key}"]), r["ate_m"][key], delta=1e-6)
        self.assertEqual(int(lines["pairs"]), r["pairs"])
        self.assertAlmostEqual(float(lines["scale"]), r["scale"], delta=1e-6)
        self.assertTrue(lines["coverage"].startswith("100.0 % of reference time"))

    def test_span_and_coverage_of_a_partial_estimate(self):
        # The estimate starts 5 s before the ground truth, ends 5 s before it
        # and is lost for 4 s in the middle: ground truth from 100 s to the
        # estimate's end minus the gap is covered.
        t = self.t - 5.0
        keep = ~((t >= 108.0) & (t < 112.0))
        est = self.write_estimate(scale=1.0, p=self.p[keep], q=self.q[keep], t=t[keep])
        r = self.evaluate("--est", est, "--gt", self.path("gt.txt"))
        inside = keep & (t >= self.t[0])
        self.assertEqual(r["pairs"], int(inside.sum()))
        self.assertEqual(r["estimate_poses"], int(keep.sum()))
        span = self.t[-1] - self.t[0]
        last_before_gap = t[t < 108.0][-1]
        covered = (t[-1] - 100.0) - (112.0 - last_before_gap)
        self.assertAlmostEqual(r["coverage"], covered / span, delta=1e-6)

    def test_rpe_of_a_known_drift(self):
        # 0.05 m/s of position drift, then 3 deg/s of yaw drift (world frame):
        # over 15 frames (0.5 s) the relative errors are 0.025 m and 1.5 deg,
        # whatever the SE(3) alignment.
        drift = np.outer(self.t - self.t[0], [0.03, 0.0, -0.04])
        write_tum(self.path("drift.txt"), self.t, self.p + drift, self.q)
        r = self.evaluate("--est", self.path("drift.txt"), "--gt", self.path("gt.txt"),
                          "--align", "se3", "--rpe", "15f")
        self.assertEqual(r["rpe"]["pairs"], len(self.t) - 15)
        self.assertAlmostEqual(r["rpe"]["trans_m"]["max"], 0.025, delta=1e-6)
        self.assertAlmostEqual(r["rpe"]["trans_m"]["rmse"], 0.025, delta=1e-6)
        self.assertLess(r["rpe"]["rot_deg"]["max"], 1e-5)

        yaw = np.radians(3.0) * (self.t - self.t[0])
        q_drift = np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2),
                            np.cos(yaw / 2)], axis=1)
        write_tum(self.path("yaw.txt"), self.t, self.p, quaternion_multiply(q_drift, self.q))
        r = self.evaluate("--est", self.path("yaw.txt"), "--gt", self.path("gt.txt"),
                          "--align", "se3", "--rpe", "15f")
        self.assertAlmostEqual(r["rpe"]["rot_deg"]["rmse"], 1.5, delta=1e-6)
        self.assertAlmostEqual(r["rpe"]["rot_deg"]["max"], 1.5, delta=1e-6)

    def test_collinear_flight_still_aligns(self):
        # A straight, level flight (FW-01) leaves the roll about the line free.
        p = np.outer(np.arange(len(self.t)) * 0.1, [0.6, 0.8, 0.0]) + [1.0, 2.0, 20.0]
        write_tum(self.path("line.txt"), self.t, p, self.q)
        est = self.write_estimate(scale=3.0, p=p)
        r = self.evaluate("--est", est, "--gt", self.path("line.txt"))
        self.assertLess(r["ate_m"]["max"], 1e-6)
        self.assertAlmostEqual(r["scale"], 1.0 / 3.0, delta=1e-9)

    def test_plot_is_a_png_of_the_expected_size(self):
        import matplotlib.image
        est = self.write_estimate(scale=0.5)
        r = self.evaluate("--est", est, "--gt", self.path("gt.txt"), "--plot", self.path("a.png"))
        self.assertEqual(r["plot"], self.path("a.png"))
        with open(self.path("a.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        image = matplotlib.image.imread(self.path("a.png"))
        self.assertEqual(image.shape[:2], (500, 1200))
        self.assertGreater(float(image[..., :3].std()), 0.05)  # not blank


if __name__ == "__main__":
    unittest.main()
