#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job. For now the main job is `stylewalk stand` (10 s standing with
# a 30 N lateral push), followed by the scripted walk of the trajectory control layer; both are rendered.
# Output: out/demo/{stand,walk}/{log.csv,summary.json,render/}.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
out="$root/out/demo"
sw="$root/build/apps/stylewalk"
"$sw" stand --duration 10 --push t=3,f=30,dur=0.1,dir=left --out "$out/stand"
"$sw" render "$out/stand" --no-frames
"$sw" walk --planner simple --out "$out/walk"
"$sw" render "$out/walk" --no-frames --fps 15
echo "demo: see $out/stand and $out/walk (summary.json, render/contact_sheet.png, render/video.mp4)"
