#!/usr/bin/env python3
"""How soon the robot stands after a stop command, at every moment of the gait cycle (docs/results.md, "Stops").

Two schedules, each run once per stop time:
  abrupt: forward from standing, then `stop` (no ramp) at 6.0 + 0.15 k s, k = 0..11 (1.65 s: more than a gait cycle);
  ramped: the play test's commands (stop, forward from 0.5 s, turn left from 6.5 s, each over play's 0.5 s ramp),
          then a ramped stop at 13.5 + 0.15 k s, k = 0..7.
Each row gives the stop latency of every run (summary.json tracking: stop command to the last touchdown, both feet
down from then on; "-" if still stepping 5 s later, "F" if it fell) and how many stood within 2 s.

  tools/stop_table.py [--stylewalk build/apps/stylewalk] [--out /tmp/stops] [--only generate|walk]
                      [--schedules abrupt,ramped] [--config FILE] [--adjust mpc]
"""
import argparse
import json
import os
import subprocess
import sys


def schedule(kind, t_stop):
    if kind == "abrupt":
        return f'[[command]]\nt = 0\npreset = "forward"\n[[command]]\nt = {t_stop}\npreset = "stop"\n'
    return ('[[command]]\nt = 0\npreset = "stop"\n[[command]]\nt = 0.5\npreset = "forward"\nramp = 0.5\n'
            '[[command]]\nt = 6.5\npreset = "left"\nramp = 0.5\n'
            f'[[command]]\nt = {t_stop}\npreset = "stop"\nramp = 0.5\n')


def latency(a, tool, kind, k):
    t_stop = round((6.0 if kind == "abrupt" else 13.5) + 0.15 * k, 2)
    out = os.path.join(a.out, f"{tool}_{kind}_{k}")
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "schedule.toml")
    with open(path, "w") as f:
        f.write(schedule(kind, t_stop))
    cmd = [a.stylewalk, tool, "--joystick", path, "--duration", str(t_stop + 5), "--out", out]
    cmd += ["--no-render"] if tool == "generate" else ["--planner", "mann", "--adjust", a.adjust]
    cmd += ["--config", a.config] if a.config else []
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"stop_table: {' '.join(cmd)} failed:\n{done.stderr}")
    s = json.load(open(os.path.join(out, "summary.json")))
    if s.get("fell"):
        return "F"
    seg = s["tracking"]["segments"][-1]
    return "-" if seg["stop_latency_s"] is None else seg["stop_latency_s"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stylewalk", default="build/apps/stylewalk")
    ap.add_argument("--out", default="/tmp/stops")
    ap.add_argument("--only", choices=["generate", "walk"])
    ap.add_argument("--schedules", default="abrupt,ramped")
    ap.add_argument("--config", help="a config file for every run (e.g. generation.stop_speedup = 1)")
    ap.add_argument("--adjust", default="mpc")
    a = ap.parse_args()
    print("| run | stop latency per stop time (s) | within 2 s |\n|---|---|---|")
    for tool in ["generate", "walk"]:
        if a.only and tool != a.only:
            continue
        for kind in a.schedules.split(","):
            runs = [latency(a, tool, kind, k) for k in range(12 if kind == "abrupt" else 8)]
            ok = sum(isinstance(x, float) and x <= 2.0 for x in runs)
            cells = " ".join(x if isinstance(x, str) else f"{x:.2f}" for x in runs)
            print(f"| {tool} {kind} | {cells} | {ok} of {len(runs)} |", flush=True)


if __name__ == "__main__":
    main()
