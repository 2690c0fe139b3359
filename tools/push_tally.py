#!/usr/bin/env python3
"""Push-survival tally of the scripted walk: lateral chest pushes of 0.2 s at three times around a left swing
(8.55, 8.75, 9.0 s), to both sides, at 30, 50 and 68 N; each run observed to 14 s. Prints one line per run and
the survived count per force. A single pushed run is chaotic (a few mm change the outcome), so compare tallies.

  tools/push_tally.py [--config FILE] [--adjust none|mpc|rhp] [--jobs 2] [--stylewalk build/apps/stylewalk]
                      [--out /tmp/push_tally]

FILE is any stylewalk config (e.g. config/scenarios/authors_nmpc.toml); --adjust overrides its adjustment.mode.
"""
import argparse
import concurrent.futures
import os

from walk_run import walk_summary

FORCES = (30, 50, 68)
TIMES = (8.55, 8.75, 9.0)
SIDES = ("left", "right")


def run(args, force, t, side):
    out = os.path.join(args.out, f"{force}N_{t:.2f}s_{side}")
    walk = ["--duration", "14", "--push", f"t={t:.2f},f={force},dur=0.2,dir={side},body=chest"]
    walk += ["--config", args.config] if args.config else []
    walk += ["--adjust", args.adjust] if args.adjust else []
    s = walk_summary(args.stylewalk, walk, out, "push_tally")
    return force, t, side, s["fell"], s.get("fall_time_s"), s.get("max_step_adjustment_m", 0.0)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--config")
    p.add_argument("--adjust", choices=("none", "mpc", "rhp"))
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--stylewalk", default="build/apps/stylewalk")
    p.add_argument("--out", default="/tmp/push_tally")
    args = p.parse_args()
    cases = [(f, t, s) for f in FORCES for t in TIMES for s in SIDES]
    survived = {f: 0 for f in FORCES}
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as ex:
        for force, t, side, fell, t_fall, adj in ex.map(lambda c: run(args, *c), cases):
            survived[force] += not fell
            fall = f"fell at {t_fall:.2f} s" if fell else "survived"
            print(f"{force:3d} N at {t:.2f} s to the {side:5s}: {fall:17s} largest step adjustment {adj * 100:.1f} cm",
                  flush=True)
    per = len(TIMES) * len(SIDES)
    print("survived: " + ", ".join(f"{f} N {survived[f]}/{per}" for f in FORCES))


if __name__ == "__main__":
    main()
