"""Outputs written whole or not at all (issue #20), as the C++ writers do
(include/fwslam/io/atomic_file.h): to PATH.tmp in the same folder, flushed
and synced, then renamed over PATH, so a crash, a signal or a full disk
leaves the previous file or none, never a truncated one. A write error is
one EvalError naming PATH and its reason; the temporary is removed.
"""

import contextlib
import os

from . import EvalError


def temporary_name(path: str) -> str:
    """Where PATH is written before the rename (its folder, so the rename is atomic)."""
    return path + ".tmp"


def _remove(path: str) -> None:
    with contextlib.suppress(OSError):
        os.remove(path)


def replace_with(temporary: str, path: str) -> None:
    """Syncs TEMPORARY (written and closed) and renames it over PATH."""
    try:
        with open(temporary, "rb") as f:
            os.fsync(f.fileno())
        os.replace(temporary, path)
    except OSError as e:
        _remove(temporary)
        raise EvalError(f"{path}: cannot replace the file: {e.strerror}") from None


@contextlib.contextmanager
def atomic_text_output(path: str):
    """`with atomic_text_output(path) as f:` writes the text file PATH atomically."""
    temporary = temporary_name(path)
    try:
        f = open(temporary, "w", encoding="utf-8")
    except OSError as e:
        raise EvalError(f"{path}: cannot write: {e.strerror}") from None
    try:
        with f:
            yield f
    except OSError as e:
        # Writing or closing (a full disk shows at the flush).
        _remove(temporary)
        raise EvalError(f"{path}: cannot write: {e.strerror}") from None
    except BaseException:
        _remove(temporary)
        raise
    replace_with(temporary, path)
