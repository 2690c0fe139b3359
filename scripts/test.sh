#!/usr/bin/env bash
# Quick start 2: set up, build, and run the test suite (ctest). Tests labelled `long` are left out unless
# STYLEWALK_TEST_ALL=1 is set (see README "Tests").
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$root/scripts/setup.sh"
args=(--test-dir "$root/build" --output-on-failure -j "$(nproc)")
[[ "${STYLEWALK_TEST_ALL:-0}" == 1 ]] || args+=(-LE long)
ctest "${args[@]}"
