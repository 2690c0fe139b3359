#!/usr/bin/env bash
# Quick start 1: set up, build, and run the main job. For now the main job is `stylewalk stand` (the walking
# demo replaces it when the whole stack exists): 10 s standing with a 30 N lateral push, then a render.
# Output: out/demo/{log.csv,summary.json,render/}.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
out="$root/out/demo"
"$root/build/apps/stylewalk" stand --duration 10 --push t=3,f=30,dur=0.1,dir=left --out "$out"
"$root/build/apps/stylewalk" render "$out" --no-frames
echo "demo: see $out/summary.json and $out/render/"
