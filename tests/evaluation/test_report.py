"""scripts/report.py (report.html of a mono_fw run) on a made-up run folder:
every section's plot is an embedded PNG that decodes, the ATE appears with a
reference, a missing reference or short run gives notes instead of broken
plots, and bad input is one line with exit status 2. (The report of a real
run, opened in Chromium, is the CTest viewer_browser.)"""

import base64
import json
import os
import re
import subprocess
import unittest

import numpy as np

from eval_testing import PYTHON, SCRIPTS_DIR, EvalTestCase, flight, write_tum

REPORT = os.path.join(SCRIPTS_DIR, "report.py")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
PLOTS = ["trajectory", "error", "timeline", "features", "flapping", "correction", "spectrum", "psnr",
         "frame-pairs", "stage-times", "mapping"]


def frames(n, fps=30.0):
    """Per-frame records in the layout src/app/run_stats.cc writes: an 8 Hz
    flapping rotation the stabilizer halves, a relocalization at frame 40."""
    out = []
    for i in range(n):
        pitch = 2.0 * np.sin(2 * np.pi * 8.0 * i / fps)
        out.append({
            "index": i, "timestamp": 100 + i / fps, "state": "OK" if i >= 3 else "NOT_INITIALIZED",
            "tracked": i >= 3, "map": 0 if i >= 3 else None, "pose_source": "map" if i >= 3 else None,
            "relocalized": i == 40, "features": 1000, "map_matches": 200, "flapping_hz": 8.0,
            "rotation_prior": True, "map_keyframes": 5, "map_points": 400, "scale_check": None,
            "times_ms": {"extract": 10.0, "track": 4.0, "preprocess": 6.0},
            "front_end": {"correction_deg": [pitch, 0.1, 0.0], "cutoff_hz": 11.0,
                          "rotation_deg": {"raw": [pitch, 0.0, 0.0], "stabilized": [0.5 * pitch, 0.0, 0.0]},
                          "psnr_db": {"raw": 20.0, "stabilized": 25.0} if i % 5 == 0 and i else None}})
    return out


class ReportTest(EvalTestCase):
    def make_run(self, n=120, pairs=True):
        run = self.path("run")
        os.makedirs(os.path.join(run, "report_frames"))
        t, p, q = flight(seconds=n / 30.0, start_s=100.0)
        write_tum(self.path("groundtruth.txt"), t, p, q)
        # The estimate: the truth at a third of the scale, turned 90 degrees, shifted.
        write_tum(os.path.join(run, "CameraTrajectory.txt"), t[3:], 0.33 * p[3:, [1, 0, 2]] * np.array([1, -1, 1]) + 5.0, q[3:])
        pair_list = []
        if pairs:
            jpeg = base64.b64decode("/9j/4AAQSkZJRgABAQAAAQABAAD/2wBDAAgGBgcGBQgHBwcJCQgKDBQNDAsLDBkSEw8UHRofHh0aHBwg"
                                    "JC4nICIsIxwcKDcpLDAxNDQ0Hyc5PTgyPC4zNDL/wAALCAABAAEBAREA/8QAFAABAAAAAAAAAAAAAAAAAAAACf/"
                                    "EABQQAQAAAAAAAAAAAAAAAAAAAAD/2gAIAQEAAD8AKp//2Q==")
            for kind in ("raw", "front_end"):
                with open(os.path.join(run, "report_frames", f"000060_{kind}.jpg"), "wb") as f:
                    f.write(jpeg)
            pair_list = [{"index": 60, "raw": "report_frames/000060_raw.jpg",
                          "front_end": "report_frames/000060_front_end.jpg"}]
        stats = {"version": 1, "sequence": "made up", "options": {"stabilizer": True},
                 "summary": {"frames": n, "skipped_frames": 0, "trajectory_poses": n - 3,
                             "tracked_fraction": (n - 3) / n, "initialization_frame": 3, "maps": 1,
                             "keyframes": 10, "map_points": 400, "loops": 1, "fps": 40.0, "wall_s": n / 40.0,
                             "camera_fps": 30.0, "realtime": False, "stopped_by": None,
                             "loop_events": [{"timestamp": 102.5}], "mapping_total_ms": [40.0, 55.0, 38.0]},
                 "frames": frames(n), "front_end": {"psnr_every": 5, "crop_fraction": 0.6},
                 "frame_pairs": pair_list}
        with open(os.path.join(run, "stats.json"), "w", encoding="utf-8") as f:
            json.dump(stats, f)
        return run

    def report(self, *args):
        result = subprocess.run([PYTHON, REPORT] + list(args), capture_output=True, text=True, check=False)
        return result

    def test_every_plot_is_an_embedded_image(self):
        run = self.make_run()
        result = self.report(run, "--gt", self.path("groundtruth.txt"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stderr, "")
        with open(os.path.join(run, "report.html"), encoding="utf-8") as f:
            page = f.read()
        for plot in PLOTS:
            block = re.search(f'id="plot-{plot}"(.*?)</(figure|div)>', page, re.S)
            self.assertIsNotNone(block, plot)
            images = re.findall(r'src="data:image/(png|jpeg);base64,([^"]+)"', block.group(1))
            self.assertGreater(len(images), 0, plot)
            for kind, data in images:
                head = base64.b64decode(data)[:8]
                self.assertTrue(head == PNG_MAGIC if kind == "png" else head.startswith(b"\xff\xd8"), plot)
        self.assertNotIn('class="missing"', page)
        self.assertNotIn("src=\"http", page, "self-contained: nothing loaded from elsewhere")
        # Sim(3) alignment undoes the third scale: the ATE is ~0.
        ate = re.search(r"ATE vs ground truth \(Sim\(3\)\)</th><td>RMSE ([0-9.]+) m", page)
        self.assertIsNotNone(ate)
        self.assertLess(float(ate.group(1)), 1e-3)
        self.assertIn("The run <b>kept up with</b> the camera", page)

    def test_without_reference_the_error_is_a_note(self):
        run = self.make_run(pairs=False)
        result = self.report(run, "--out", self.path("other.html"))
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(self.path("other.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertIn('<p class="missing" id="plot-error">no reference given', page)
        self.assertIn('<p class="missing" id="plot-frame-pairs">', page)
        self.assertIn('id="plot-trajectory"><img', page)
        self.assertFalse(os.path.exists(os.path.join(run, "report.html")))

    def test_bad_input_is_one_line(self):
        result = self.report(self.path("nothing"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stderr, f"report.py: {self.path('nothing')}/stats.json: not found "
                                        "(not a mono_fw output folder?)\n")
        os.makedirs(self.path("bad"))
        with open(self.path("bad/stats.json"), "w", encoding="utf-8") as f:
            f.write("{not json")
        result = self.report(self.path("bad"))
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
        self.assertIn("bad/stats.json: cannot read", result.stderr)


if __name__ == "__main__":
    unittest.main()
