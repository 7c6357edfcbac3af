"""Figure for evaluate_ate.py: top-down aligned trajectories and ATE over time."""

import os

import numpy as np

from . import EvalError
from .atomic_file import replace_with, temporary_name

FIGURE_SIZE_IN = (12.0, 5.0)
FIGURE_DPI = 100


def plot_ate(path: str, t: np.ndarray, ref_p: np.ndarray, aligned_p: np.ndarray,
             errors: np.ndarray, title: str) -> None:
    """Writes a PNG: east-north view of reference and aligned estimate (left)
    and the position error against time (right)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, err) = plt.subplots(1, 2, figsize=FIGURE_SIZE_IN, dpi=FIGURE_DPI)
    top.plot(ref_p[:, 0], ref_p[:, 1], "k-", linewidth=1.5, label="reference")
    top.plot(aligned_p[:, 0], aligned_p[:, 1], "r-", linewidth=1.0, label="estimate (aligned)")
    top.plot(ref_p[0, 0], ref_p[0, 1], "ko", label="start")
    top.set_xlabel("x / east [m]")
    top.set_ylabel("y / north [m]")
    top.set_aspect("equal", adjustable="datalim")
    top.grid(True, alpha=0.3)
    top.legend(loc="best")
    top.set_title("top-down view")
    err.plot(t - t[0], errors, "b-", linewidth=1.0)
    err.axhline(float(np.sqrt(np.mean(errors ** 2))), color="r", linestyle="--", label="RMSE")
    err.set_xlabel(f"time since {t[0]:.3f} s [s]")
    err.set_ylabel("position error [m]")
    err.grid(True, alpha=0.3)
    err.legend(loc="best")
    err.set_title("ATE over time")
    fig.suptitle(title)
    fig.tight_layout()
    # Atomically (atomic_file.py): the format from PATH's extension, as
    # savefig would take it, since the temporary name ends in .tmp.
    temporary = temporary_name(path)
    extension = os.path.splitext(path)[1][1:].lower()
    try:
        fig.savefig(temporary, format=extension or matplotlib.rcParams["savefig.format"])
    except OSError as e:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise EvalError(f"{path}: cannot write the plot: {e.strerror}") from None
    finally:
        plt.close(fig)
    replace_with(temporary, path)
