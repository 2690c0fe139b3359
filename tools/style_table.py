#!/usr/bin/env python3
"""The per-style table of docs/results.md ("Styles"): for each style of a style-conditioned model, `stylewalk
generate --joystick forward` (20 s), `stylewalk walk --planner mann --adjust mpc` (20 s forward) and `stylewalk demo`
(the mpc experiment), two at a time; one markdown row per style.

  tools/style_table.py [--stylewalk build/apps/stylewalk] [--model models/mann/styles.mann] [--out /tmp/styles]
                       [--styles normal,active,...]
"""
import argparse
import json
import os
from concurrent.futures import ThreadPoolExecutor

from tracking_table import run

STYLES = "normal,active,elderly,exhausted,feminine,masculine,youthful"


def one(a, style):
    base = [a.stylewalk]
    common = ["--style", style, "--model", a.model]
    g, w, d = (os.path.join(a.out, f"{k}_{style}") for k in ("generate", "walk", "demo"))
    run(base + ["generate", "--joystick", "forward", "--duration", "20", "--no-render", "--out", g] + common)
    run(base + ["walk", "--planner", "mann", "--adjust", "mpc", "--duration", "20", "--no-report", "--out", w] + common)
    run(base + ["demo", "--quiet", "--out", d] + common)
    gs, ws, ds = (json.load(open(os.path.join(x, "summary.json"))) for x in (g, w, d))
    gseg, wseg = gs["tracking"]["segments"][0], ws["tracking"]["segments"][0]
    walk = (f"fell {ws['fall_time_s']:.1f} s, {ws['steps']} steps" if ws["fell"]
            else f"no, {wseg['forward_velocity_mps']:.3f}, {ws['steps']}")
    survived = " ".join(p["label"] for p in ds["pushes"] if p["survived"]) or "none"
    demo = (f"fell {ds['fall_time_s']:.1f} s; {survived}" if ds["fell"] else f"no fall; {survived}")
    return (f"| {style} | {gseg['forward_velocity_mps']:.3f}, {gseg.get('velocity_ratio') or 0:.2f}, {gs['steps']} | "
            f"{walk} | {demo} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--stylewalk", default="build/apps/stylewalk")
    ap.add_argument("--model", default="models/mann/styles.mann")
    ap.add_argument("--out", default="/tmp/styles")
    ap.add_argument("--styles", default=STYLES)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    print("| style | generate: forward (m/s), ratio, steps | walk mpc 20 s: fell, forward (m/s), steps | "
          "demo (mpc): fell, pushes survived |\n|---|---|---|---|")
    with ThreadPoolExecutor(2) as pool:
        for row in pool.map(lambda s: one(a, s), a.styles.split(",")):
            print(row, flush=True)


if __name__ == "__main__":
    main()
