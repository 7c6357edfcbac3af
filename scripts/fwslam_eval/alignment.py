"""Umeyama alignment: the similarity (or rigid) transform that best maps the
estimate's positions onto the reference's in the least-squares sense.

For pairs x_i (estimate) and y_i (reference), i = 1..n, minimise
    sum_i || y_i - (s R x_i + t) ||^2.
With centred points x'_i = x_i - mean(x), y'_i = y_i - mean(y), the
cross-covariance C = 1/n sum_i y'_i x'_i^T = U D V^T (SVD) gives
    R = U S V^T, S = diag(1, 1, det(U V^T))  (a rotation, never a reflection),
    s = trace(D S) / var(x), var(x) = 1/n sum_i ||x'_i||^2   (Sim(3); 1 for SE(3)),
    t = mean(y) - s R mean(x).
The optimum of the rotation part maximises trace(R^T C), which the SVD gives.
"""

from dataclasses import dataclass

import numpy as np

from . import EvalError

ALIGNMENTS = ("sim3", "se3", "none")
# Sim(3)/SE(3) need three pairs (a line leaves the roll about it free but
# still fixes the errors); fewer are rejected rather than guessed.
MIN_ALIGNMENT_PAIRS = 3
# An estimate whose positions spread less than this (m^2, variance) has no
# defined scale.
MIN_POSITION_VARIANCE_M2 = 1e-18


@dataclass
class Similarity:
    """p_reference = scale * rotation @ p_estimate + translation."""

    scale: float
    rotation: np.ndarray
    translation: np.ndarray

    def apply(self, points: np.ndarray) -> np.ndarray:
        return self.scale * points @ self.rotation.T + self.translation

    @staticmethod
    def identity() -> "Similarity":
        return Similarity(1.0, np.eye(3), np.zeros(3))


def umeyama(source: np.ndarray, target: np.ndarray, with_scale: bool) -> Similarity:
    """Least-squares Similarity mapping source (n, 3) onto target (n, 3)."""
    n = len(source)
    mean_s, mean_t = source.mean(axis=0), target.mean(axis=0)
    cs, ct = source - mean_s, target - mean_t
    var_s = float(np.sum(cs * cs)) / n
    cov = ct.T @ cs / n
    u, d, vt = np.linalg.svd(cov)
    sign = np.ones(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0.0:
        sign[2] = -1.0
    rotation = u @ np.diag(sign) @ vt
    scale = float(np.dot(d, sign) / var_s) if with_scale else 1.0
    return Similarity(scale, rotation, mean_t - scale * rotation @ mean_s)


def align(est_p: np.ndarray, ref_p: np.ndarray, mode: str) -> Similarity:
    """The estimate->reference transform for mode sim3, se3 or none."""
    if mode not in ALIGNMENTS:
        raise EvalError(f"--align {mode}: not one of {', '.join(ALIGNMENTS)}")
    if mode == "none":
        return Similarity.identity()
    if len(est_p) < MIN_ALIGNMENT_PAIRS:
        raise EvalError(f"only {len(est_p)} pose pairs: {mode} alignment needs at least "
                        f"{MIN_ALIGNMENT_PAIRS}")
    spread = float(np.sum((est_p - est_p.mean(axis=0)) ** 2)) / len(est_p)
    if mode == "sim3" and spread < MIN_POSITION_VARIANCE_M2:
        raise EvalError("the estimate does not move: its scale is undefined "
                        "(use --align se3 or none)")
    return umeyama(est_p, ref_p, with_scale=(mode == "sim3"))
