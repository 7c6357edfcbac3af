"""scripts/fwslam_eval/benchmark.py (the tables of scripts/run_benchmark.sh):
stats.json figures, crashed runs, untracked spans, failure marks, table layout, results.json,
the links to each run's report.html, and run_benchmark.sh's argument errors."""

import json
import os
import subprocess
import unittest

import numpy as np

from eval_testing import PYTHON, SCRIPTS_DIR, EvalTestCase

from fwslam_eval import EvalError
from fwslam_eval import benchmark

BENCHMARK = os.path.join(SCRIPTS_DIR, "fwslam_eval", "benchmark.py")
RUN_BENCHMARK = os.path.join(SCRIPTS_DIR, "run_benchmark.sh")

# Tracking times of four frames as mono_fw's stats.json records them: the
# stabilizer charges "preprocess" to the frame it releases, so frame 0 has none.
FRAME_TIMES = [{"extract": 10.0, "track": 4.0},                       # 14 ms
               {"preprocess": 6.0, "extract": 9.0, "track": 5.0},     # 20 ms
               {"preprocess": 7.0, "extract": 10.0, "track": 15.0},   # 32 ms
               {"preprocess": 6.5, "extract": 11.0, "track": 4.5}]    # 22 ms


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def stats_json(frames, tracked, maps=1, inits=1, wall=10.0, times=None, skipped=0):
    """A stats.json in the layout src/app/run_stats.cc writes; `times` (one
    times_ms per frame) defaults to FRAME_TIMES repeated."""
    times = times or [FRAME_TIMES[i % len(FRAME_TIMES)] for i in range(frames)]
    per_frame = [{"index": i, "timestamp": i / 30, "state": "OK" if i < tracked else "LOST",
                  "tracked": i < tracked, "features": 900, "map_matches": 150, "flapping_hz": 12.0,
                  "rotation_prior": True, "map_keyframes": 5, "map_points": 400, "times_ms": t}
                 for i, t in enumerate(times)]
    summary = {"frames": frames + skipped, "sequence_frames": frames + skipped, "frames_processed": frames,
               "skipped_frames": skipped, "tracked_frames": tracked, "trajectory_poses": tracked,
               "tracked_fraction": tracked / frames, "initialization_frame": 2 if tracked else None,
               "initializations": inits, "maps": maps, "keyframes": 37, "map_points": 400,
               "median_ms": {"preprocess": 6.5, "extract": 10.0, "track": 4.75, "total": 21.0},
               "mapping_median_ms": {"total": 40.0}, "wall_s": wall, "fps": frames / wall,
               "interrupted": False, "stopped_by": None}
    return json.dumps({"version": 1, "settings": "camera.yaml", "vocabulary": "fw_orb_vocab.bin",
                       "sequence": "seq", "options": {"stabilizer": True, "enhancer": True, "max_frames": 0},
                       "summary": summary, "skipped": [{"index": 3, "reason": "unreadable"}] * skipped,
                       "frames": per_frame})


def run_stats(*args, **kwargs):
    return benchmark.summarize_stats(json.loads(stats_json(*args, **kwargs)))


class StatsTest(unittest.TestCase):
    def test_summary_and_stage_times(self):
        run = run_stats(4, 4, maps=2, inits=3, wall=0.2)
        self.assertEqual((run["frames"], run["tracked"], run["keyframes"], run["maps"],
                          run["initializations"], run["first_tracked"]), (4, 4, 37, 2, 3, 2))
        self.assertAlmostEqual(run["wall_s"], 0.2)
        self.assertAlmostEqual(run["tracked_fraction"], 1.0)
        self.assertFalse(run["failed"])
        # Per stage over the frames that recorded it.
        self.assertEqual(run["tracking_median_ms"], {"preprocess": 6.5, "extract": 10.0, "track": 4.75})
        self.assertEqual(run["tracking_mean_ms"], {"preprocess": 6.5, "extract": 10.0, "track": 7.125})
        self.assertEqual(run["mapping_median_ms"], {"total": 40.0})
        # Per frame: the median frame (14, 20, 22, 32 -> 21), not the sum of
        # the stage medians (21.25); FPS from the mean (22 ms).
        self.assertAlmostEqual(run["tracking_frame_median_ms"], 21.0)
        self.assertAlmostEqual(run["tracking_frame_mean_ms"], 22.0)
        self.assertAlmostEqual(run["tracking_fps"], 1000 / 22)
        self.assertAlmostEqual(run["wall_fps"], 20.0)

    def test_skipped_frames_are_not_frames_of_the_run(self):
        run = run_stats(10, 10, skipped=2, wall=1.0)
        self.assertEqual(run["frames"], 10)
        self.assertAlmostEqual(run["wall_fps"], 10.0)

    def test_failure_threshold(self):
        self.assertTrue(run_stats(100, 49)["failed"])
        self.assertFalse(run_stats(100, 50)["failed"])

    def test_other_json_is_one_line(self):
        with self.assertRaises(EvalError) as caught:
            benchmark.summarize_stats({"version": 1, "frames": []}, "out/FW-01/full/stats.json")
        self.assertEqual(str(caught.exception),
                         "out/FW-01/full/stats.json: not mono_fw's stats.json (missing 'summary')")


class ProcessTimesTest(EvalTestCase):
    def test_crash_message_before_the_times(self):
        path = self.path("time.txt")
        write(path, "bash: line 1: 42 Segmentation fault\n12.50 20.00 1.00\n")
        self.assertEqual(benchmark.read_process_times(path, 300),
                         {"process_wall_s": 12.5, "cpu_s": 21.0, "cpu_ms_per_frame": 70.0})

    def test_missing_file_is_no_figure(self):
        self.assertEqual(benchmark.read_process_times(self.path("none.txt"), 10), {})

    def test_garbage_is_one_line(self):
        path = self.path("time.txt")
        write(path, "killed\n")
        with self.assertRaises(EvalError) as caught:
            benchmark.read_process_times(path, 10)
        self.assertEqual(str(caught.exception), f"{path}: no 'REAL USER SYS' line")


class UntrackedSpansTest(unittest.TestCase):
    def test_gaps(self):
        times = [10.0 + i / 30 for i in range(10)]
        tracked = [times[i] for i in (0, 1, 2, 5, 6, 9)]
        self.assertEqual(benchmark.untracked_spans(times, tracked), [[3, 4], [7, 8]])

    def test_leading_and_trailing(self):
        times = [float(i) for i in range(6)]
        self.assertEqual(benchmark.untracked_spans(times, [2.0, 3.0]), [[0, 1], [4, 5]])
        self.assertEqual(benchmark.untracked_spans(times, []), [[0, 5]])
        self.assertEqual(benchmark.untracked_spans(times, times), [])

    def test_written_precision_still_matches(self):
        # TUM files carry the stamp with limited digits.
        self.assertEqual(benchmark.untracked_spans([1 / 3, 2 / 3], [0.333333333, 0.666666667]), [])


class ScaleDriftTest(unittest.TestCase):
    def test_constant_scale_is_one(self):
        ref = np.stack([np.arange(300) * 0.3, np.zeros(300), np.full(300, 25.0)], axis=1)
        profile = benchmark.scale_drift(0.02 * ref + 5.0, ref, window=60)
        self.assertEqual(len(profile), 5)
        for value in profile:
            self.assertAlmostEqual(value, 1.0, places=9)

    def test_shrinking_scale(self):
        # Steps shrink by 1 % per pose: windows of 100 show the decay relative
        # to the median step (pose 149's).
        n = 300
        ref = np.stack([np.arange(n) * 0.3, np.zeros(n), np.zeros(n)], axis=1)
        steps = 0.3 * 0.99 ** np.arange(n - 1)
        est = np.concatenate([[[0.0, 0.0, 0.0]], np.stack([np.cumsum(steps), np.zeros(n - 1),
                                                            np.zeros(n - 1)], axis=1)])
        profile = benchmark.scale_drift(est, ref, window=100)
        median = 0.3 * 0.99 ** 149
        expected = [0.3 * np.mean(0.99 ** np.arange(k, min(k + 100, n - 1))) / median for k in (0, 100, 200)]
        np.testing.assert_allclose(profile, expected, rtol=1e-9)
        self.assertGreater(profile[0], 1.6)
        self.assertLess(profile[-1], 0.6)

    def test_drift_note_names_the_run(self):
        flights = {"FW-02": {"runs": {"stab": {"scale_drift": [3.4, 1.0, 0.3]},
                                      "full": {"scale_drift": [1.01, 0.99, 1.0]}}}}
        self.assertEqual(benchmark.drift_notes(flights),
                         "scale drift:\n  FW-02 stabilizer only: local scale over the flight (per 60 poses, "
                         "1 = none) 3.40 1.00 0.30")


class TableTest(unittest.TestCase):
    def test_alignment(self):
        text = benchmark.format_table(["name", "value"], [["a", "1.00"], ["long name", "10.5"]])
        self.assertEqual(text.splitlines(), ["name       value",
                                             "---------  -----",
                                             "a           1.00",
                                             "long name   10.5"])

    def test_failed_run_is_x_with_its_tracked_share(self):
        run = run_stats(200, 62)
        run["ate_gt"] = {"rmse_m": 0.5}
        self.assertEqual(benchmark.ate_cell(run, "ate_gt"), "x (31%)")
        run = run_stats(200, 199)
        run["ate_gt"] = {"rmse_m": 0.01234}
        self.assertEqual(benchmark.ate_cell(run, "ate_gt"), "0.012 (100%)")
        run["ate_gps"] = None  # evaluation failed: no figure to show
        self.assertEqual(benchmark.ate_cell(run, "ate_gps"), "x (100%)")


class CollectTest(EvalTestCase):
    """A fake benchmark folder: one flight with three runs, one of them lost."""

    def setUp(self):
        super().setUp()
        seq = self.path("sequences/FW-01")
        meta = {"preset": "straight", "width": 640, "height": 360, "num_frames": 10,
                "duration_s": 0.3333, "path_length_m": 3.05, "jitter_enabled": 1}
        write(os.path.join(seq, "meta.json"), json.dumps(meta))
        write(os.path.join(seq, "times.txt"), "".join(f"{i / 30:.6f}\n" for i in range(10)))
        write(os.path.join(seq, "groundtruth.txt"),
              "".join(f"{i / 30:.6f} {0.3 * i} 0 25 0 0 0 1\n" for i in range(10)))
        write(self.path("FW-01/stabilize/stabilization.json"), json.dumps(
            {"psnr": {"before_db": 21.5, "after_db": 25.8, "gain_percent": 20.0}}))
        # Six frames of 20 ms and four of 32.5 ms: median 20 ms, mean 25 ms.
        times = [{"preprocess": 5.0, "extract": 10.0, "track": 5.0}] * 6 + \
                [{"preprocess": 7.5, "extract": 10.0, "track": 15.0}] * 4
        for mode, tracked, rmse in (("none", 3, 0.9), ("stab", 10, 0.05), ("full", 10, 0.025)):
            d = self.path(f"FW-01/{mode}")
            write(os.path.join(d, "stats.json"), stats_json(10, tracked, wall=0.5, times=times))
            write(os.path.join(d, "time.txt"), "0.61 0.75 0.05\n")
            write(os.path.join(d, "CameraTrajectory.txt"),
                  "".join(f"{i / 30:.6f} {0.01 * i} 0 0 0 0 0 1\n" for i in range(10 - tracked, 10)))
            for ref in ("gt", "gps"):
                write(os.path.join(d, f"ate_{ref}.json"), json.dumps(
                    {"ate_m": {"rmse": rmse * (2 if ref == "gps" else 1)}, "scale": 1.5,
                     "pairs": tracked, "coverage": tracked / 10}))

    def test_results_and_tables(self):
        result = subprocess.run([PYTHON, BENCHMARK, "paper", "--out", self.dir, "--flights", "FW-01",
                                 "--info", "load_average_start=3.1"],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(self.path("results.json"), encoding="utf-8") as f:
            results = json.load(f)
        self.assertEqual(results["info"], {"load_average_start": "3.1"})
        flight = results["flights"]["FW-01"]
        self.assertEqual(flight["psnr"], {"raw_db": 21.5, "stabilized_db": 25.8, "gain_percent": 20.0})
        none = flight["runs"]["none"]
        self.assertTrue(none["failed"])
        self.assertEqual(none["untracked_frames"], [[0, 6]])
        self.assertEqual(flight["runs"]["full"]["ate_gt"]["rmse_m"], 0.025)
        self.assertEqual(len(flight["runs"]["full"]["scale_drift"]), 1)
        self.assertAlmostEqual(flight["runs"]["full"]["scale_drift"][0], 1.0)
        self.assertNotIn("scale drift", result.stdout)
        lines = result.stdout.splitlines()
        self.assertIn("FW-01       21.50       25.80   +20.0", lines)
        row = next(line for line in lines if line.startswith("FW-01") and "x (30%)" in line)
        self.assertEqual(row.split(), ["FW-01", "3.0", "x", "(30%)", "0.050", "(100%)", "0.025", "(100%)",
                                       "x", "(30%)", "0.100", "(100%)", "0.050", "(100%)"])
        fps_row = next(line for line in lines if line.startswith("FW-01") and "80.0" in line.split()[-1:])
        # median 20 ms, mean 25 ms -> 40 FPS, 10 frames in 0.5 s -> 20 FPS.
        # CPU: 0.75 + 0.05 s for 10 frames.
        self.assertEqual(fps_row.split(), ["FW-01", "20.0", "25.0", "40.0", "20.0", "0.5", "0.3", "80.0"])
        self.assertAlmostEqual(flight["runs"]["full"]["cpu_s"], 0.8)
        self.assertAlmostEqual(flight["runs"]["full"]["process_wall_s"], 0.61)

    def test_summary_links_each_runs_report(self):
        write(self.path("FW-01/full/report.html"), "<html>full</html>")
        write(self.path("FW-01/stab/report.html"), "<html>stab</html>")
        result = subprocess.run([PYTHON, BENCHMARK, "paper", "--out", self.dir, "--flights", "FW-01"],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        lines = result.stdout.splitlines()
        self.assertIn("Reports (each run's report.html):", lines)
        self.assertIn(f"  FW-01 full: file://{self.path('FW-01/full/report.html')}", lines)
        self.assertIn(f"  FW-01 stab: file://{self.path('FW-01/stab/report.html')}", lines)
        self.assertIn("  FW-01 none: no report.html", lines)
        # Without --out, run_benchmark.sh has them copied out of its temporary folder.
        copies = self.path("copies")
        result = subprocess.run([PYTHON, BENCHMARK, "paper", "--out", self.dir, "--flights", "FW-01",
                                 "--copy-reports", copies], capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(f"  FW-01 full: file://{os.path.join(copies, 'FW-01_full.html')}", result.stdout.splitlines())
        with open(os.path.join(copies, "FW-01_stab.html"), encoding="utf-8") as f:
            self.assertEqual(f.read(), "<html>stab</html>")

    def test_bar_table_beside_orbslam3(self):
        result = subprocess.run([PYTHON, BENCHMARK, "bar", "--out", self.dir, "--flights", "FW-01",
                                 "--modes", "full"], capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        lines = result.stdout.splitlines()
        row = next(line for line in lines if line.startswith("FW-01"))
        self.assertEqual(row.split(), ["FW-01", "3.0", "100.0", "1", "/", "1", "0.025", "20.0", "0.5", "0.3",
                                       "0.8"])
        self.assertTrue(any(line.startswith("ORB-SLAM3 bar, clean") and "99.4-99.7" in line for line in lines))
        self.assertTrue(os.path.exists(self.path("results_bar.json")))

    def test_crashed_run_is_a_cell_not_the_end_of_the_table(self):
        os.remove(self.path("FW-01/stab/stats.json"))
        write(self.path("FW-01/stab/exit_status"), "139\n")
        result = subprocess.run([PYTHON, BENCHMARK, "paper", "--out", self.dir, "--flights", "FW-01"],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        path = os.path.join(self.dir, "FW-01", "stab", "stats.json")
        self.assertEqual(result.stderr, f"benchmark.py: warning: {path}: missing (the run crashed, "
                                        "exit status 139)\n")
        row = next(line for line in result.stdout.splitlines() if line.startswith("FW-01") and "x (30%)" in line)
        self.assertEqual(row.split(), ["FW-01", "3.0", "x", "(30%)", "x", "(crashed)", "0.025", "(100%)",
                                       "x", "(30%)", "x", "(crashed)", "0.050", "(100%)"])
        with open(self.path("results.json"), encoding="utf-8") as f:
            flight = json.load(f)["flights"]["FW-01"]
        self.assertEqual(flight["crashed"], ["stab"])
        self.assertNotIn("stab", flight["runs"])

    def test_crashed_bar_run(self):
        os.remove(self.path("FW-01/full/stats.json"))
        result = subprocess.run([PYTHON, BENCHMARK, "bar", "--out", self.dir, "--flights", "FW-01",
                                 "--modes", "full"], capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        row = next(line for line in result.stdout.splitlines() if line.startswith("FW-01"))
        self.assertEqual(row.split(), ["FW-01", "3.0", "x", "(crashed)"] + ["-"] * 6)

    def test_missing_sequence_is_one_line(self):
        result = subprocess.run([PYTHON, BENCHMARK, "paper", "--out", self.dir, "--flights", "FW-09"],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 2)
        path = os.path.join(self.dir, "sequences", "FW-09", "meta.json")
        self.assertEqual(result.stderr, f"benchmark.py: {path}: cannot read: No such file or directory\n")


class RunBenchmarkArgumentsTest(unittest.TestCase):
    """Argument errors come before any build or rendering."""

    def run_script(self, *args):
        return subprocess.run(["bash", RUN_BENCHMARK] + list(args), capture_output=True, text=True,
                              check=False)

    def test_unknown_argument(self):
        result = self.run_script("--fast")
        self.assertEqual(result.returncode, 2)
        self.assertTrue(result.stderr.startswith("run_benchmark.sh: unknown argument '--fast'; usage:"),
                        result.stderr)

    def test_full_and_bar_exclude_each_other(self):
        result = self.run_script("--full", "--orbslam3-bar")
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stderr, "run_benchmark.sh: --full and --orbslam3-bar exclude each other\n")


if __name__ == "__main__":
    unittest.main()
