"""Umeyama alignment and ATE statistics on synthetic trajectories."""

import unittest

import numpy as np

from eval_testing import flight, rotation
from fwslam_eval import EvalError
from fwslam_eval.alignment import align, umeyama
from fwslam_eval.metrics import error_stats


class UmeyamaTest(unittest.TestCase):
    def setUp(self):
        _, self.p, _ = flight()
        self.r = rotation([0.3, -1.0, 2.0], 1.1)
        self.t = np.array([12.0, -7.5, 3.25])

    def test_recovers_a_known_similarity(self):
        scale = 0.37  # the estimate is 1 / 0.37 times too large
        est = (self.p - self.t) @ self.r / scale  # so that p = scale R est + t
        s = umeyama(est, self.p, with_scale=True)
        self.assertAlmostEqual(s.scale, scale, delta=1e-12)
        self.assertLess(np.abs(s.rotation - self.r).max(), 1e-12)
        self.assertLess(np.abs(s.translation - self.t).max(), 1e-9)
        self.assertLess(np.abs(s.apply(est) - self.p).max(), 1e-9)

    def test_se3_recovers_a_rigid_motion_with_unit_scale(self):
        est = (self.p - self.t) @ self.r
        s = align(est, self.p, "se3")
        self.assertEqual(s.scale, 1.0)
        self.assertLess(np.abs(s.apply(est) - self.p).max(), 1e-9)

    def test_se3_cannot_absorb_a_scale_error(self):
        est = 2.0 * ((self.p - self.t) @ self.r)
        sim3 = align(est, self.p, "sim3")
        se3 = align(est, self.p, "se3")
        sim3_rmse = error_stats(np.linalg.norm(sim3.apply(est) - self.p, axis=1))["rmse"]
        se3_rmse = error_stats(np.linalg.norm(se3.apply(est) - self.p, axis=1))["rmse"]
        self.assertAlmostEqual(sim3.scale, 0.5, delta=1e-12)
        self.assertLess(sim3_rmse, 1e-9)
        # Best rigid fit of a 2x copy: the residual is the spread of the
        # centred reference, sqrt(mean |p - mean p|^2), exactly.
        spread = np.sqrt(np.mean(np.sum((self.p - self.p.mean(axis=0)) ** 2, axis=1)))
        self.assertAlmostEqual(se3_rmse, spread, delta=1e-9 * spread)
        self.assertGreater(se3_rmse, 10.0)

    def test_never_returns_a_reflection(self):
        mirrored = self.p * np.array([1.0, -1.0, 1.0])
        s = umeyama(mirrored, self.p, with_scale=True)
        self.assertAlmostEqual(np.linalg.det(s.rotation), 1.0, delta=1e-12)

    def test_none_is_the_identity(self):
        s = align(self.p + 1.0, self.p, "none")
        self.assertEqual(s.scale, 1.0)
        self.assertTrue(np.array_equal(s.apply(self.p), self.p))

    def test_noise_of_known_sigma_gives_that_rmse(self):
        sigma = 0.05
        rng = np.random.default_rng(7)
        noisy = self.p + rng.normal(0.0, sigma, self.p.shape)
        est = (noisy - self.t) @ self.r / 3.0
        s = align(est, self.p, "sim3")
        errors = np.linalg.norm(s.apply(est) - self.p, axis=1)
        stats = error_stats(errors)
        # Isotropic 3-D noise: RMSE = sigma * sqrt(3); alignment absorbs 7 of 3N dof.
        expected = sigma * np.sqrt(3.0)
        self.assertAlmostEqual(stats["rmse"], expected, delta=0.03 * expected)
        self.assertAlmostEqual(s.scale, 3.0, delta=3.0 * 1e-3)
        self.assertAlmostEqual(stats["rmse"] ** 2, stats["mean"] ** 2 + stats["std"] ** 2,
                               delta=1e-12)

    def test_rejects_too_few_pairs_and_a_still_estimate(self):
        with self.assertRaisesRegex(EvalError,
                                    "^only 2 pose pairs: sim3 alignment needs at least 3$"):
            align(self.p[:2], self.p[:2], "sim3")
        still = np.zeros((10, 3))
        with self.assertRaisesRegex(EvalError, "^the estimate does not move"):
            align(still, self.p[:10], "sim3")


class ErrorStatsTest(unittest.TestCase):
    def test_statistics_of_known_values(self):
        stats = error_stats(np.array([1.0, 2.0, 3.0, 4.0]))
        self.assertAlmostEqual(stats["rmse"], np.sqrt(7.5), delta=1e-15)
        self.assertEqual(stats["mean"], 2.5)
        self.assertEqual(stats["median"], 2.5)
        self.assertAlmostEqual(stats["std"], np.sqrt(1.25), delta=1e-15)
        self.assertEqual(stats["max"], 4.0)


if __name__ == "__main__":
    unittest.main()
