"""Tables of scripts/run_benchmark.sh: reads what the benchmark left in its
output folder (fw_synth sequences, fw_stabilize reports, SLAM runs and
evaluate_ate.py results) and prints the paper's Tables III, IV and VI, or the
ORB-SLAM3 comparison ("the bar", issue 3), and writes results.json.

  benchmark.py paper --out DIR --flights FW-01,FW-02,... [--modes none,stab,full]
  benchmark.py bar   --out DIR --flights straight,circle,...

Layout under DIR (written by run_benchmark.sh):
  sequences/FLIGHT/            fw_synth output (meta.json, times.txt, ...)
  FLIGHT/stabilize/stabilization.json
  FLIGHT/MODE/stats.json       mono_fw's figures (summary and per frame)
  FLIGHT/MODE/exit_status      mono_fw's exit status
  FLIGHT/MODE/CameraTrajectory.txt
  FLIGHT/MODE/time.txt         bash `time` of the run: wall, user, system s
  FLIGHT/MODE/ate_gt.json, ate_gps.json
  FLIGHT/MODE/report.html      mono_fw's report of the run (linked from the summary)

A run counts as failed (the paper's 'x') when it tracked fewer than
TRACKING_FAILED_BELOW of the frames in its final map.
"""

import argparse
import json
import os
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np  # noqa: E402

from fwslam_eval import EvalError  # noqa: E402
from fwslam_eval.association import associate  # noqa: E402
from fwslam_eval.atomic_file import atomic_text_output  # noqa: E402
from fwslam_eval.trajectory_io import read_tum  # noqa: E402

PROGRAM = "benchmark.py"
# Below this fraction of frames tracked in the final map a run is a failure
# ('x' in Table IV): less than half a flight is not a trajectory to score.
TRACKING_FAILED_BELOW = 0.5
# Scale drift: windows of 60 paired poses (2 s at 30 fps); a drift outside
# [1 - SCALE_DRIFT_NOTE, 1 + SCALE_DRIFT_NOTE] gets a note under the table.
SCALE_WINDOW_POSES = 60
SCALE_DRIFT_NOTE = 0.2
SCALE_MAX_DT_S = 0.01  # ground truth has every frame's stamp
# Front-end modes of Table IV, in column order: (key, column title).
MODES = (("none", "no preprocessing"), ("stab", "stabilizer only"), ("full", "stabilizer+enhancer"))
MODE_TITLES = dict(MODES)
# Tracking stages that make up one frame's tracking time (stats.json times_ms, Tracking).
TRACKING_STAGES = ("preprocess", "extract", "track")

# ORB-SLAM3 v1.0 on this machine, 1280x720 rendered flights with 2000 features
# (issue 3, "The bar we measure against").
ORBSLAM3_BAR = {
    "clean": {"tracked_percent": "99.4-99.7", "maps_inits": "1 map", "ate_m": "0.04-0.07",
              "median_tracking_ms": "27", "processing_s": "21-23"},
    "jittered": {"tracked_percent": "8-58", "maps_inits": "3-17 re-inits",
                 "ate_m": "x (segfaults saving)", "median_tracking_ms": "-", "processing_s": "-"},
}

def summarize_stats(stats: dict, name: str = "stats.json") -> dict:
    """mono_fw's stats.json -> the run's figures: counts from its summary,
    tracking time per frame (median and mean of the per-frame sum of
    TRACKING_STAGES) and per stage, failure flag and FPS."""
    try:
        summary, frames = stats["summary"], stats["frames"]
        times = [frame["times_ms"] for frame in frames]
        run = {
            "frames": summary["frames"] - summary["skipped_frames"], "tracked": summary["trajectory_poses"],
            "tracked_fraction": summary["tracked_fraction"], "keyframes": summary["keyframes"],
            "maps": summary["maps"], "initializations": summary["initializations"],
            "first_tracked": summary["initialization_frame"], "wall_s": summary["wall_s"],
            "interrupted": summary["interrupted"],
            "mapping_median_ms": dict(summary["mapping_median_ms"]),
        }
    except (KeyError, TypeError) as e:
        raise EvalError(f"{name}: not mono_fw's stats.json (missing {e})") from None
    run["failed"] = run["tracked_fraction"] < TRACKING_FAILED_BELOW
    # Per stage over the frames that recorded it (the stabilizer charges its
    # time to the frame it releases), like the summary's median_ms.
    recorded = {s: [t[s] for t in times if s in t] for s in TRACKING_STAGES}
    run["tracking_median_ms"] = {s: _median(v) for s, v in recorded.items() if v}
    run["tracking_mean_ms"] = {s: _mean(v) for s, v in recorded.items() if v}
    per_frame = [sum(t.get(s, 0.0) for s in TRACKING_STAGES) for t in times]
    run["tracking_frame_median_ms"] = _median(per_frame)
    run["tracking_frame_mean_ms"] = _mean(per_frame)
    mean_ms = run["tracking_frame_mean_ms"]
    run["tracking_fps"] = 1000.0 / mean_ms if mean_ms > 0 else None
    run["wall_fps"] = run["frames"] / run["wall_s"] if run["wall_s"] > 0 else None
    return run


def _median(values):
    return float(np.median(values)) if values else 0.0


def _mean(values):
    return float(np.mean(values)) if values else 0.0


def read_json(path: str) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except OSError as e:
        raise EvalError(f"{path}: cannot read: {e.strerror}") from None
    except ValueError as e:
        raise EvalError(f"{path}: not valid JSON: {e}") from None


def read_run(run_dir: str) -> dict:
    """One SLAM run's figures from stats.json (mono_fw's) and time.txt; a run
    that left no stats.json crashed (its exit status is in exit_status)."""
    path = os.path.join(run_dir, "stats.json")
    if not os.path.exists(path):
        status = os.path.join(run_dir, "exit_status")
        code = ""
        if os.path.exists(status):
            with open(status, encoding="utf-8") as f:
                code = f", exit status {f.read().strip()}"
        raise EvalError(f"{path}: missing (the run crashed{code})")
    run = summarize_stats(read_json(path), path)
    run.update(read_process_times(os.path.join(run_dir, "time.txt"), run["frames"]))
    return run


def read_process_times(path: str, frames: int) -> dict:
    """bash `time` output 'REAL USER SYS' (s) -> the process's CPU time; empty
    when the file is missing. CPU time per frame hardly depends on the load of
    a shared machine, unlike wall time."""
    if not os.path.exists(path):
        return {}
    with open(path, encoding="utf-8") as f:
        lines = [line.split() for line in f if line.strip()]
    for fields in reversed(lines):
        try:
            real, user, system = (float(v) for v in fields)
        except ValueError:
            continue
        return {"process_wall_s": real, "cpu_s": user + system,
                "cpu_ms_per_frame": 1000.0 * (user + system) / frames if frames else None}
    raise EvalError(f"{path}: no 'REAL USER SYS' line")


def read_ate(path: str):
    """ATE RMSE (m) and scale from an evaluate_ate.py --json file; None when missing."""
    if not os.path.exists(path):
        return None
    r = read_json(path)
    return {"rmse_m": r["ate_m"]["rmse"], "scale": r["scale"], "pairs": r["pairs"],
            "coverage": r["coverage"]}


def read_timestamps(path: str):
    """First column of a times.txt or TUM file (comments and blank lines skipped)."""
    stamps = []
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                fields = line.split()
                if fields and not fields[0].startswith("#"):
                    stamps.append(float(fields[0]))
    except OSError as e:
        raise EvalError(f"{path}: cannot read: {e.strerror}") from None
    return stamps


def untracked_spans(frame_times, tracked_times, tolerance_s=1e-6):
    """Frame index ranges [first, last] with no pose in the trajectory."""
    tracked = sorted(tracked_times)
    spans, start, j = [], None, 0
    for i, t in enumerate(frame_times):
        while j < len(tracked) and tracked[j] < t - tolerance_s:
            j += 1
        has_pose = j < len(tracked) and abs(tracked[j] - t) <= tolerance_s
        if not has_pose and start is None:
            start = i
        if has_pose and start is not None:
            spans.append([start, i - 1])
            start = None
    if start is not None:
        spans.append([start, len(frame_times) - 1])
    return spans


def scale_drift(est_p, ref_p, window: int = SCALE_WINDOW_POSES):
    """Local scale of a monocular trajectory along the flight: for consecutive
    windows of `window` paired poses, the estimate's path length over the
    reference's, relative to the median over all steps (1 = no drift). A
    trajectory whose scale shrinks or grows in one map shows up here long
    before its ATE says why."""
    est_step = np.linalg.norm(np.diff(est_p, axis=0), axis=1)
    ref_step = np.linalg.norm(np.diff(ref_p, axis=0), axis=1)
    moving = ref_step > 0
    if not np.any(moving):
        return []
    typical = float(np.median(est_step[moving] / ref_step[moving]))
    if typical <= 0:
        return []
    profile = []
    for k in range(0, len(ref_step), window):
        ref_len = float(np.sum(ref_step[k:k + window]))
        if ref_len > 0:
            profile.append(float(np.sum(est_step[k:k + window])) / ref_len / typical)
    return profile


def trajectory_scale_drift(est_path: str, ref_path: str):
    """scale_drift of a TUM estimate against a TUM reference (None without pairs)."""
    est, ref = read_tum(est_path), read_tum(ref_path)
    assoc = associate(est, ref, SCALE_MAX_DT_S)
    if len(assoc) < 2:
        return None
    return scale_drift(est.p[assoc.est_index], assoc.ref_p)


def format_table(header, rows) -> str:
    """Left-aligned first column, right-aligned others, two spaces apart."""
    cells = [list(map(str, header))] + [list(map(str, r)) for r in rows]
    widths = [max(len(row[k]) for row in cells) for k in range(len(header))]
    lines = []
    for n, row in enumerate(cells):
        parts = [row[0].ljust(widths[0])] + [c.rjust(w) for c, w in zip(row[1:], widths[1:])]
        lines.append("  ".join(parts).rstrip())
        if n == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _num(value, fmt):
    return "-" if value is None else format(value, fmt)


def ate_cell(run: dict, key: str) -> str:
    """ATE RMSE with the tracked percentage, or 'x' for a failed run."""
    if run is None:
        return "-"
    if run["failed"] or run.get(key) is None:
        return f"x ({100 * run['tracked_fraction']:.0f}%)"
    return f"{run[key]['rmse_m']:.3f} ({100 * run['tracked_fraction']:.0f}%)"


def table_iii(flights: dict) -> str:
    rows = []
    for name, f in flights.items():
        p = f.get("psnr")
        if p:
            rows.append([name, f"{p['raw_db']:.2f}", f"{p['stabilized_db']:.2f}", f"{p['gain_percent']:+.1f}"])
    return "Table III: mean inter-frame PSNR (dB), raw vs stabilized\n" + format_table(
        ["Trajectory", "raw", "stabilized", "gain %"], rows)


def table_iv(flights: dict, modes) -> str:
    header = ["Trajectory", "length m"]
    for ref in ("gt", "gps"):
        header += [f"{MODE_TITLES[m]} vs {ref}" for m in modes]
    rows = []
    for name, f in flights.items():
        row = [name, _num(f.get("path_length_m"), ".1f")]
        for ref in ("gt", "gps"):
            row += ["x (crashed)" if m in f.get("crashed", ()) else ate_cell(f["runs"].get(m), f"ate_{ref}")
                    for m in modes]
        rows.append(row)
    return (f"Table IV: ATE RMSE (m, Sim(3)-aligned) and tracked frames; 'x' = fewer than "
            f"{100 * TRACKING_FAILED_BELOW:.0f}% of the frames tracked in the final map\n"
            + format_table(header, rows))


def drift_notes(flights: dict) -> str:
    """One line per run whose local scale left 1 +- SCALE_DRIFT_NOTE."""
    lines = []
    for name, f in flights.items():
        for mode, r in f["runs"].items():
            d = r.get("scale_drift")
            if d and (min(d) < 1 - SCALE_DRIFT_NOTE or max(d) > 1 + SCALE_DRIFT_NOTE):
                lines.append(f"  {name} {MODE_TITLES[mode]}: local scale over the flight (per "
                             f"{SCALE_WINDOW_POSES} poses, 1 = none) " + " ".join(f"{v:.2f}" for v in d))
    return ("scale drift:\n" + "\n".join(lines)) if lines else ""


def table_vi(flights: dict, mode: str) -> str:
    header = ["Trajectory", "track ms median", "track ms mean", "tracking FPS", "wall FPS", "wall s",
              "flight s", "CPU ms/frame"]
    rows = []
    for name, f in flights.items():
        r = f["runs"].get(mode)
        if r is None:
            continue
        rows.append([name, f"{r['tracking_frame_median_ms']:.1f}", f"{r['tracking_frame_mean_ms']:.1f}",
                     _num(r["tracking_fps"], ".1f"), _num(r["wall_fps"], ".1f"), f"{r['wall_s']:.1f}",
                     _num(f.get("duration_s"), ".1f"), _num(r.get("cpu_ms_per_frame"), ".1f")])
    return (f"Table VI: FPS of FW-ORB-SLAM ({MODE_TITLES[mode]}); tracking FPS from the run's own "
            f"timers (1000 / mean preprocess+extract+track ms), wall FPS = frames / run time,\n"
            f"CPU ms/frame = the process's user+system time (all threads) per frame\n"
            + format_table(header, rows))


def bar_table(flights: dict) -> str:
    header = ["Flight", "length m", "tracked %", "maps / inits", "ATE m", "median track ms",
              "processing s", "flight s", "CPU s"]
    rows = []
    for name, f in flights.items():
        r = f["runs"].get("full")
        if r is None:
            missing = "x (crashed)" if "full" in f.get("crashed", ()) else "-"
            rows.append([name, _num(f.get("path_length_m"), ".1f"), missing] + ["-"] * 6)
            continue
        ate = "x" if r["failed"] or r.get("ate_gt") is None else f"{r['ate_gt']['rmse_m']:.3f}"
        rows.append([name, _num(f.get("path_length_m"), ".1f"), f"{100 * r['tracked_fraction']:.1f}",
                     f"{r['maps']} / {r['initializations']}", ate, f"{r['tracking_frame_median_ms']:.1f}",
                     f"{r['wall_s']:.1f}", _num(f.get("duration_s"), ".1f"), _num(r.get("cpu_s"), ".1f")])
    for kind, bar in ORBSLAM3_BAR.items():
        rows.append([f"ORB-SLAM3 bar, {kind}", "-", bar["tracked_percent"], bar["maps_inits"], bar["ate_m"],
                     bar["median_tracking_ms"], bar["processing_s"], "17.8", "-"])
    return ("ORB-SLAM3 comparison (1280x720, 2000 features; ATE RMSE Sim(3)-aligned to groundtruth.txt;\n"
            "processing s = the SLAM run's wall time; 'x' = fewer than "
            f"{100 * TRACKING_FAILED_BELOW:.0f}% of the frames tracked in the final map)\n"
            + format_table(header, rows))


def collect_flight(out_dir: str, name: str, modes) -> dict:
    """Everything measured on one flight."""
    seq = os.path.join(out_dir, "sequences", name)
    meta = read_json(os.path.join(seq, "meta.json"))
    flight = {"preset": meta.get("preset"), "path_length_m": meta.get("path_length_m"),
              "duration_s": meta.get("duration_s"), "frames": meta.get("num_frames"),
              "size": [meta.get("width"), meta.get("height")], "jitter": bool(meta.get("jitter_enabled")),
              "psnr": None, "runs": {}, "crashed": []}
    stab = os.path.join(out_dir, name, "stabilize", "stabilization.json")
    if os.path.exists(stab):
        p = read_json(stab)["psnr"]
        flight["psnr"] = {"raw_db": p["before_db"], "stabilized_db": p["after_db"],
                          "gain_percent": p["gain_percent"]}
    frame_times = read_timestamps(os.path.join(seq, "times.txt"))
    for mode in modes:
        run_dir = os.path.join(out_dir, name, mode)
        if not os.path.isdir(run_dir):
            continue
        try:
            run = read_run(run_dir)
        except EvalError as e:
            # One crashed run is a figure of the table ('crashed'), not the end of it.
            print(f"{PROGRAM}: warning: {e}", file=sys.stderr)
            flight["crashed"].append(mode)
            continue
        run["ate_gt"] = read_ate(os.path.join(run_dir, "ate_gt.json"))
        run["ate_gps"] = read_ate(os.path.join(run_dir, "ate_gps.json"))
        traj = os.path.join(run_dir, "CameraTrajectory.txt")
        tracked = read_timestamps(traj) if os.path.exists(traj) else []
        run["untracked_frames"] = untracked_spans(frame_times, tracked)
        run["scale_drift"] = (trajectory_scale_drift(traj, os.path.join(seq, "groundtruth.txt"))
                              if len(tracked) > 1 else None)
        report = os.path.join(run_dir, "report.html")
        run["report"] = report if os.path.exists(report) else None
        flight["runs"][mode] = run
    return flight


def report_links(flights: dict, copy_to=None) -> str:
    """The summary's list of each run's report.html; with `copy_to`, the reports
    are copied there first (as FLIGHT_MODE.html) and those copies are linked."""
    lines = []
    for name, flight in flights.items():
        for mode, run in flight["runs"].items():
            report = run.get("report")
            if not report:
                lines.append(f"  {name} {mode}: no report.html")
                continue
            if copy_to:
                os.makedirs(copy_to, exist_ok=True)
                copy = os.path.join(copy_to, f"{name}_{mode}.html")
                shutil.copyfile(report, copy)
                report = run["report"] = copy
            lines.append(f"  {name} {mode}: file://{os.path.abspath(report)}")
    return "Reports (each run's report.html):\n" + "\n".join(lines) if lines else ""


def collect(out_dir: str, names, modes) -> dict:
    return {name: collect_flight(out_dir, name, modes) for name in names}


def parse_args(argv):
    parser = argparse.ArgumentParser(prog=PROGRAM, description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("kind", choices=("paper", "bar"), help="paper tables or the ORB-SLAM3 bar")
    parser.add_argument("--out", required=True, help="the benchmark's output folder")
    parser.add_argument("--flights", required=True, help="comma-separated flight names")
    parser.add_argument("--modes", default=",".join(m for m, _ in MODES),
                        help="comma-separated front-end modes (none, stab, full)")
    parser.add_argument("--info", action="append", default=[], metavar="KEY=VALUE",
                        help="extra fields for results.json (machine load, command line)")
    parser.add_argument("--copy-reports", metavar="DIR",
                        help="copy each run's report.html into DIR and link the copies")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    names = [n for n in args.flights.split(",") if n]
    modes = [m for m in args.modes.split(",") if m]
    try:
        for m in modes:
            if m not in MODE_TITLES:
                raise EvalError(f"--modes: unknown mode '{m}' (none, stab, full)")
        flights = collect(args.out, names, modes)
        if args.kind == "paper":
            text = "\n\n".join([table_iii(flights), table_iv(flights, modes),
                                table_vi(flights, modes[-1])])
        else:
            text = bar_table(flights)
        notes = drift_notes(flights)
        if notes:
            text += "\n\n" + notes
        links = report_links(flights, args.copy_reports)
        if links:
            text += "\n\n" + links
        results = {"kind": args.kind, "tracking_failed_below": TRACKING_FAILED_BELOW,
                   "info": dict(kv.split("=", 1) for kv in args.info if "=" in kv),
                   "flights": flights}
        if args.kind == "bar":
            results["orbslam3_bar"] = ORBSLAM3_BAR
        path = os.path.join(args.out, "results.json" if args.kind == "paper" else "results_bar.json")
        with atomic_text_output(path) as f:
            json.dump(results, f, indent=2)
            f.write("\n")
    except EvalError as e:
        print(f"{PROGRAM}: {e}", file=sys.stderr)
        return 2
    print(text)
    print(f"\nresults: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
