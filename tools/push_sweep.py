#!/usr/bin/env python3
"""Push-phase sweep of an experiment: the scenario's push LABEL retimed to each of T0, T0 + STEP, ... T1
(`stylewalk walk --retime-push LABEL=T`), everything else as in the file. Prints, per time, whether the run
walked to its end, whether that push was survived (no fall within 3 s) and how far the next landing after it
moved towards it; then the counts. A pushed walk is chaotic (a few mm change the outcome): the counts over a
gait cycle say more about robustness than the one time a scenario file picks.

  tools/push_sweep.py --push B --from 20.0 --to 21.4 [--step 0.2] [--experiment mpc|rhp | --config FILE]
                      [--jobs 2] [--stylewalk build/apps/stylewalk] [--out /tmp/push_sweep]

FILE is a scenario with labelled [[pushes]] (default config/experiments/<experiment>.toml).
"""
import argparse
import concurrent.futures
import os
import sys

from walk_run import walk_summary

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(args, config, t):
    out = os.path.join(args.out, f"{args.push}_{t:.2f}s")
    walk = ["--config", config, "--retime-push", f"{args.push}={t:.3f}"]
    s = walk_summary(args.stylewalk, walk, out, "push_sweep")
    push = next(p for p in s["pushes"] if p.get("label") == args.push)
    nxt = push.get("next_step") or {}
    return t, s["fell"], s.get("fall_time_s"), push["survived"], nxt.get("foot", "none"), nxt.get("towards_push_m", 0.0)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--push", required=True, help="label of the scenario's push")
    p.add_argument("--from", dest="t0", type=float, required=True)
    p.add_argument("--to", dest="t1", type=float, required=True)
    p.add_argument("--step", type=float, default=0.2)
    p.add_argument("--experiment", choices=("mpc", "rhp"), default="mpc")
    p.add_argument("--config")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--stylewalk", default=os.path.join(ROOT, "build/apps/stylewalk"))
    p.add_argument("--out", default="/tmp/push_sweep")
    args = p.parse_args()
    if args.step <= 0 or args.t1 < args.t0:
        sys.exit("push_sweep: need --step > 0 and --to >= --from")
    config = args.config or os.path.join(ROOT, "config", "experiments", f"{args.experiment}.toml")
    times = [round(args.t0 + i * args.step, 3) for i in range(int((args.t1 - args.t0) / args.step + 1e-9) + 1)]
    walked = survived = stepped = 0
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as ex:
        for t, fell, t_fall, ok, foot, towards in ex.map(lambda t: run(args, config, t), times):
            walked += not fell
            survived += ok
            stepped += ok and towards >= 0.02
            outcome = f"fell at {t_fall:.2f} s" if fell else "walked"
            print(f"{args.push} at {t:6.2f} s: {outcome:16s} push {'survived' if ok else 'not survived':12s} "
                  f"next landing ({foot}) {towards * 100:+.1f} cm towards it", flush=True)
    n = len(times)
    print(f"walked to the end {walked}/{n}; push survived {survived}/{n}; survived with the next landing >= 2 cm "
          f"towards it {stepped}/{n}")


if __name__ == "__main__":
    main()
