"""Outputs never half-written (issue #20): scripts/fwslam_eval/atomic_file.py
and the evaluation outputs that use it (the --json report, the --plot)."""

import json
import os
import sys
import unittest

from eval_testing import EvalTestCase, flight, write_tum

sys.path.insert(0, os.path.join(os.environ["FWSLAM_SOURCE_DIR"], "scripts"))
from fwslam_eval import EvalError  # noqa: E402
from fwslam_eval.atomic_file import atomic_text_output  # noqa: E402


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


class AtomicFileTest(EvalTestCase):
    def test_a_write_stopped_midway_leaves_the_previous_file_and_no_temporary(self):
        path = self.path("report.json")
        with open(path, "w", encoding="utf-8") as f:
            f.write("previous report\n")
        with self.assertRaises(RuntimeError):
            with atomic_text_output(path) as f:
                f.write("half of the new ")
                raise RuntimeError("stopped")
        self.assertEqual(read(path), "previous report\n")
        self.assertEqual(sorted(os.listdir(self.dir)), ["report.json"])

    def test_a_folder_that_does_not_exist_is_one_error_naming_the_file(self):
        path = os.path.join(self.dir, "missing", "report.json")
        with self.assertRaises(EvalError) as raised:
            with atomic_text_output(path) as f:
                f.write("never")
        self.assertEqual(str(raised.exception), f"{path}: cannot write: No such file or directory")

    def test_a_full_disk_is_one_error_naming_the_file(self):
        if not os.path.exists("/dev/full"):
            self.skipTest("no /dev/full here")
        # PATH.tmp a link to /dev/full: every write fails with ENOSPC at the flush.
        path = self.path("report.json")
        with open(path, "w", encoding="utf-8") as f:
            f.write("previous report\n")
        os.symlink("/dev/full", path + ".tmp")
        with self.assertRaises(EvalError) as raised:
            with atomic_text_output(path) as f:
                f.write("x" * 100000)
        self.assertEqual(str(raised.exception), f"{path}: cannot write: No space left on device")
        self.assertEqual(read(path), "previous report\n")
        self.assertFalse(os.path.lexists(path + ".tmp"))

    def test_the_report_and_the_plot_replace_the_previous_ones_whole(self):
        t, p, q = flight(seconds=2.0)
        write_tum(self.path("est.txt"), t, p, q)
        for name in ("r.json", "a.png"):
            with open(self.path(name), "w", encoding="utf-8") as f:
                f.write("previous\n")
        result = self.run_script("--est", self.path("est.txt"), "--gt", self.path("est.txt"),
                                 "--json", self.path("r.json"), "--plot", self.path("a.png"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(json.loads(read(self.path("r.json")))["plot"], self.path("a.png"))
        with open(self.path("a.png"), "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertFalse([name for name in os.listdir(self.dir) if name.endswith(".tmp")])


if __name__ == "__main__":
    unittest.main()
