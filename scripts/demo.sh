#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job: `stylewalk stand` (10 s standing with a 30 N lateral push),
# the scripted walk of the trajectory control layer, the walk on the network's plan (MANN -> NMPC -> control,
# config/scenarios/mann_walk.toml), and `stylewalk demo`, the paper's mpc experiment (config/experiments/mpc.toml:
# gamma 0.6, the authors' joystick schedule, pushes A, B, C; see the README for its outcome); all
# rendered. Output: out/demo/{stand,walk,mann,experiment_mpc}/{log.csv,summary.json,render/} and, for the walks,
# report.md with its figures.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
out="$root/out/demo"
sw="$root/build/apps/stylewalk"
"$sw" stand --duration 10 --push t=3,f=30,dur=0.1,dir=left --out "$out/stand"
"$sw" render "$out/stand" --no-frames
"$sw" walk --planner simple --out "$out/walk"
"$sw" render "$out/walk" --no-frames --fps 15
"$sw" walk --config "$root/config/scenarios/mann_walk.toml" --out "$out/mann"
"$sw" render "$out/mann" --no-frames --fps 15
"$sw" demo --out "$out/experiment_mpc"
"$sw" render "$out/experiment_mpc" --no-frames --fps 15
echo "demo: see $out/stand, $out/walk, $out/mann and $out/experiment_mpc (summary.json, report.md, render/contact_sheet.png, render/video.mp4)"
