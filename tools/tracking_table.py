#!/usr/bin/env python3
"""The joystick tracking tables of docs/results.md: each preset held for --duration s (after 6 s forward for the
turns and backward, as the data's walk + turn clips start mid-walk, with --from-walk), by `stylewalk generate` and
by `stylewalk walk --planner mann --adjust MODE`, and the stop-and-go schedule; one markdown row per run.

  tools/tracking_table.py [--stylewalk build/apps/stylewalk] [--out /tmp/tracking] [--adjust mpc] [--duration 20]
                          [--only generate|walk] [--config FILE] [--model FILE.mann]
"""
import argparse
import json
import os
import subprocess
import sys

PRESETS = ["forward", "backward", "left", "right", "spot-left", "spot-right"]


def schedule(out, preset, from_walk):
    path = os.path.join(out, f"{preset}{'_from_walk' if from_walk else ''}.toml")
    with open(path, "w") as f:
        if from_walk:
            f.write('[[command]]\nt = 0\npreset = "forward"\n')
        f.write(f'[[command]]\nt = {6 if from_walk else 0}\npreset = "{preset}"\nramp = {1.0 if from_walk else 0}\n')
    return path


def stop_and_go(out, duration):
    path = os.path.join(out, "stop_and_go.toml")
    with open(path, "w") as f:
        for k in range(int(duration / 2)):
            f.write(f'[[command]]\nt = {2 * k}\npreset = "{"forward" if k % 2 == 0 else "stop"}"\n')
    return path


def run(cmd):
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"tracking_table: {' '.join(cmd)} failed:\n{done.stderr}")


def fmt(v, p=3):
    return "—" if v is None else f"{v:.{p}f}"


def row(label, s):
    seg = s["tracking"]["segments"][-1]
    ref = seg.get("reference", {})
    fell = s.get("fell", False)
    return (f"| {label} | {seg['type']} | {fmt(seg['forward_velocity_mps'])} | {fmt(ref.get('forward_velocity_mps'))} | "
            f"{fmt(seg.get('velocity_ratio'), 2)} | {fmt(seg['yaw_rate_deg_s'], 1)} | {fmt(ref.get('yaw_rate_deg_s'), 1)} | "
            f"{fmt(seg.get('yaw_rate_ratio'), 2)} | {s.get('yaw_change_deg', float('nan')):.0f} | {s['steps']} | "
            f"{'**fell** ' + fmt(s['fall_time_s'], 1) if fell else 'no'} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stylewalk", default="build/apps/stylewalk")
    ap.add_argument("--out", default="/tmp/tracking")
    ap.add_argument("--adjust", default="mpc")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--only", choices=["generate", "walk"], help="one of the two tables")
    ap.add_argument("--model", help="a MANN model file instead of the shipped default")
    ap.add_argument("--config", help="a config file for every run (e.g. generation.joystick.builder = \"authors\")")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    print("| run | command | forward (m/s) | reference | ratio | yaw rate (deg/s) | reference | ratio | yaw change (deg) "
          "| steps | fell |\n|---|---|---|---|---|---|---|---|---|---|---|")
    for tool in ["generate", "walk"]:
        if a.only and tool != a.only:
            continue
        for preset in PRESETS:
            for from_walk in ([False, True] if preset != "forward" else [False]):
                sched = schedule(a.out, preset, from_walk)
                dur = a.duration + (6 if from_walk else 0)
                out = os.path.join(a.out, f"{tool}_{os.path.basename(sched)[:-5]}")
                cmd = [a.stylewalk, tool, "--joystick", sched, "--duration", str(dur), "--out", out]
                cmd += ["--no-render"] if tool == "generate" else ["--planner", "mann", "--adjust", a.adjust]
                run(cmd + (["--config", a.config] if a.config else []) + (["--model", a.model] if a.model else []))
                s = json.load(open(os.path.join(out, "summary.json")))
                if tool == "walk":  # the true base's yaw change over the last segment
                    seg = s["tracking"]["segments"][-1]
                    s["yaw_change_deg"] = seg["yaw_rate_deg_s"] * seg["measured_s"] if seg["measured_s"] else 0
                label = f"{tool} {preset}{' after 6 s forward' if from_walk else ''}"
                print(row(label, s), flush=True)
        sched = stop_and_go(a.out, 30)
        out = os.path.join(a.out, f"{tool}_stop_and_go")
        cmd = [a.stylewalk, tool, "--joystick", sched, "--duration", "30", "--out", out]
        cmd += ["--no-render"] if tool == "generate" else ["--planner", "mann", "--adjust", a.adjust]
        run(cmd + (["--config", a.config] if a.config else []) + (["--model", a.model] if a.model else []))
        s = json.load(open(os.path.join(out, "summary.json")))
        segs = s["tracking"]["segments"]
        pulses = [g for g in segs if g["type"] == "forward"]
        stops = [g for g in segs if g["type"] == "stop"]
        print(f"\n{tool} stop-and-go (2 s forward, 2 s stop, 30 s): {s['steps']} steps; pulses with >= 2 steps: "
              f"{sum(g['steps'] + n['steps'] >= 2 for g, n in zip(pulses, stops))}/{len(pulses)} (touchdowns in the "
              f"pulse and the stop after it); stops standing within 2 s: "
              f"{sum(g['stop_latency_s'] is not None and g['stop_latency_s'] <= 2 for g in stops)}/{len(stops)}; "
              f"fell: {s.get('fell', False)}\n",
              flush=True)


if __name__ == "__main__":
    main()
