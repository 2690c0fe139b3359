#!/usr/bin/env python3
"""The endurance table of docs/results.md: `stylewalk walk --planner mann --adjust MODE --joystick random:S
--duration 600` for each mode and seed, run under /usr/bin/time for the peak RSS; one markdown row per run.

  tools/endurance_table.py [--stylewalk build/apps/stylewalk] [--out /tmp/endurance] [--duration 600]
                           [--modes mpc rhp] [--seeds 1 2 3] [--jobs 2] [--config FILE] [--brief]

--brief prints, per mode, how many runs walked the whole duration and the mean time walked (a fall ends a run)
instead of the table: a single run is chaotic, so compare configurations over many seeds.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys


def run(a, mode, seed):
    out = os.path.join(a.out, f"{mode}_{seed}")
    cmd = ["/usr/bin/time", "-f", "%M", a.stylewalk, "walk", "--planner", "mann", "--adjust", mode, "--joystick",
           f"random:{seed}", "--duration", str(a.duration), "--out", out] + (["--config", a.config] if a.config else []) \
        + (["--log-rate", "50", "--quiet"] if a.brief else [])
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"endurance_table: {' '.join(cmd)} failed:\n{done.stderr}")
    rss_mb = int(done.stderr.strip().splitlines()[-1]) / 1024
    with open(os.path.join(out, "summary.json")) as f:
        return mode, seed, json.load(f), rss_mb


def fmt(v, p=1):
    return "—" if v is None else f"{v:.{p}f}"


def row(mode, seed, s, rss_mb):
    fell = s["fell"]
    before = [c for c in s["joystick_schedule"] if not fell or c["t_s"] <= s["fall_time_s"]][-1]
    drift = s["odometry_drift"]
    minutes = drift["per_minute"]
    per_min = f"{minutes[-1]['position_error_m'] / len(minutes):.3f} / {minutes[-1]['yaw_error_deg'] / len(minutes):.2f}" \
        if minutes else "—"
    solves = s["timing"]["adjustment"]["calls"]
    return (f"| {mode} | {seed} | {fmt(s['fall_time_s']) if fell else '**no fall**'} | "
            f"{before['type']} ({before['t_s']:.1f}) | {s['ik_failures']} | {s['solver_failures']} of {solves} | "
            f"{s['steps']} | {s['wall_time_s']:.0f} | {s['realtime_factor']:.2f} | "
            f"{drift['final_position_error_m']:.3f} / {drift['final_yaw_error_deg']:.1f} | {per_min} | "
            f"{s['max_stance_slip_m']:.3f} / {s['max_stance_yaw_slip_deg']:.1f} | {s['log_mb_per_min']:.1f} | "
            f"{rss_mb:.0f} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stylewalk", default="build/apps/stylewalk")
    ap.add_argument("--out", default="/tmp/endurance")
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--modes", nargs="+", default=["mpc", "rhp"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--config", help="a config file for every run")
    ap.add_argument("--brief", action="store_true", help="survived runs and mean time walked per mode")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        jobs = [pool.submit(run, a, m, s) for m in a.modes for s in a.seeds]
        if a.brief:
            done = [j.result() for j in jobs]
            for mode in a.modes:
                walked = [s["fall_time_s"] if s["fell"] else a.duration for m, _, s, _ in done if m == mode]
                print(f"{mode}: {sum(w >= a.duration for w in walked)} of {len(walked)} walk {a.duration:.0f} s, "
                      f"mean {sum(walked) / len(walked):.1f} s [{' '.join(f'{w:.0f}' for w in walked)}]")
            return
        print("| mode | S | fell at (s) | command then (since s) | IK failures | failed NMPC solves | steps | wall (s) "
              "| real-time factor | odometry error at the end (m / deg) | drift per minute (m / deg) | slip (m / deg) "
              "| log MB per minute | peak RSS (MB) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for j in jobs:
            print(row(*j.result()), flush=True)


if __name__ == "__main__":
    main()
