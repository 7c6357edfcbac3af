#!/usr/bin/python3
"""report.html of a mono_fw run: one self-contained page (plots embedded as PNG).

  report.py RUN_DIR [--gt groundtruth.txt | --gps gps.csv] [--geodetic-tool PATH]
            [--out FILE]

RUN_DIR is a mono_fw output folder (stats.json, CameraTrajectory.txt,
report_frames/). Everything plotted comes from those files: the trajectory from
above and from the side (with the reference and the ATE after Sim(3) alignment
when --gt or --gps is given) and the error over time; a timeline of tracking
states, initializations, relocalizations, loops and merges; features and map
matches per frame; the front-end (flapping frequency, correction angles, the
spectrum of the camera's rotation before and after stabilization with the
flapping peak and the motor band, inter-frame PSNR before / after, raw vs
front-end frame pairs); time per stage per frame, local-mapping time per
keyframe, the FPS and whether it kept up with the camera. mono_fw runs this
after every run. Exit status: 0 written, 2 bad input (one line on stderr),
3 numpy or matplotlib missing.
"""

import argparse
import base64
import html
import io
import json
import os
import sys

PROGRAM = "report.py"
EXIT_INPUT_ERROR = 2
EXIT_MISSING_MODULES = 3  # mono_fw reads this as "no report here", not a failure.

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as error:
    print(f"{PROGRAM}: {error.name} is missing (Debian: apt-get install python3-numpy python3-matplotlib)",
          file=sys.stderr)
    sys.exit(EXIT_MISSING_MODULES)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from fwslam_eval import EvalError  # noqa: E402
from fwslam_eval.alignment import align  # noqa: E402
from fwslam_eval.association import associate  # noqa: E402
from fwslam_eval.metrics import error_stats  # noqa: E402
from fwslam_eval.trajectory_io import find_geodetic_tool, read_gps_enu, read_tum  # noqa: E402

DPI = 80
WIDE = (10, 3.2)
STATE_COLOURS = {"OK": "#2e9e4f", "RECENTLY_LOST": "#f0a030", "LOST": "#d03030",
                 "NOT_INITIALIZED": "#9aa3ad", "NO_IMAGES_YET": "#cfd4da"}
# The motor's vibration band (the paper: 40-120 Hz); at camera rates it lies
# above Nyquist, so the plot shades what of it the frame rate can show and the
# band above the stabilizer's cutoff.
MOTOR_BAND_HZ = (40.0, 120.0)


def parse_args(argv):
    parser = argparse.ArgumentParser(prog=PROGRAM, description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run_dir", metavar="RUN_DIR")
    reference = parser.add_mutually_exclusive_group()
    reference.add_argument("--gt", help="ground truth trajectory, TUM format")
    reference.add_argument("--gps", help="GPS CSV (timestamp, latitude, longitude, altitude)")
    parser.add_argument("--geodetic-tool", metavar="PATH", help="the fw_geodetic executable (for --gps)")
    parser.add_argument("--out", metavar="FILE", help="default: RUN_DIR/report.html")
    return parser.parse_args(argv)


def read_stats(run_dir):
    path = os.path.join(run_dir, "stats.json")
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise EvalError(f"{path}: not found (not a mono_fw output folder?)") from None
    except (OSError, ValueError) as e:
        raise EvalError(f"{path}: cannot read: {e}") from None


def figure_html(fig, key, caption):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    data = base64.b64encode(buffer.getvalue()).decode("ascii")
    return (f'<figure id="plot-{key}"><img alt="{html.escape(caption)}" '
            f'src="data:image/png;base64,{data}"><figcaption>{html.escape(caption)}</figcaption></figure>')


def note_html(key, text):
    return f'<p class="missing" id="plot-{key}">{html.escape(text)}</p>'


def column(frames, key, default=np.nan):
    return np.array([f.get(key, default) if f.get(key) is not None else default for f in frames], dtype=float)


# ---- Trajectory ----

def load_reference(args):
    if args.gt:
        return read_tum(args.gt), "ground truth", args.gt
    if args.gps:
        tool = find_geodetic_tool(args.geodetic_tool)
        return read_gps_enu(args.gps, tool)[0], "GPS", args.gps
    return None, None, None


def trajectory_section(run_dir, reference, kind):
    path = os.path.join(run_dir, "CameraTrajectory.txt")
    parts = ["<h2>Trajectory</h2>"]
    try:
        est = read_tum(path)
    except EvalError as e:
        return parts + [note_html("trajectory", f"no trajectory: {e}")], None
    if len(est.t) == 0:
        return parts + [note_html("trajectory", "no pose tracked")], None
    ate = None
    if reference is not None:
        assoc = associate(est, reference, 1.0)
        if len(assoc) >= 3:
            est_p = est.p[assoc.est_index]
            transform = align(est_p, assoc.ref_p, "sim3")
            aligned_all = transform.apply(est.p)
            aligned = transform.apply(est_p)
            errors = np.linalg.norm(aligned - assoc.ref_p, axis=1)
            ate = {"stats": error_stats(errors), "pairs": len(assoc), "scale": transform.scale,
                   "t": assoc.t, "errors": errors}
            # The reference's world: ENU / z up.
            top, side, labels = (0, 1), (0, 2), ("x (m)", "y (m)", "z (m)")
            est_p, ref_p = aligned_all, reference.p
        else:
            parts.append(note_html("ate", f"the trajectory does not overlap the {kind} in time: no ATE"))
            reference = None
    if reference is None:
        # The map's world: the first camera's frame (x right, y down, z forward).
        est_p, ref_p = est.p * np.array([1, -1, 1]), None
        top, side, labels = (0, 2), (0, 1), ("x", "-y (up)", "z (forward)")
        labels = (labels[0], labels[2], labels[1])
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2))
    for ax, (a, b), title in ((axes[0], top, "from above"), (axes[1], side, "from the side")):
        if ref_p is not None:
            ax.plot(ref_p[:, a], ref_p[:, b], color="#888", lw=1.5, label=kind)
        ax.plot(est_p[:, a], est_p[:, b], color="#1f6fd1", lw=1.2, label="estimate" + (" (Sim(3)-aligned)" if ref_p is not None else ""))
        ax.plot(est_p[0, a], est_p[0, b], "go", ms=5, label="start")
        ax.set_title(title)
        ax.set_xlabel(labels[0])
        ax.set_ylabel(labels[1] if ax is axes[0] else labels[2])
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    caption = "Camera trajectory (CameraTrajectory.txt)"
    if ate:
        caption += f" against the {kind}: ATE RMSE {ate['stats']['rmse']:.3f} m over {ate['pairs']} poses"
    parts.append(figure_html(fig, "trajectory", caption))
    if ate:
        fig, ax = plt.subplots(figsize=WIDE)
        ax.plot(ate["t"], ate["errors"], color="#d03030", lw=1)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("error (m)")
        ax.grid(alpha=0.3)
        parts.append(figure_html(fig, "error", f"Position error after Sim(3) alignment (scale {ate['scale']:.4g})"))
    elif reference is None:
        parts.append(note_html("error", "no reference given (--gt or --gps): no error over time"))
    return parts, ate


# ---- Timeline and tracking ----

def events(frames, summary):
    t = column(frames, "timestamp")
    inits, relocs, seen_maps = [], [], set()
    for f in frames:
        if f.get("relocalized"):
            relocs.append(f["timestamp"])
        elif f.get("tracked") and f.get("map") is not None and f["map"] not in seen_maps and not f.get("pose_source") == "odometry":
            inits.append(f["timestamp"])
        if f.get("map") is not None and f.get("tracked"):
            seen_maps.add(f["map"])
    loops = [e["timestamp"] for e in summary.get("loop_events", []) if e.get("timestamp") is not None]
    merges = [e["timestamp"] for e in summary.get("merge_events", []) if e.get("timestamp") is not None]
    return t, inits, relocs, loops, merges


def timeline_section(frames, summary):
    parts = ["<h2>Timeline</h2>"]
    if not frames:
        return parts + [note_html("timeline", "no frame processed")]
    t, inits, relocs, loops, merges = events(frames, summary)
    fig, ax = plt.subplots(figsize=(10, 2.6))
    states = [f["state"] for f in frames]
    dt = np.median(np.diff(t)) if len(t) > 1 else 1 / 30
    start = 0
    for i in range(1, len(states) + 1):
        if i == len(states) or states[i] != states[start]:
            ax.axvspan(t[start] - dt / 2, t[i - 1] + dt / 2, ymin=0.55, ymax=1.0,
                       color=STATE_COLOURS.get(states[start], "#555"), lw=0)
            start = i
    for times, y, marker, colour, label in ((inits, 0.4, "^", "#1f6fd1", "initialization"),
                                            (relocs, 0.3, "o", "#f0a030", "relocalization"),
                                            (loops, 0.2, "*", "#d03030", "loop closed"),
                                            (merges, 0.1, "D", "#7d3cc8", "map merge")):
        ax.plot(times, [y] * len(times), marker, color=colour, ms=8, ls="none", label=f"{label} ({len(times)})")
    for state, colour in STATE_COLOURS.items():
        if state in states:
            ax.plot([], [], "s", color=colour, ms=8, label=state)
    ax.set_ylim(0, 1)
    ax.set_yticks([])
    ax.set_xlim(t[0] - dt, t[-1] + dt)
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=7, ncol=5, loc="upper center", bbox_to_anchor=(0.5, -0.35))
    parts.append(figure_html(fig, "timeline", "Tracking state per frame (top band) and events"))

    fig, ax = plt.subplots(figsize=WIDE)
    ax.plot(t, column(frames, "features"), lw=1, label="ORB features")
    ax.plot(t, column(frames, "map_matches"), lw=1, label="map matches")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("per frame")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    parts.append(figure_html(fig, "features", "Features extracted and matched to map points per frame"))
    return parts


# ---- Front-end ----

def spectrum(signal, fps):
    """One-sided amplitude spectrum of a per-frame signal (mean removed, Hann window)."""
    signal = signal - np.mean(signal)
    window = np.hanning(len(signal))
    amplitude = np.abs(np.fft.rfft(signal * window)) * 2 / max(1e-12, window.sum())
    return np.fft.rfftfreq(len(signal), 1 / fps), amplitude


def front_end_section(run_dir, stats, frames, summary):
    parts = ["<h2>Front-end: stabilization and enhancement</h2>"]
    if not stats.get("options", {}).get("stabilizer", True):
        parts.append('<p>The stabilizer was off for this run (--no-stabilizer).</p>')
    t = column(frames, "timestamp")
    fe = [f.get("front_end") for f in frames]
    flapping = column(frames, "flapping_hz")
    cutoff = np.array([x["cutoff_hz"] if x else np.nan for x in fe], dtype=float)
    fig, ax = plt.subplots(figsize=WIDE)
    ax.plot(t, flapping, lw=1.2, label="flapping frequency")
    ax.plot(t, cutoff, lw=1, ls="--", label="cutoff f_c (flapping / vibration split)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("Hz")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    parts.append(figure_html(fig, "flapping", "Flapping frequency the stabilizer estimated, over time"))

    correction = np.array([x["correction_deg"] if x else [np.nan] * 3 for x in fe], dtype=float).reshape(-1, 3)
    fig, ax = plt.subplots(figsize=WIDE)
    for k, name in enumerate(("x (pitch)", "y (yaw)", "z (roll)")):
        ax.plot(t, correction[:, k], lw=1, label=name)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("degrees")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    parts.append(figure_html(fig, "correction", "Correction the stabilizer applied (axis-angle of R_virtual_real, camera axes)"))

    rotations = [(i, x["rotation_deg"]) for i, x in enumerate(fe) if x and x.get("rotation_deg")]
    fps = summary.get("camera_fps") or (1 / np.median(np.diff(t)) if len(t) > 1 else 30.0)
    if len(rotations) >= 16:
        raw = np.array([r["raw"] for _, r in rotations], dtype=float)
        stabilized = np.array([r["stabilized"] for _, r in rotations], dtype=float)
        fig, ax = plt.subplots(figsize=WIDE)
        for values, label, colour in ((raw, "before (camera)", "#d03030"),
                                      (stabilized, "after (virtual camera)", "#1f6fd1")):
            frequencies, amplitude = spectrum(values[:, 0], fps)
            for k in (1, 2):
                amplitude = np.hypot(amplitude, spectrum(values[:, k], fps)[1])
            ax.semilogy(frequencies[1:], np.maximum(amplitude[1:], 1e-6), lw=1.2, color=colour, label=label)
        flap = np.nanmedian(flapping[flapping > 0]) if np.any(flapping > 0) else None
        nyquist = fps / 2
        if flap:
            ax.axvline(flap, color="#2e9e4f", ls="--", lw=1, label=f"flapping {flap:.2f} Hz")
        f_c = np.nanmedian(cutoff) if np.any(np.isfinite(cutoff)) else None
        if f_c and f_c < nyquist:
            ax.axvspan(f_c, nyquist, color="#f0a030", alpha=0.15,
                       label=f"above f_c ({f_c:.1f} Hz): motor vibration band, aliased "
                             f"({MOTOR_BAND_HZ[0]:.0f}-{MOTOR_BAND_HZ[1]:.0f} Hz > Nyquist {nyquist:.0f} Hz)")
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel("inter-frame rotation (deg)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
        parts.append(figure_html(fig, "spectrum", "Spectrum of the camera's inter-frame rotation before and after stabilization"))
    else:
        parts.append(note_html("spectrum", "too few measured rotations for a spectrum (stabilizer off or a short run)"))

    psnr = [(f["timestamp"], x["psnr_db"]) for f, x in zip(frames, fe) if x and x.get("psnr_db")]
    if psnr:
        times = np.array([p[0] for p in psnr])
        before = np.array([p[1]["raw"] for p in psnr])
        after = np.array([p[1]["stabilized"] for p in psnr])
        fig, ax = plt.subplots(figsize=WIDE)
        ax.plot(times, before, ".-", lw=0.8, ms=3, color="#d03030", label=f"before: mean {before.mean():.2f} dB")
        ax.plot(times, after, ".-", lw=0.8, ms=3, color="#1f6fd1", label=f"after: mean {after.mean():.2f} dB")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("PSNR (dB)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        every = stats.get("front_end", {}).get("psnr_every", "?")
        parts.append(figure_html(fig, "psnr", f"Inter-frame PSNR on a central crop before (input, undistorted) and after "
                                              f"stabilization, one pair every {every} frames"))
    else:
        parts.append(note_html("psnr", "no PSNR pair sampled (a very short run)"))

    pairs = stats.get("frame_pairs", [])
    images = []
    for pair in pairs:
        cells = []
        for key, label in (("raw", "input"), ("front_end", "stabilized + enhanced")):
            path = os.path.join(run_dir, pair[key])
            try:
                with open(path, "rb") as f:
                    data = base64.b64encode(f.read()).decode("ascii")
            except OSError:
                continue
            cells.append(f'<figure class="pair"><img alt="frame {pair["index"]} {label}" '
                         f'src="data:image/jpeg;base64,{data}"><figcaption>frame {pair["index"]}: {label}</figcaption></figure>')
        images.append('<div class="pairs">' + "".join(cells) + "</div>")
    if images:
        parts.append('<div id="plot-frame-pairs">' + "".join(images) + "</div>")
    else:
        parts.append(note_html("frame-pairs", "no frame pair kept (a very short run)"))
    return parts


# ---- Speed ----

def speed_section(frames, summary):
    parts = ["<h2>Speed</h2>"]
    t = column(frames, "timestamp")
    stages = []
    for f in frames:
        for stage in f.get("times_ms", {}):
            if stage not in stages:
                stages.append(stage)
    fps = summary.get("camera_fps", 30.0)
    fig, ax = plt.subplots(figsize=WIDE)
    total = np.zeros(len(frames))
    for stage in stages:
        values = np.array([f.get("times_ms", {}).get(stage, 0.0) for f in frames], dtype=float)
        total += values
        ax.plot(t, values, lw=0.8, label=stage)
    ax.plot(t, total, lw=1, color="k", alpha=0.6, label="sum")
    ax.axhline(1000 / fps, color="#d03030", ls="--", lw=1, label=f"camera frame period ({fps:g} FPS)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("ms")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=3)
    parts.append(figure_html(fig, "stage-times", "Time per stage per frame (stats.json times_ms)"))

    mapping = summary.get("mapping_total_ms", [])
    if mapping:
        fig, ax = plt.subplots(figsize=WIDE)
        ax.plot(np.arange(1, len(mapping) + 1), mapping, ".-", lw=0.8, ms=3)
        ax.set_xlabel("keyframe (in mapping order)")
        ax.set_ylabel("ms")
        ax.grid(alpha=0.3)
        parts.append(figure_html(fig, "mapping", f"Local-mapping time per keyframe (median {np.median(mapping):.1f} ms)"))
    else:
        parts.append(note_html("mapping", "no keyframe mapped"))

    late = column(frames, "late_ms")
    if summary.get("realtime") and np.any(np.isfinite(late)):
        fig, ax = plt.subplots(figsize=WIDE)
        ax.plot(t, late, lw=1)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("ms late")
        ax.grid(alpha=0.3)
        parts.append(figure_html(fig, "lateness", "How late each frame was taken (--realtime)"))
    processed = summary.get("fps", 0.0)
    kept_up = processed >= fps if not summary.get("realtime") else summary.get("camera_buffer_frames", 0) <= 1
    verdict = "kept up with" if kept_up else "did not keep up with"
    detail = (f"frames taken late by median {summary.get('late_median_ms', 0):.1f} ms, max "
              f"{summary.get('late_max_ms', 0):.1f} ms: a camera buffer of {summary.get('camera_buffer_frames', 0)} "
              f"frames drops none" if summary.get("realtime") else
              f"{processed:.1f} FPS processed against the camera's {fps:g} FPS")
    parts.append(f'<p id="kept-up">The run <b>{verdict}</b> the camera: {html.escape(detail)}.</p>')
    return parts


def summary_table(stats, ate, kind):
    s = stats.get("summary", {})
    rows = [("sequence", stats.get("sequence", "")),
            ("frames", f"{s.get('frames', 0)} read, {s.get('skipped_frames', 0)} skipped, "
                       f"{s.get('trajectory_poses', 0)} in the trajectory ({100 * s.get('tracked_fraction', 0):.1f} %)"),
            ("initialization frame", s.get("initialization_frame")),
            ("maps / keyframes / points", f"{s.get('maps', 0)} / {s.get('keyframes', 0)} / {s.get('map_points', 0)}"),
            ("loops closed", s.get("loops", 0)),
            ("maps merged", s.get("merges", 0)),
            ("speed", f"{s.get('fps', 0):.1f} FPS over {s.get('wall_s', 0):.1f} s (camera {s.get('camera_fps', 0):g} FPS)"),
            ("stopped by", s.get("stopped_by") or "-")]
    if ate:
        st = ate["stats"]
        rows.append((f"ATE vs {kind} (Sim(3))", f"RMSE {st['rmse']:.4f} m, median {st['median']:.4f} m, "
                                                 f"max {st['max']:.4f} m, scale {ate['scale']:.4g}"))
    body = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(str(v))}</td></tr>" for k, v in rows)
    return f'<table id="summary">{body}</table>'


STYLE = """body{font:14px/1.45 system-ui,sans-serif;max-width:1100px;margin:1em auto;padding:0 1em;color:#1d232a}
h1{font-size:22px}h2{font-size:17px;border-bottom:1px solid #ccd;margin-top:1.6em}
figure{margin:0.6em 0}figure img{max-width:100%}figcaption{font-size:12px;color:#556}
table{border-collapse:collapse}th{text-align:left;padding:2px 12px 2px 0;color:#556;font-weight:normal}
.missing{color:#a05a00}.pairs{display:flex;gap:8px}.pairs figure{flex:1}.pairs img{width:100%}"""


def build(args) -> str:
    stats = read_stats(args.run_dir)
    frames = stats.get("frames", [])
    summary = stats.get("summary", {})
    reference, kind, _ = load_reference(args)
    trajectory, ate = trajectory_section(args.run_dir, reference, kind)
    body = [f"<h1>FW-ORB-SLAM run: {html.escape(os.path.abspath(args.run_dir))}</h1>",
            summary_table(stats, ate, kind)]
    body += trajectory
    body += timeline_section(frames, summary)
    body += front_end_section(args.run_dir, stats, frames, summary)
    body += speed_section(frames, summary)
    return ("<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>FW-ORB-SLAM report</title>"
            f"<link rel=\"icon\" href=\"data:,\"><style>{STYLE}</style></head><body>\n" + "\n".join(body) +
            "\n</body></html>\n")


def main(argv=None) -> int:
    args = parse_args(argv)
    out = args.out or os.path.join(args.run_dir, "report.html")
    try:
        page = build(args)
        temporary = out + ".tmp"
        try:
            with open(temporary, "w", encoding="utf-8") as f:
                f.write(page)
            os.replace(temporary, out)
        except OSError as e:
            raise EvalError(f"{out}: cannot write: {e.strerror}") from None
    except EvalError as e:
        print(f"{PROGRAM}: {e}", file=sys.stderr)
        return EXIT_INPUT_ERROR
    return 0


if __name__ == "__main__":
    sys.exit(main())
