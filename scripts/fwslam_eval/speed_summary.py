"""Table of scripts/benchmark_slam.sh: reads the fw_bench_slam runs it left
(CASE.json from --json, ate_CASE.json from evaluate_ate.py) and the per-core
extraction times, prints one row per case (the median over its runs, with the
range where there are several) and writes the rows as JSON.

  speed_summary.py --runs DIR [--cores FILE] [--json OUT]

A case is the run name without its trailing _N (1080_realtime_nice0_2 is a
run of 1080_realtime_nice0); a run without ate_CASE.json was not scored. "keeps up" counts the paced runs whose last
frame was taken less than a second late.
"""

import argparse
import json
import os
import re
import statistics
import sys

KEEPS_UP_LAST_MS = 1000.0


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"speed_summary.py: {path}: cannot read ({e})")


def figures(run, ate):
    """The columns of one run."""
    threads = run["cpu_ms_per_frame_by_thread"]
    lateness = run["lateness_ms"]
    return {
        "wall_fps": run["wall_fps"],
        "call_fps": 1000.0 / run["call_median_ms"],
        "cpu_ms_per_frame": run["process_cpu_ms_per_frame"],
        "mapping_cpu_ms_per_frame": threads.get("fw_mapping", 0.0),
        "keyframes": run["keyframes_mapped"],
        "tracked_fraction": run["tracked"] / run["frames"],
        "ate_m": ate["ate_m"]["rmse"] if ate else None,
        "max_late_ms": lateness["max"] if lateness else None,
        "last_late_ms": lateness["last"] if lateness else None,
    }


def spread(values):
    values = [v for v in values if v is not None]
    if not values:
        return None
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def cell(s, fmt):
    if s is None:
        return "-"
    if s["min"] == s["max"]:
        return fmt.format(s["median"])
    return (fmt + " ({}-{})").format(s["median"], fmt.format(s["min"]), fmt.format(s["max"]))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", required=True, help="folder of CASE.json and ate_CASE.json files")
    parser.add_argument("--cores", help="per-core extraction lines (CPU then fw_bench_features' line)")
    parser.add_argument("--json", help="write the rows here")
    args = parser.parse_args()

    cases = {}
    for name in sorted(os.listdir(args.runs)):
        if not name.endswith(".json") or name.startswith("ate_"):
            continue
        run_name = name[: -len(".json")]
        case = re.sub(r"_[0-9]+$", "", run_name)
        run = load(os.path.join(args.runs, name))
        ate_path = os.path.join(args.runs, "ate_" + name)
        ate = load(ate_path) if os.path.exists(ate_path) else None  # None: not scored
        cases.setdefault(case, {"size": f"{run['width']}x{run['height']}", "features": run["features"],
                                "realtime": run["realtime"], "background_nice": run["background_nice"],
                                "runs": []})["runs"].append(figures(run, ate))
    if not cases:
        sys.exit(f"speed_summary.py: {args.runs}: no fw_bench_slam runs")

    if args.cores and os.path.exists(args.cores):
        with open(args.cores) as f:
            for line in f:
                m = re.match(r"(\d+) (\d+x\d+) .*median=([\d.]+) ms", line)
                if m:
                    print(f"core {m.group(1)}: ORB extraction {m.group(2)} one thread {m.group(3)} ms")

    rows = {}
    header = ("case", "runs", "wall FPS", "call FPS", "CPU ms/frame", "mapping ms/frame", "keyframes",
              "max late ms", "last late ms", "keeps up", "ATE m")
    print(" | ".join(header))
    print("|".join("---" for _ in header))
    for case, c in cases.items():
        runs = c["runs"]
        row = {key: spread([r[key] for r in runs]) for key in runs[0]}
        paced = [r for r in runs if r["last_late_ms"] is not None]
        keeps_up = sum(1 for r in paced if r["last_late_ms"] < KEEPS_UP_LAST_MS)
        rows[case] = dict(c, summary=row, keeps_up=keeps_up if paced else None)
        print(" | ".join([
            f"{case} ({c['size']}, {c['features']} features)", str(len(runs)), cell(row["wall_fps"], "{:.1f}"),
            cell(row["call_fps"], "{:.1f}"), cell(row["cpu_ms_per_frame"], "{:.1f}"),
            cell(row["mapping_cpu_ms_per_frame"], "{:.1f}"), cell(row["keyframes"], "{:.0f}"),
            cell(row["max_late_ms"], "{:.0f}"), cell(row["last_late_ms"], "{:.0f}"),
            f"{keeps_up} of {len(paced)}" if paced else "-", cell(row["ate_m"], "{:.3f}")]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
