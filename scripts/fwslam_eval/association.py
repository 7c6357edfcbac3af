"""Pairs estimate poses with the reference interpolated at their timestamps."""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from . import EvalError
from .trajectory_io import Trajectory

# Consecutive paired timestamps further apart than this many median steps
# leave the time between them uncovered (tracking was lost there).
COVERAGE_GAP_MEDIAN_STEPS = 3.0
# Below this angle (rad) slerp falls back to normalised linear interpolation.
SLERP_MIN_ANGLE_RAD = 1e-9


@dataclass
class Association:
    """Estimate index, timestamp and the reference interpolated there."""

    est_index: np.ndarray  # (K,) indices into the estimate
    t: np.ndarray          # (K,) seconds
    ref_p: np.ndarray      # (K, 3) metres
    ref_q: Optional[np.ndarray]  # (K, 4) x y z w, None for GPS

    def __len__(self) -> int:
        return len(self.t)


def slerp(q0: np.ndarray, q1: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Row-wise spherical interpolation of unit quaternions, weight w of q1."""
    dot = np.sum(q0 * q1, axis=1)
    q1 = np.where(dot[:, None] < 0.0, -q1, q1)  # the shorter arc
    angle = np.arccos(np.clip(np.abs(dot), -1.0, 1.0))
    sin_angle = np.sin(angle)
    small = angle < SLERP_MIN_ANGLE_RAD
    safe = np.where(small, 1.0, sin_angle)
    a = np.where(small, 1.0 - w, np.sin((1.0 - w) * angle) / safe)
    b = np.where(small, w, np.sin(w * angle) / safe)
    q = a[:, None] * q0 + b[:, None] * q1
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def associate(est: Trajectory, ref: Trajectory, max_dt: float) -> Association:
    """Linear interpolation of the reference (slerp for its orientation) at each
    estimate timestamp inside the reference's time span whose nearest reference
    sample is at most max_dt seconds away; other estimate poses are dropped."""
    if len(ref.t) < 2:
        raise EvalError("the reference needs at least 2 samples to interpolate")
    inside = (est.t >= ref.t[0]) & (est.t <= ref.t[-1])
    k = np.clip(np.searchsorted(ref.t, est.t, side="right") - 1, 0, len(ref.t) - 2)
    t0, t1 = ref.t[k], ref.t[k + 1]
    nearest = np.minimum(np.abs(est.t - t0), np.abs(t1 - est.t))
    keep = inside & (nearest <= max_dt)
    k = k[keep]
    w = (est.t[keep] - t0[keep]) / (t1[keep] - t0[keep])
    ref_p = (1.0 - w)[:, None] * ref.p[k] + w[:, None] * ref.p[k + 1]
    ref_q = None if ref.q is None else slerp(ref.q[k], ref.q[k + 1], w)
    return Association(est_index=np.flatnonzero(keep), t=est.t[keep], ref_p=ref_p, ref_q=ref_q)


def coverage(assoc: Association, ref: Trajectory, max_gap: Optional[float] = None) -> float:
    """Fraction of the reference's time span spanned by paired estimate poses,
    not counting gaps longer than max_gap seconds (default: a few median
    steps between paired poses)."""
    if len(assoc) < 2:
        return 0.0
    steps = np.diff(assoc.t)
    if max_gap is None:
        max_gap = COVERAGE_GAP_MEDIAN_STEPS * float(np.median(steps))
    return float(steps[steps <= max_gap].sum() / (ref.t[-1] - ref.t[0]))
