"""Association (interpolation, --max-dt, span), coverage and RPE."""

import unittest

import numpy as np

from eval_testing import flight
from fwslam_eval import EvalError
from fwslam_eval.alignment import Similarity
from fwslam_eval.association import associate, coverage, slerp
from fwslam_eval.metrics import parse_rpe_delta, rpe, rpe_pairs
from fwslam_eval.trajectory_io import Trajectory


def yaw_quaternions(yaw):
    return np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2), np.cos(yaw / 2)],
                    axis=1)


class AssociationTest(unittest.TestCase):
    def test_interpolates_linearly_at_estimate_timestamps(self):
        ref_t = np.arange(0.0, 10.01, 1.0)
        ref = Trajectory(ref_t, np.stack([2 * ref_t, -ref_t, ref_t ** 2], axis=1))
        est_t = np.array([0.0, 0.25, 3.5, 9.9, 10.0])
        assoc = associate(Trajectory(est_t, np.zeros((5, 3))), ref, max_dt=1.0)
        self.assertEqual(assoc.est_index.tolist(), [0, 1, 2, 3, 4])
        self.assertTrue(np.allclose(assoc.ref_p[:, 0], 2 * est_t, atol=1e-12))
        self.assertAlmostEqual(assoc.ref_p[2, 2], (9.0 + 16.0) / 2, delta=1e-12)
        self.assertIsNone(assoc.ref_q)

    def test_only_inside_the_reference_span(self):
        ref = Trajectory(np.array([1.0, 2.0, 3.0]), np.zeros((3, 3)))
        est_t = np.array([0.5, 0.999, 1.0, 2.5, 3.0, 3.001, 4.0])
        assoc = associate(Trajectory(est_t, np.zeros((7, 3))), ref, max_dt=10.0)
        self.assertEqual(assoc.est_index.tolist(), [2, 3, 4])

    def test_max_dt_drops_poses_in_reference_gaps(self):
        # Samples every 0.1 s except a 4 s gap between t = 5 and t = 9.
        ref_t = np.concatenate([np.arange(0, 51) * 0.1, 9.0 + np.arange(0, 11) * 0.1])
        ref = Trajectory(ref_t, np.zeros((len(ref_t), 3)))
        est_t = np.arange(0, 101) * 0.1
        assoc = associate(Trajectory(est_t, np.zeros((len(est_t), 3))), ref, max_dt=1.0)
        kept = est_t[assoc.est_index]
        # Inside the gap only poses within 1 s of t = 5 or t = 9 survive.
        gap = kept[(kept > 5.0 + 1e-9) & (kept < 9.0 - 1e-9)]
        self.assertTrue(np.all((gap <= 6.0 + 1e-9) | (gap >= 8.0 - 1e-9)))
        self.assertEqual(len(kept), 101 - 19)  # 6.1 .. 7.9 dropped
        # Coverage: the 6.0 -> 8.0 jump is a gap (20 median steps).
        self.assertAlmostEqual(coverage(assoc, ref), (10.0 - 2.0) / 10.0, delta=1e-9)

    def test_slerp_of_yaw(self):
        q = slerp(yaw_quaternions(np.array([0.2])), yaw_quaternions(np.array([1.0])),
                  np.array([0.25]))
        self.assertTrue(np.allclose(q, yaw_quaternions(np.array([0.4])), atol=1e-12))
        # Opposite-sign inputs describe the same rotation: take the short arc.
        q = slerp(yaw_quaternions(np.array([0.2])), -yaw_quaternions(np.array([0.6])),
                  np.array([0.5]))
        self.assertAlmostEqual(abs(q[0] @ yaw_quaternions(np.array([0.4]))[0]), 1.0, delta=1e-12)

    def test_rejects_a_single_sample_reference(self):
        with self.assertRaisesRegex(EvalError, "at least 2 samples"):
            associate(Trajectory(np.zeros(1), np.zeros((1, 3))),
                      Trajectory(np.zeros(1), np.zeros((1, 3))), 1.0)


class RpeTest(unittest.TestCase):
    """A known drift: the estimate's error grows linearly with time."""

    def setUp(self):
        self.rate_hz = 30.0
        t, p, _ = flight(seconds=10.0, rate_hz=self.rate_hz, flap_amplitude_m=0.0)
        self.t, self.p = t, p
        self.q = yaw_quaternions(np.zeros(len(t)))
        self.drift = np.array([0.03, -0.04, 0.0])  # m/s, |drift| = 0.05 m/s

    def test_translation_drift_over_frames(self):
        est_p = self.p + np.outer(self.t - self.t[0], self.drift)
        result = rpe(parse_rpe_delta("15f"), est_p, self.q, self.p, self.q, Similarity.identity())
        self.assertEqual(result["mode"], "relative_pose")
        self.assertEqual(result["pairs"], len(self.t) - 15)
        expected = 0.05 * 15 / self.rate_hz
        self.assertAlmostEqual(result["trans_m"]["rmse"], expected, delta=1e-9)
        self.assertAlmostEqual(result["trans_m"]["max"], expected, delta=1e-9)
        self.assertLess(result["rot_deg"]["max"], 1e-9)

    def test_translation_drift_over_metres_with_gps(self):
        # 4 m/s at 30 Hz: 2.1 m is first reached 16 frames later (2.133 m).
        est_p = self.p + np.outer(self.t - self.t[0], self.drift)
        result = rpe(parse_rpe_delta("2.1m"), est_p, None, self.p, None, Similarity.identity())
        self.assertEqual(result["mode"], "displacement")
        self.assertIsNone(result["rot_deg"])
        self.assertAlmostEqual(result["trans_m"]["median"], 0.05 * 16 / self.rate_hz, delta=1e-9)

    def test_rotation_drift(self):
        rate = np.radians(2.0)  # rad/s of yaw drift
        est_q = yaw_quaternions(rate * (self.t - self.t[0]))
        result = rpe(parse_rpe_delta("30 frames"), self.p, est_q, self.p, self.q,
                     Similarity.identity())
        self.assertAlmostEqual(result["rot_deg"]["rmse"], 2.0, delta=1e-9)
        self.assertAlmostEqual(result["rot_deg"]["max"], 2.0, delta=1e-9)

    def test_scale_of_the_alignment_applies(self):
        # A half-size estimate with a Sim(3) scale of 2 has no relative error.
        scaled = Similarity(2.0, np.eye(3), np.zeros(3))
        result = rpe(parse_rpe_delta("10f"), self.p / 2.0, self.q, self.p, self.q, scaled)
        self.assertLess(result["trans_m"]["max"], 1e-12)

    def test_metre_pairs_use_reference_path_length(self):
        p = np.stack([np.arange(10.0), np.zeros(10), np.zeros(10)], axis=1)
        i, j = rpe_pairs(parse_rpe_delta("2.5m"), p)
        self.assertEqual(i.tolist(), list(range(7)))
        self.assertEqual((j - i).tolist(), [3] * 7)

    def test_delta_parsing(self):
        delta = parse_rpe_delta("10f")
        self.assertEqual((delta.value, delta.unit), (10.0, "frames"))
        self.assertEqual(parse_rpe_delta("2.5 metres").unit, "m")
        for bad in ("10", "2.5f", "0m", "-3m", "5 km"):
            with self.assertRaisesRegex(EvalError, f"^--rpe {bad}: "):
                parse_rpe_delta(bad)


if __name__ == "__main__":
    unittest.main()
