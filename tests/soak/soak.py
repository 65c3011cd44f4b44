#!/usr/bin/env python3
"""Soak: 10 000 live pairs through fslab, watching memory, file descriptors and threads.

docs/performance.md, "Soak". Three processes, each sampled from outside (VmRSS of
/proc/PID/status, the entries of /proc/PID/fd and /proc/PID/task) at every progress line
it prints, so that each sample carries the number of pairs done:

  record   fslab-cli record of a synthetic scene (the synthetic source, the recording
           writer): PAIRS pairs into a recording folder;
  floor    fslab-cli floor --recording over that recording: the floor pipeline on every
           pair, as a long recording is measured;
  live     fslab-soak-live (tests/soak/live_view_soak.cpp) under xvfb-run: the app's main
           window on a live synthetic source with File -> Record live frames on, the
           floor heights following the frames shown, for PAIRS pairs.

The scene is the built-in "floor" scene with its rig scaled down (--scale) so that a run
takes minutes, and its floor texture coarser alike (texture_scale 0.04 m); the floor
parameters are coarse too (height_resolution 0.06 m, patch 11).

After the first WARMUP pairs of each process, the figures asserted are: the RSS growth
(the largest RSS after warm-up minus the RSS at warm-up) under --rss-mb, and no growth of
file descriptors or threads (the largest count after warm-up is at most the count at
warm-up). `fslab-cli floor --recording` keeps its CSV rows and per-frame report in memory
until every frame is measured (outputs are written only when the whole run succeeded), so
its allowance is --rss-mb plus what it holds: the CSV's size and the report's per_frame
entries (measured from the files it writes).

Exit 0 when every figure holds, 1 when one does not or a process failed, 2 bad arguments,
77 with --unless-asked and FSLAB_SOAK not 1 (how ctest's default run leaves it out).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time


def proc_figures(pid):
    """(rss_kb, fds, threads) of a running process, or None once it is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            rss = next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
        return rss, len(os.listdir(f"/proc/{pid}/fd")), len(os.listdir(f"/proc/{pid}/task"))
    except (FileNotFoundError, ProcessLookupError, StopIteration):
        return None


def run_sampled(name, cmd, progress_re, pid_re=None, count_lines=False, log=None):
    """Runs cmd, sampling the process (or the one pid_re names in its output) at every line
    progress_re matches: group 1 is the pairs done, or (count_lines) each line is one pair.
    Returns (exit code, samples, the last lines of output)."""
    print(f"soak {name}: {' '.join(cmd)}", flush=True)
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    target = p.pid if pid_re is None else None
    samples, lines, pairs = [], [], 0
    t0 = time.monotonic()
    for line in p.stderr:
        lines.append(line)
        if log:
            log.write(line)
        if target is None:
            m = re.search(pid_re, line)
            if m:
                target = int(m.group(1))
            continue
        m = re.search(progress_re, line)
        if m:
            pairs = pairs + 1 if count_lines else int(m.group(1))
            fig = proc_figures(target)
            if fig:
                samples.append((time.monotonic() - t0, pairs) + fig)
    code = p.wait()
    return code, samples, "".join(lines[-20:])


def judge(name, samples, warmup, rss_allowance_kb):
    """Prints the figures; returns a list of failures. File descriptors and threads come and
    go (an image being written, a teardown in the background): their counts are compared as
    the least of the first and of the last ten samples after warm-up."""
    if not samples:
        return [f"{name}: no samples"]
    after = [s for s in samples if s[1] >= warmup]
    if len(after) < 20:
        return [f"{name}: too few samples after warm-up ({len(after)})"]
    base, last = after[0], after[-1]
    rss0 = base[2]
    rss_max = max(s[2] for s in after)
    fd0, fd1 = min(s[3] for s in after[:10]), min(s[3] for s in after[-10:])
    th0, th1 = min(s[4] for s in after[:10]), min(s[4] for s in after[-10:])
    growth_kb = rss_max - rss0
    print(f"soak {name}: {last[1]} pairs in {last[0]:.0f} s, {len(samples)} samples; "
          f"at warm-up ({base[1]} pairs): RSS {rss0 / 1024:.1f} MB, {fd0} fds, {th0} threads; "
          f"after: RSS max {rss_max / 1024:.1f} MB (growth {growth_kb / 1024:.2f} MB, end {last[2] / 1024:.1f} MB), "
          f"fds {fd1} at the end (range {min(s[3] for s in after)}..{max(s[3] for s in after)}), "
          f"threads {th1} (range {min(s[4] for s in after)}..{max(s[4] for s in after)})", flush=True)
    fails = []
    if growth_kb > rss_allowance_kb:
        fails.append(f"{name}: RSS grew {growth_kb / 1024:.2f} MB after warm-up (allowed {rss_allowance_kb / 1024:.2f} MB)")
    if fd1 > fd0:
        fails.append(f"{name}: open file descriptors grew from {fd0} to {fd1}")
    if th1 > th0:
        fails.append(f"{name}: threads grew from {th0} to {th1}")
    return fails


def scaled_rig(rig, s):
    """The rig with its images scaled by s, as the synthetic source's image_scale does."""
    for cam in rig["cameras"]:
        w0, h0 = cam["image_size"]
        w, h = max(16, round(w0 * s)), max(16, round(h0 * s))
        sx, sy = w / w0, h / h0
        m = cam["model"]
        m["fx"] *= sx
        m["fy"] *= sy
        m["cx"] = (m["cx"] + 0.5) * sx - 0.5
        m["cy"] = (m["cy"] + 0.5) * sy - 0.5
        cam["image_size"] = [w, h]
        cam.pop("mask", None)
    return rig


def soak_floor(a, w, rig, frames, log):
    """fslab-cli floor --recording over the recording; its failures."""
    fails = []
    code, samples, out = run_sampled(
        "floor", [a.cli, "floor", "--rig", rig, "--recording", w("rec"), "--params", w("params.json"),
                  "--out", w("heights.csv"), "--report", w("report.json")],
        r"^frame \d+:", count_lines=True, log=log)
    held_kb = 0
    if code != 0:
        fails.append(f"floor: exit {code}\n{out}")
    else:
        results = json.load(open(w("report.json")))["results"]
        per_frame = results["per_frame"]
        csv_kb = os.path.getsize(w("heights.csv")) / 1024
        report_kb = len(json.dumps(per_frame)) / 1024
        # Held until the end: the CSV text and the per-frame report (a JSON object in
        # memory takes several times its text: 4x is allowed).
        held_kb = csv_kb + 4 * report_kb
        print(f"soak floor: {len(per_frame)} frames, {results['valid_fraction'] * 100:.1f} % of samples matched; "
              f"held for the final write: CSV {csv_kb / 1024:.1f} MB, per-frame report {report_kb / 1024:.1f} MB "
              f"as text", flush=True)
        if len(per_frame) != frames:
            fails.append(f"floor: {len(per_frame)} frames measured, {frames} recorded")
        if not results["valid_fraction"] > 0.5:
            fails.append(f"floor: only {results['valid_fraction'] * 100:.1f} % of samples matched")
    # What it holds accumulates pro rata after warm-up.
    return fails + judge("floor", samples, a.warmup, a.rss_mb * 1024 + held_kb * (1 - a.warmup / frames))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cli", required=True, help="fslab-cli")
    ap.add_argument("--live", help="fslab-soak-live (without it the live part is left out)")
    ap.add_argument("--work", required=True, help="working folder (emptied)")
    ap.add_argument("--pairs", type=int, default=10000)
    ap.add_argument("--warmup", type=int, default=1000, help="pairs before the baseline")
    ap.add_argument("--scale", type=float, default=1 / 6, help="image scale of the 1536² floor scene")
    ap.add_argument("--fps", type=float, default=50, help="the synthetic source's rate")
    ap.add_argument("--rss-mb", type=float, default=5.0, help="allowed RSS growth after warm-up")
    ap.add_argument("--parts", default="record,floor,live", help="which of record, floor, live to run")
    ap.add_argument("--keep", action="store_true", help="keep the recordings")
    ap.add_argument("--unless-asked", action="store_true",
                    help="exit 77 (ctest: skipped) unless FSLAB_SOAK=1 is set: the default ctest run skips it")
    a = ap.parse_args()
    if a.unless_asked and os.environ.get("FSLAB_SOAK") != "1":
        print("soak: skipped (minutes long): FSLAB_SOAK=1 ctest -L soak runs it")
        return 77
    if a.pairs <= a.warmup:
        ap.error("--pairs must be larger than --warmup")

    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    w = lambda *p: os.path.join(a.work, *p)
    log = open(w("soak.log"), "w")

    # The small scene: the floor scene's scene.json with its rig scaled.
    subprocess.run([a.cli, "synth", "--scene", "floor", "--supersample", "1", "--out", w("floor")],
                   check=True, stderr=log)
    scene = json.load(open(w("floor", "scene.json")))
    scene["rig"] = scaled_rig(scene["rig"], a.scale)
    scene["supersample"] = 2
    scene["texture_scale"] = 0.04  # the floor's texture at the small images' resolution
    json.dump(scene, open(w("small.json"), "w"), indent=1)
    subprocess.run([a.cli, "synth", "--scene", w("small.json"), "--out", w("small")], check=True, stderr=log)
    ta = scene.get("truth_area", {})
    center = ta.get("center", [0, 0])
    params = {"format": "fslab.floor.v1",
              "target_area": {"center": [center[0], 0.0, center[1]], "width": ta.get("width", 2),
                              "length": ta.get("length", 2), "direction_deg": 0.0},
              "height_resolution": 0.06, "max_height": 0.24, "patch_size": 11}
    json.dump(params, open(w("params.json"), "w"), indent=1)
    rig = w("small", "rig.json")

    parts = a.parts.split(",")
    fails = []
    frames = 0
    # 1. fslab-cli record: the synthetic source and the recording writer.
    if "record" in parts:
        code, samples, out = run_sampled(
            "record", [a.cli, "record", "--source", "synthetic:" + w("small.json"), "--fps", str(a.fps),
                       "--frames", str(a.pairs), "--rig", rig, "--out", w("rec")],
            r"record: (\d+) pairs written", log=log)
        if code != 0:
            fails.append(f"record: exit {code}\n{out}")
        fails += judge("record", samples, a.warmup, a.rss_mb * 1024)
        if os.path.exists(w("rec", "frames.csv")):
            frames = sum(1 for _ in open(w("rec", "frames.csv"))) - 1
        print(f"soak record: {frames} pairs in frames.csv", flush=True)
        if frames != a.pairs:
            fails.append(f"record: {frames} pairs recorded, {a.pairs} asked for")

    # 2. fslab-cli floor --recording: the floor pipeline on every pair.
    if "floor" in parts and frames > a.warmup:
        fails += soak_floor(a, w, rig, frames, log)

    # 3. The app's live view with recording on.
    if "live" in parts and a.live:
        live_rig = json.load(open(rig))  # its mask paths are relative to its own folder
        for cam in live_rig["cameras"]:
            if "mask" in cam:
                cam["mask"] = os.path.join(w("small"), cam["mask"])
        session = {"format": "fslab.session.v1",
                   "source": {"kind": "live", "spec": "synthetic:" + w("small.json"),
                              "capture": {"fps": a.fps}},
                   "rig": live_rig,
                   "floor": params}
        json.dump(session, open(w("live.fslab.json"), "w"), indent=1)
        code, samples, out = run_sampled(
            "live", ["xvfb-run", "-a", "-s", "-screen 0 1600x1000x24", a.live, "--session", w("live.fslab.json"),
                     "--record", w("rec-live"), "--pairs", str(a.pairs)],
            r"^pairs (\d+)", pid_re=r"^pid (\d+)", log=log)
        print(out.strip().splitlines()[-1] if out.strip() else "soak live: no output", flush=True)
        if code != 0:
            fails.append(f"live: exit {code}\n{out}")
        fails += judge("live", samples, a.warmup, a.rss_mb * 1024)

    if not a.keep:  # the recordings are hundreds of MB
        for d in ("rec", "rec-live"):
            shutil.rmtree(w(d), ignore_errors=True)
    for f in fails:
        print("FAIL " + f, flush=True)
    print("soak: " + ("passed" if not fails else f"{len(fails)} failure(s)"), flush=True)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
