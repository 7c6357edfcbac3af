"""ATE and RPE statistics.

ATE (absolute trajectory error, Sturm et al. 2012): after alignment, the
distance between each estimated position and the reference there.

RPE (relative pose error) over pairs (i, j) a fixed number of poses or a fixed
reference path length apart. With reference orientations (TUM ground truth),
the relative motions are compared in the body frame, E = (Q_i^-1 Q_j)^-1
(P_i^-1 P_j), with the estimate's translation scaled by the alignment scale:
RPE is then blind to the global alignment. GPS has no orientation, so there
the displacements p_j - p_i are compared in the aligned world frame.
"""

import re
from dataclasses import dataclass
from typing import Dict, Optional

import numpy as np

from . import EvalError
from .alignment import Similarity

RPE_UNITS = {"f": "frames", "frame": "frames", "frames": "frames",
             "m": "m", "metre": "m", "metres": "m", "meter": "m", "meters": "m"}


def error_stats(errors: np.ndarray) -> Dict[str, float]:
    """RMSE, mean, median, population std and max of non-negative errors."""
    return {"rmse": float(np.sqrt(np.mean(errors ** 2))),
            "mean": float(np.mean(errors)),
            "median": float(np.median(errors)),
            "std": float(np.std(errors)),
            "max": float(np.max(errors))}


def quaternion_to_matrix(q: np.ndarray) -> np.ndarray:
    """(N, 4) unit quaternions x y z w -> (N, 3, 3) rotation matrices."""
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1),
    ], axis=1)


def rotation_angle(r: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations -> angles in radians; atan2 keeps small angles exact."""
    cos = (np.trace(r, axis1=1, axis2=2) - 1.0) / 2.0
    axis = np.stack([r[:, 2, 1] - r[:, 1, 2], r[:, 0, 2] - r[:, 2, 0],
                     r[:, 1, 0] - r[:, 0, 1]], axis=1) / 2.0
    return np.arctan2(np.linalg.norm(axis, axis=1), cos)


@dataclass
class RpeDelta:
    value: float
    unit: str  # "frames" or "m"

    def __str__(self) -> str:
        return f"{self.value:g} {self.unit}"


def parse_rpe_delta(text: str) -> RpeDelta:
    """'10f', '10 frames', '5m', '2.5 metres' -> RpeDelta."""
    match = re.fullmatch(r"\s*([0-9]*\.?[0-9]+)\s*([a-zA-Z]+)\s*", text)
    unit = RPE_UNITS.get(match.group(2).lower()) if match else None
    if unit is None:
        raise EvalError(f"--rpe {text}: expected a positive number with a unit, "
                        f"frames (e.g. 10f) or metres (e.g. 5m)")
    value = float(match.group(1))
    if value <= 0 or (unit == "frames" and value != int(value)):
        raise EvalError(f"--rpe {text}: the delta must be positive "
                        f"(a whole number of frames)")
    return RpeDelta(value, unit)


def rpe_pairs(delta: RpeDelta, ref_p: np.ndarray):
    """Index pairs (i, j): j = i + delta frames, or the first j whose reference
    path length from i reaches delta metres."""
    n = len(ref_p)
    if delta.unit == "frames":
        i = np.arange(max(n - int(delta.value), 0))
        return i, i + int(delta.value)
    path = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(ref_p, axis=0), axis=1))])
    j = np.searchsorted(path, path + delta.value, side="left")
    i = np.flatnonzero(j < n)
    return i, j[i]


def rpe(delta: RpeDelta, est_p: np.ndarray, est_q: Optional[np.ndarray], ref_p: np.ndarray,
        ref_q: Optional[np.ndarray], transform: Similarity) -> Dict[str, object]:
    """RPE over paired poses (rows of est_* and ref_* correspond)."""
    i, j = rpe_pairs(delta, ref_p)
    if len(i) == 0:
        raise EvalError(f"--rpe {delta}: no pose pairs that far apart "
                        f"({len(ref_p)} paired poses)")
    result = {"delta": delta.value, "unit": delta.unit, "pairs": int(len(i))}
    if ref_q is not None and est_q is not None:
        r_est, r_ref = quaternion_to_matrix(est_q), quaternion_to_matrix(ref_q)
        d_est = transform.scale * np.einsum("nji,nj->ni", r_est[i], est_p[j] - est_p[i])
        d_ref = np.einsum("nji,nj->ni", r_ref[i], ref_p[j] - ref_p[i])
        rel_est = np.einsum("nji,njk->nik", r_est[i], r_est[j])
        rel_ref = np.einsum("nji,njk->nik", r_ref[i], r_ref[j])
        error_rotation = np.einsum("nji,njk->nik", rel_ref, rel_est)
        result["mode"] = "relative_pose"
        result["trans_m"] = error_stats(np.linalg.norm(d_est - d_ref, axis=1))
        result["rot_deg"] = error_stats(np.degrees(rotation_angle(error_rotation)))
    else:
        aligned = transform.apply(est_p)
        d_err = (aligned[j] - aligned[i]) - (ref_p[j] - ref_p[i])
        result["mode"] = "displacement"
        result["trans_m"] = error_stats(np.linalg.norm(d_err, axis=1))
        result["rot_deg"] = None
    return result
