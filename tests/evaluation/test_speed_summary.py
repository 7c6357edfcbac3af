"""scripts/fwslam_eval/speed_summary.py (the table of scripts/benchmark_slam.sh):
runs grouped into cases, medians and ranges, the keeps-up count, per-core lines,
and its input errors; benchmark_slam.sh's argument errors."""

import json
import os
import subprocess
import unittest

from eval_testing import PYTHON, SCRIPTS_DIR, EvalTestCase

SPEED_SUMMARY = os.path.join(SCRIPTS_DIR, "fwslam_eval", "speed_summary.py")
BENCHMARK_SLAM = os.path.join(SCRIPTS_DIR, "benchmark_slam.sh")


def bench_json(wall_fps, keyframes, last_late_ms=None, nice=0, width=1920):
    """A run as fw_bench_slam --json writes it (the fields the summary reads)."""
    lateness = None if last_late_ms is None else {"median": 1.0, "max": last_late_ms + 10.0,
                                                  "last": last_late_ms, "frames_over_a_period": 3}
    return {"width": width, "height": width * 9 // 16, "features": 2000, "frames": 600,
            "realtime": last_late_ms is not None, "background_nice": nice, "wall_fps": wall_fps,
            "call_median_ms": 25.0, "process_cpu_ms_per_frame": 2000.0 / wall_fps,
            "cpu_ms_per_frame_by_thread": {"caller": 6.0, "fw_mapping": 12.0},
            "lateness_ms": lateness, "keyframes_mapped": keyframes, "tracked": 597}


class SpeedSummaryTest(EvalTestCase):
    def setUp(self):
        super().setUp()
        self.runs = self.dir

    def add_run(self, name, run, ate_m):
        with open(os.path.join(self.runs, name + ".json"), "w") as f:
            json.dump(run, f)
        with open(os.path.join(self.runs, "ate_" + name + ".json"), "w") as f:
            json.dump({"ate_m": {"rmse": ate_m}}, f)

    def summarize(self, *extra):
        out = os.path.join(self.runs, "summary.out.json")
        result = subprocess.run([PYTHON, SPEED_SUMMARY, "--runs", self.runs, "--json", out, *extra],
                                capture_output=True, text=True)
        rows = None
        if result.returncode == 0:
            with open(out) as f:
                rows = json.load(f)
        return result, rows

    def test_cases_medians_ranges_and_keeps_up(self):
        self.add_run("1080_realtime_nice0_1", bench_json(28.0, 110, last_late_ms=1500.0), 0.050)
        self.add_run("1080_realtime_nice0_2", bench_json(29.0, 120, last_late_ms=400.0), 0.060)
        self.add_run("1080_realtime_nice0_3", bench_json(30.0, 130, last_late_ms=0.0), 0.040)
        self.add_run("1080_unpaced", bench_json(29.5, 108), 0.048)
        result, rows = self.summarize()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(sorted(rows), ["1080_realtime_nice0", "1080_unpaced"])
        paced = rows["1080_realtime_nice0"]
        self.assertEqual(len(paced["runs"]), 3)
        self.assertEqual(paced["summary"]["wall_fps"], {"median": 29.0, "min": 28.0, "max": 30.0})
        self.assertEqual(paced["summary"]["keyframes"]["median"], 120)
        self.assertAlmostEqual(paced["summary"]["ate_m"]["median"], 0.050)
        self.assertEqual(paced["summary"]["mapping_cpu_ms_per_frame"]["median"], 12.0)
        # Last frame under a second late: two of the three kept up.
        self.assertEqual(paced["keeps_up"], 2)
        self.assertIn("2 of 3", result.stdout)
        self.assertIn("29.0 (28.0-30.0)", result.stdout)
        unpaced = rows["1080_unpaced"]
        self.assertIsNone(unpaced["keeps_up"])
        self.assertIsNone(unpaced["summary"]["last_late_ms"])

    def test_core_lines(self):
        self.add_run("480_unpaced", bench_json(100.0, 40, width=640), 0.03)
        cores = os.path.join(self.runs, "cores.txt")
        with open(cores, "w") as f:
            f.write("0 1920x1080  nFeatures=2000 no mask  keypoints=2000  median=24.20 ms  p90=25.19 ms\n")
            f.write("1 1920x1080  nFeatures=2000 no mask  keypoints=2000  median=17.07 ms  p90=17.39 ms\n")
        result, _ = self.summarize("--cores", cores)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("core 0: ORB extraction 1920x1080 one thread 24.20 ms", result.stdout)
        self.assertIn("core 1: ORB extraction 1920x1080 one thread 17.07 ms", result.stdout)

    def test_input_errors_name_the_file(self):
        result, _ = self.summarize()
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("no fw_bench_slam runs", result.stderr)
        with open(os.path.join(self.runs, "1080_unpaced.json"), "w") as f:
            f.write("{truncated")
        result, _ = self.summarize()
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("1080_unpaced.json: cannot read", result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
        self.add_run("1080_unpaced", bench_json(29.5, 108), 0.048)
        with open(os.path.join(self.runs, "ate_1080_unpaced.json"), "w") as f:
            f.write("")
        result, _ = self.summarize()
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("ate_1080_unpaced.json: cannot read", result.stderr)
        # A run the script could not score has no ATE file: its ATE is left out.
        os.remove(os.path.join(self.runs, "ate_1080_unpaced.json"))
        result, rows = self.summarize()
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIsNone(rows["1080_unpaced"]["summary"]["ate_m"])


class BenchmarkSlamArgumentsTest(unittest.TestCase):
    def run_script(self, *args):
        return subprocess.run(["bash", BENCHMARK_SLAM, *args], capture_output=True, text=True)

    def test_bad_arguments_exit_2_before_building(self):
        for args, message in [(["--runs", "0"], "--runs needs a positive integer, got '0'"),
                              (["--seconds", "abc"], "--seconds needs a positive integer, got 'abc'"),
                              (["--bogus"], "unknown argument '--bogus'")]:
            result = self.run_script(*args)
            self.assertEqual(result.returncode, 2, args)
            self.assertIn(message, result.stderr)


if __name__ == "__main__":
    unittest.main()
