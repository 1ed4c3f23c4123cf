"""Times ir-sim's step next to hybridnav's closed-loop step on the same scenes, in one run.

Each scene is a generated dense map (a Khepera-sized differential robot among 30 circles).
ir-sim builds the same scene (robot disc, circles, 10 ms step, collision checks on) headless
and is stepped with the commands hybridnav's controller sent in that scene, (v, w) from
`hybridnav run MAP --trace`. hybridnav runs the same maps closed loop on one core
(`hybridnav stress MAPS --jobs 1`), a world per episode (K = 1) and K per world (`stress`'s
default K unless `--world-batch` is given; the JSON says which). Prints one
JSON object: ir-sim's step, hybridnav's closed-loop step (wall time per step) and the ratios,
from `--repeats` interleaved rounds that time both sides (each round's figures, and their
medians). hybridnav's figure in a round is the median of `--hybridnav-runs` runs, and also
their mean (`_mean` keys): ir-sim's figure is a mean over its 48 timed loops, in which a stall
counts, while a median of hybridnav's runs leaves a stalled run out.

On Linux each hybridnav run follows `--warm-up` seconds of spinning on the core it then runs
on (the script pins itself and the run to one core meanwhile, unless `--warm-up 0`; ir-sim
runs unpinned, as it always did): a hybridnav run lasts about 70 ms, and one started on a core
that had been idle ran 10-15 % slower at the median here (single runs up to 1.8x), while
ir-sim's timed loops run for half a second a scene on a busy core.
"""

import argparse
import contextlib
import csv
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

# ir-sim prints its plotting-backend fallbacks on stdout; keep stdout for the JSON.
with contextlib.redirect_stdout(sys.stderr):
    import irsim

NUMBER = r"(-?[0-9.eE+-]+)"


def parse_map(text):
    """start (x, y, heading), target (x, y), obstacles [(x, y, r)] of a hybridnav RON map."""
    start = re.search(r"start:\s*\(\s*x:\s*" + NUMBER + r",\s*y:\s*" + NUMBER + r",\s*heading:\s*" + NUMBER, text)
    target = re.search(r"target:\s*\(\s*x:\s*" + NUMBER + r",\s*y:\s*" + NUMBER, text)
    body = text[text.index("obstacles:"):]
    obstacles = re.findall(r"\(\s*x:\s*" + NUMBER + r",\s*y:\s*" + NUMBER + r",\s*radius:\s*" + NUMBER, body)
    return (
        tuple(float(v) for v in start.groups()),
        tuple(float(v) for v in target.groups()),
        [tuple(float(v) for v in o) for o in obstacles],
    )


def world_yaml(start, target, obstacles, robot_radius, dt):
    xs = [o[0] for o in obstacles] + [start[0], target[0]]
    ys = [o[1] for o in obstacles] + [start[1], target[1]]
    lo, hi = min(min(xs), min(ys)) - 0.5, max(max(xs), max(ys)) + 0.5
    lines = [
        "world:",
        f"  height: {hi - lo}",
        f"  width: {hi - lo}",
        f"  step_time: {dt}",
        f"  sample_time: {dt}",
        f"  offset: [{lo}, {lo}]",
        "  collision_mode: 'stop'",
        "  control_mode: 'auto'",
        "robot:",
        "  - kinematics: {name: 'diff'}",
        f"    shape: {{name: 'circle', radius: {robot_radius}}}",
        f"    state: [{start[0]}, {start[1]}, {start[2]}]",
        f"    goal: [{target[0]}, {target[1]}, 0]",
        "    vel_max: [1.0, 40.0]",
        "    vel_min: [-1.0, -40.0]",
        "obstacle:",
        f"  - number: {len(obstacles)}",
        "    distribution: {name: 'manual'}",
        "    state: [" + ", ".join(f"[{x}, {y}, 0]" for x, y, _ in obstacles) + "]",
        "    shape: [" + ", ".join(f"{{name: 'circle', radius: {r}}}" for _, _, r in obstacles) + "]",
    ]
    return "\n".join(lines) + "\n"


def commands(trace, wheel_base):
    with open(trace) as f:
        rows = list(csv.DictReader(f))
    return [((float(r["vr_mps"]) + float(r["vl_mps"])) / 2, (float(r["vr_mps"]) - float(r["vl_mps"])) / wheel_base) for r in rows]


def irsim_step_us(yaml_path, cmds):
    with contextlib.redirect_stdout(sys.stderr):
        env = irsim.make(str(yaml_path), display=False, log_level="ERROR")
    actions = [np.array([[v], [w]]) for v, w in cmds]
    began = time.perf_counter()
    for a in actions:
        env.step(a)
    elapsed = time.perf_counter() - began
    with contextlib.redirect_stdout(sys.stderr):
        env.end(0)
    return 1e6 * elapsed / len(actions)


def warm_up(seconds):
    """Keeps this process's core busy for `seconds` (pinned: the core its next child runs on)."""
    end = time.perf_counter() + seconds
    while time.perf_counter() < end:
        pass


def hybridnav_step_us(exe, maps_dir, world_batch, runs, warm):
    """The median and the mean of `runs` one-core `stress` runs over the maps (K =
    `world_batch`, or stress's default when None): wall time per step, and the K the report
    says it ran. A shared run lasts about 70 ms, against ir-sim's half minute a round, so one
    run alone would be at the mercy of any short stall. Each run follows `warm` seconds of
    spinning on the core it runs on (pinned, where the platform allows, when `warm` > 0)."""
    batch = [] if world_batch is None else ["--world-batch", str(world_batch)]
    times = []
    pin = warm > 0 and hasattr(os, "sched_setaffinity")
    free = os.sched_getaffinity(0) if pin else None
    if pin:
        # The highest core allowed: core 0 often takes the interrupts.
        os.sched_setaffinity(0, {max(free)})
    try:
        for _ in range(runs):
            warm_up(warm)
            out = subprocess.run(
                [exe, "stress", str(maps_dir), "--jobs", "1", *batch, "--json"],
                capture_output=True, text=True,
            )
            report = json.loads(out.stdout)
            steps = sum(e["steps"] for e in report["episodes"])
            times.append(1e6 * report["wall_time_s"] / steps)
    finally:
        if pin:
            os.sched_setaffinity(0, free)
    return statistics.median(times), statistics.fmean(times), report["world_batch"]


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--hybridnav", required=True)
    p.add_argument("--seeds", type=int, default=48)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--world-batch", type=int, default=None, help="K per world (default: stress's)")
    p.add_argument("--hybridnav-runs", type=int, default=5, help="hybridnav runs per round (their median and mean)")
    p.add_argument("--warm-up", type=float, default=0.3, help="seconds of spinning before each hybridnav run")
    p.add_argument("--robot-radius", type=float, default=0.035)
    p.add_argument("--wheel-base", type=float, default=0.053)
    args = p.parse_args()
    if args.hybridnav_runs < 1 or args.repeats < 1:
        p.error("--hybridnav-runs and --repeats must be at least 1")
    if not math.isfinite(args.warm_up) or args.warm_up < 0:
        p.error("--warm-up must be a finite number of seconds, at least 0")
    exe = args.hybridnav
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        maps_dir = tmp / "maps"
        maps_dir.mkdir()
        worlds = []
        for seed in range(1, args.seeds + 1):
            map_path, trace = maps_dir / f"map-{seed:03}.ron", tmp / f"trace-{seed}.csv"
            gen = [exe, "gen", "--seed", str(seed), "--density", "dense", "--obstacles", "30"]
            text = subprocess.run(gen, capture_output=True, text=True, check=True).stdout
            map_path.write_text(text)
            subprocess.run([exe, "run", str(map_path), "--trace", str(trace)], capture_output=True, check=False)
            start, target, obstacles = parse_map(text)
            yaml_path = tmp / f"world-{seed}.yaml"
            yaml_path.write_text(world_yaml(start, target, obstacles, args.robot_radius, 0.01))
            worlds.append((seed, len(obstacles), yaml_path, commands(trace, args.wheel_base)))
        steps_total = sum(len(cmds) for *_, cmds in worlds)
        # Interleaved rounds, each timing both sides: the machine's speed drifts over a run,
        # so each round's ratio compares like with like, and the medians are reported.
        per_scene = {seed: [] for seed, *_ in worlds}
        rounds = []
        for _ in range(args.repeats):
            irsim_total = 0.0
            for seed, _, yaml_path, cmds in worlds:
                theirs = irsim_step_us(yaml_path, cmds)
                per_scene[seed].append(theirs)
                irsim_total += theirs * len(cmds)
            theirs = irsim_total / steps_total
            alone, alone_mean, _ = hybridnav_step_us(exe, maps_dir, 1, args.hybridnav_runs, args.warm_up)
            shared, shared_mean, k = hybridnav_step_us(
                exe, maps_dir, args.world_batch, args.hybridnav_runs, args.warm_up)
            rounds.append({"irsim_step_us": theirs,
                           "hybridnav_step_us_k1": alone, "hybridnav_step_us_k1_mean": alone_mean,
                           "hybridnav_step_us_shared": shared, "hybridnav_step_us_shared_mean": shared_mean,
                           "ratio_k1": theirs / alone, "ratio_k1_mean": theirs / alone_mean,
                           "ratio_shared": theirs / shared, "ratio_shared_mean": theirs / shared_mean})
    scenes = [{"seed": seed, "obstacles": n, "steps": len(cmds), "irsim_step_us": statistics.median(per_scene[seed])}
              for seed, n, _, cmds in worlds]
    median = lambda key: statistics.median(r[key] for r in rounds)
    result = {
        "irsim_version": getattr(irsim, "__version__", ""),
        "scenes": scenes,
        "steps": steps_total,
        "warm_up_s": args.warm_up,
        "rounds": rounds,
        "irsim_step_us": median("irsim_step_us"),
        "hybridnav_step_us_k1": median("hybridnav_step_us_k1"),
        "world_batch": k,
        "hybridnav_step_us_shared": median("hybridnav_step_us_shared"),
        "ratio_k1": median("ratio_k1"),
        "ratio_shared": median("ratio_shared"),
        "hybridnav_step_us_k1_mean": median("hybridnav_step_us_k1_mean"),
        "hybridnav_step_us_shared_mean": median("hybridnav_step_us_shared_mean"),
        "ratio_k1_mean": median("ratio_k1_mean"),
        "ratio_shared_mean": median("ratio_shared_mean"),
    }
    json.dump(result, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
