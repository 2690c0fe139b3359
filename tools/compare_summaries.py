#!/usr/bin/env python3
"""Compares two runs' summary.json without the fields that depend on the machine (timing, wall time, real-time
factor, deadline misses, pacing lag, the config file's absolute path): "identical", or each differing key with
both values, and exit 1. For refactorings that must not change behaviour:

  stylewalk demo --out /tmp/before ...   (on the commit before)   stylewalk demo --out /tmp/after ...
  tools/compare_summaries.py /tmp/before/summary.json /tmp/after/summary.json

With --outcomes it compares only what a reordering of floating-point arithmetic must keep: the fall, every push's
survival, and steps and distance within 1 %.
"""
import argparse
import json
import sys

MACHINE = ("timing", "wall_time_s", "realtime_factor", "deadline_misses", "realtime_lag", "config")


def strip(o):
    if isinstance(o, dict):
        return {k: strip(v) for k, v in o.items() if k not in MACHINE}
    if isinstance(o, list):
        return [strip(v) for v in o]
    return o


def outcomes(a, b):
    problems = []
    if a["fell"] != b["fell"]:
        problems.append(f"fell: {a['fell']} | {b['fell']}")
    survived = lambda s: [(p.get("label"), p["survived"]) for p in s["pushes"]]
    if survived(a) != survived(b):
        problems.append(f"pushes survived: {survived(a)} | {survived(b)}")
    for key in ("steps", "distance_m"):
        if abs(a[key] - b[key]) > 0.01 * max(abs(a[key]), abs(b[key]), 1e-9):
            problems.append(f"{key}: {a[key]} | {b[key]} (more than 1 % apart)")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--outcomes", action="store_true", help="compare the outcomes only")
    a = ap.parse_args()
    before, after = (json.load(open(f)) for f in (a.before, a.after))
    if a.outcomes:
        problems = outcomes(before, after)
    else:
        x, y = strip(before), strip(after)
        problems = [f"{k}: {str(x.get(k))[:200]} | {str(y.get(k))[:200]}" for k in sorted(set(x) | set(y))
                    if x.get(k) != y.get(k)]
    print("\n".join(problems) if problems else "identical" if not a.outcomes else "same outcomes")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
