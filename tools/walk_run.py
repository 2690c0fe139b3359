"""One `stylewalk walk` run for the tools' push scripts: runs it quietly and returns its summary.json; exits
naming the command and its stderr when stylewalk fails (bad input is never counted as a fall)."""
import json
import os
import subprocess
import sys


def walk_summary(stylewalk, args, out, tool):
    cmd = [stylewalk, "walk", *args, "--out", out]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"{tool}: {' '.join(cmd)} failed:\n{done.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)
