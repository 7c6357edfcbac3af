#!/usr/bin/python3
"""Absolute trajectory error (ATE) of a TUM trajectory against GPS or ground truth.

  evaluate_ate.py --est CameraTrajectory.txt (--gps gps.csv | --gt groundtruth.txt)
                  [--align sim3|se3|none] [--max-dt S] [--rpe DELTA]
                  [--plot OUT.png] [--json OUT.json]

GPS (WGS84) becomes local ENU metres through the fw_geodetic tool
(GeographicLib::LocalCartesian), found via --geodetic-tool, $FWSLAM_BIN_DIR,
then build/bin in this repository. The reference is interpolated at the
estimate's timestamps (inside its time span, within --max-dt of a sample), the
estimate is aligned by Umeyama (Sim(3) by default: monocular scale is unknown;
SE(3) as in the paper), and the error statistics are printed (and written with
--json). Bad input: one line on stderr and exit status 2.
"""

import argparse
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from fwslam_eval import EvalError  # noqa: E402
from fwslam_eval.alignment import ALIGNMENTS, align  # noqa: E402
from fwslam_eval.association import associate, coverage  # noqa: E402
from fwslam_eval.atomic_file import atomic_text_output  # noqa: E402
from fwslam_eval.metrics import error_stats, parse_rpe_delta, rpe  # noqa: E402
from fwslam_eval.trajectory_io import find_geodetic_tool, read_gps_enu, read_tum  # noqa: E402

PROGRAM = "evaluate_ate.py"
EXIT_INPUT_ERROR = 2
# Default --max-dt (s): 1 Hz GPS with some timestamp jitter still pairs, a
# reference gap of more than 2 s does not.
DEFAULT_MAX_DT_S = 1.0


RESULTS_HELP = """results:
  pairs      estimate poses paired with the reference
  coverage   fraction of the reference's time span between paired poses,
             gaps longer than --max-gap excluded
  scale      the Sim(3) scale (1 for se3 and none)
  ATE        rmse, mean, median, std, max of |reference - aligned estimate| (m)
  RPE        with --rpe: over pairs DELTA paired poses apart (10f) or DELTA metres
             of reference path apart (5m); against ground truth the relative
             poses (translation m, rotation deg), against GPS the displacements
             in the aligned frame (m)"""


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or not np.isfinite(value):
        raise argparse.ArgumentTypeError(f"'{text}' is not a positive number")
    return value


def origin_triplet(text: str):
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"'{text}' is not LAT,LON,ALT")
    return values


def parse_args(argv):
    parser = argparse.ArgumentParser(prog=PROGRAM, description=__doc__,
                                     epilog=RESULTS_HELP,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--est", required=True, help="estimated trajectory, TUM format")
    reference = parser.add_mutually_exclusive_group(required=True)
    reference.add_argument("--gps", help="GPS CSV (timestamp, latitude, longitude, altitude)")
    reference.add_argument("--gt", help="ground truth trajectory, TUM format")
    parser.add_argument("--align", choices=ALIGNMENTS, default="sim3",
                        help="Umeyama alignment of the estimate (default: sim3)")
    parser.add_argument("--max-dt", type=positive_float, default=DEFAULT_MAX_DT_S, metavar="S",
                        help="pair an estimate pose only if a reference sample is within S "
                             f"seconds (default: {DEFAULT_MAX_DT_S})")
    parser.add_argument("--max-gap", type=positive_float, metavar="S",
                        help="for the coverage: gaps between paired poses longer than S "
                             "seconds are not covered (default: 3 median steps)")
    parser.add_argument("--rpe", metavar="DELTA",
                        help="also the relative pose error over DELTA frames (10f) or metres (5m)")
    parser.add_argument("--plot", metavar="OUT.png", help="write the trajectories and errors")
    parser.add_argument("--json", metavar="OUT.json", help="write the results as JSON")
    parser.add_argument("--geodetic-tool", metavar="PATH", help="the fw_geodetic executable")
    parser.add_argument("--gps-origin", type=origin_triplet, metavar="LAT,LON,ALT",
                        help="ENU origin for --gps (default: the first fix)")
    return parser.parse_args(argv)


def load_reference(args):
    if args.gt:
        return read_tum(args.gt), "groundtruth", args.gt, None
    tool = find_geodetic_tool(args.geodetic_tool)
    ref, origin = read_gps_enu(args.gps, tool, args.gps_origin)
    return ref, "gps", args.gps, origin


def no_pairs_message(est, ref, max_dt: float) -> str:
    return (f"no estimate pose pairs with the reference: the estimate spans "
            f"[{est.t[0]:.3f}, {est.t[-1]:.3f}] s, the reference [{ref.t[0]:.3f}, "
            f"{ref.t[-1]:.3f}] s, --max-dt {max_dt:g} s (different clocks or units?)")


def evaluate(args) -> dict:
    """Runs the evaluation; returns the results (what --json writes)."""
    rpe_delta = parse_rpe_delta(args.rpe) if args.rpe else None
    est = read_tum(args.est)
    ref, kind, ref_path, origin = load_reference(args)
    assoc = associate(est, ref, args.max_dt)
    if len(assoc) == 0:
        raise EvalError(no_pairs_message(est, ref, args.max_dt))
    est_p = est.p[assoc.est_index]
    transform = align(est_p, assoc.ref_p, args.align)
    aligned = transform.apply(est_p)
    errors = np.linalg.norm(aligned - assoc.ref_p, axis=1)
    results = {
        "estimate": args.est, "reference": ref_path, "reference_kind": kind,
        "alignment": args.align, "max_dt_s": args.max_dt,
        "pairs": int(len(assoc)), "estimate_poses": int(len(est.t)),
        "coverage": coverage(assoc, ref, args.max_gap),
        "reference_span_s": [float(ref.t[0]), float(ref.t[-1])],
        "scale": transform.scale,
        "ate_m": error_stats(errors),
        "transform": {"scale": transform.scale, "rotation": transform.rotation.tolist(),
                      "translation": transform.translation.tolist()},
        "gps_origin": list(origin) if origin else None,
        "rpe": None,
    }
    if rpe_delta is not None:
        results["rpe"] = rpe(rpe_delta, est_p, est.q[assoc.est_index], assoc.ref_p,
                             assoc.ref_q, transform)
    if args.plot:
        from fwslam_eval.plotting import plot_ate
        title = (f"{os.path.basename(args.est)} vs {kind} ({args.align}): "
                 f"ATE RMSE {results['ate_m']['rmse']:.3f} m")
        plot_ate(args.plot, assoc.t, assoc.ref_p, aligned, errors, title)
        results["plot"] = args.plot
    return results


def print_results(r: dict) -> None:
    ate = r["ate_m"]
    span = r["reference_span_s"]
    print(f"estimate    {r['estimate']} ({r['estimate_poses']} poses)")
    print(f"reference   {r['reference']} ({r['reference_kind']})")
    if r["gps_origin"]:
        lat, lon, alt = r["gps_origin"]
        print(f"ENU origin  {lat:.9f} {lon:.9f} {alt:.3f}")
    print(f"alignment   {r['alignment']}")
    print(f"pairs       {r['pairs']}")
    print(f"coverage    {100.0 * r['coverage']:.1f} % of reference time "
          f"[{span[0]:.3f}, {span[1]:.3f}] s")
    print(f"scale       {r['scale']:.6f}")
    for key in ("rmse", "mean", "median", "std", "max"):
        print(f"ATE {key:<7} {ate[key]:.6f} m")
    if r["rpe"]:
        e = r["rpe"]
        print(f"RPE over {e['delta']:g} {e['unit']} ({e['mode']}, {e['pairs']} pairs)")
        for key in ("rmse", "mean", "median", "std", "max"):
            line = f"RPE {key:<7} {e['trans_m'][key]:.6f} m"
            if e["rot_deg"]:
                line += f"  {e['rot_deg'][key]:.6f} deg"
            print(line)
    if r.get("plot"):
        print(f"plot        {r['plot']}")


def main(argv=None) -> int:
    args = parse_args(argv)
    try:
        results = evaluate(args)
        if args.json:
            with atomic_text_output(args.json) as f:
                json.dump(results, f, indent=2)
                f.write("\n")
    except EvalError as e:
        print(f"{PROGRAM}: {e}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    print_results(results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
