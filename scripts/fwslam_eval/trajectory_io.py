"""Reading trajectories: TUM files, and GPS logs through the fw_geodetic tool.

GPS CSV parsing and the WGS84 -> local ENU conversion live in fw_geodetic
(C++, GeographicLib::LocalCartesian) so there is one GPS reader; this module
finds the tool, runs it and reads its `t east north up` output.
"""

import math
import os
import subprocess
from dataclasses import dataclass
from typing import List, Optional, Tuple

import numpy as np

from . import EvalError

TUM_FIELDS = ("t", "tx", "ty", "tz", "qx", "qy", "qz", "qw")
# A quaternion shorter than this is no rotation (TUM files store unit ones).
MIN_QUATERNION_NORM = 1e-6
GEODETIC_TOOL_NAME = "fw_geodetic"
GEODETIC_TOOL_PREFIX = GEODETIC_TOOL_NAME + ": "


@dataclass
class Trajectory:
    """Timestamps t (N,) in seconds, positions p (N, 3) in metres and, when
    known, unit quaternions q (N, 4) as x y z w of T_world_body."""

    t: np.ndarray
    p: np.ndarray
    q: Optional[np.ndarray] = None


def _read_text(path: str) -> List[str]:
    try:
        with open(path, "r", encoding="utf-8-sig") as f:
            return f.read().splitlines()
    except IsADirectoryError:
        raise EvalError(f"{path}: is a directory, not a file") from None
    except UnicodeDecodeError:
        raise EvalError(f"{path}: not a text file") from None
    except OSError as e:
        raise EvalError(f"{path}: cannot read: {e.strerror}") from None


def _number(text: str, path: str, line: int, column: int, name: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise EvalError(f"{path}: line {line}, column {column + 1} ({name}): "
                        f"'{text}' is not a number")
    return value


def _check_increasing(t: float, previous: Optional[Tuple[float, int]], path: str,
                      line: int, text: str) -> None:
    if previous is not None and not t > previous[0]:
        raise EvalError(f"{path}: line {line}: timestamp {text} is not after the "
                        f"previous one (line {previous[1]})")


def read_tum(path: str) -> Trajectory:
    """Reads a TUM trajectory `t tx ty tz qx qy qz qw` (whitespace or comma
    separated, '#' comments); timestamps must increase."""
    rows = []
    previous = None
    for line, raw in enumerate(_read_text(path), start=1):
        text = raw.strip()
        if not text or text.startswith("#"):
            continue
        fields = text.replace(",", " ").split()
        if len(fields) != len(TUM_FIELDS):
            raise EvalError(f"{path}: line {line}: expected 8 fields "
                            f"(t tx ty tz qx qy qz qw), found {len(fields)}")
        values = [_number(f, path, line, c, TUM_FIELDS[c]) for c, f in enumerate(fields)]
        _check_increasing(values[0], previous, path, line, fields[0])
        if np.linalg.norm(values[4:]) < MIN_QUATERNION_NORM:
            raise EvalError(f"{path}: line {line}: quaternion (qx qy qz qw) is zero")
        previous = (values[0], line)
        rows.append(values)
    if not rows:
        raise EvalError(f"{path}: no poses (expected TUM lines 't tx ty tz qx qy qz qw')")
    data = np.array(rows, dtype=float)
    q = data[:, 4:8] / np.linalg.norm(data[:, 4:8], axis=1, keepdims=True)
    return Trajectory(t=data[:, 0], p=data[:, 1:4], q=q)


def repository_root() -> str:
    return os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def find_geodetic_tool(explicit: Optional[str]) -> str:
    """--geodetic-tool, else $FWSLAM_BIN_DIR/fw_geodetic, else the repository's
    build/bin/fw_geodetic."""
    def executable(path: str) -> bool:
        return os.path.isfile(path) and os.access(path, os.X_OK)

    if explicit:
        if not executable(explicit):
            raise EvalError(f"{explicit}: --geodetic-tool is not an executable file")
        return explicit
    candidates = []
    if os.environ.get("FWSLAM_BIN_DIR"):
        candidates.append(os.path.join(os.environ["FWSLAM_BIN_DIR"], GEODETIC_TOOL_NAME))
    candidates.append(os.path.join(repository_root(), "build", "bin", GEODETIC_TOOL_NAME))
    for candidate in candidates:
        if executable(candidate):
            return candidate
    raise EvalError(f"{GEODETIC_TOOL_NAME} not found (tried {', '.join(candidates)}): "
                    f"build it with 'cmake --build build --target {GEODETIC_TOOL_NAME}' "
                    f"or pass --geodetic-tool")


def read_gps_enu(path: str, tool: str,
                 origin: Optional[Tuple[float, float, float]] = None
                 ) -> Tuple[Trajectory, Tuple[float, float, float]]:
    """GPS CSV -> local ENU positions (metres) at the first fix or `origin`
    (lat, lon, alt). Returns the trajectory (no orientation) and the origin."""
    command = [tool, "to-enu", path]
    if origin is not None:
        command += ["--origin", ",".join(repr(float(v)) for v in origin)]
    try:
        result = subprocess.run(command, capture_output=True, text=True, check=False)
    except OSError as e:
        raise EvalError(f"{tool}: cannot run: {e.strerror}") from None
    if result.returncode != 0:
        lines = result.stderr.strip().splitlines()
        message = lines[-1] if lines else f"exit status {result.returncode}"
        if message.startswith(GEODETIC_TOOL_PREFIX):
            message = message[len(GEODETIC_TOOL_PREFIX):]
        raise EvalError(message)
    used_origin = None
    rows = []
    for raw in result.stdout.splitlines():
        if raw.startswith("# origin "):
            used_origin = tuple(float(v) for v in raw.split()[2:5])
        elif raw and not raw.startswith("#"):
            rows.append([float(v) for v in raw.split()])
    data = np.array(rows, dtype=float).reshape(-1, 4)
    return Trajectory(t=data[:, 0], p=data[:, 1:4]), used_origin
