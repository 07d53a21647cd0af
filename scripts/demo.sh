#!/bin/sh
# The demo: the main job of pmm on the shipped, simulated Esso Osaka campaign.
# Usage: scripts/demo.sh PATH/TO/pmm
set -eu
pmm=${1:-build/pmm}
here=$(cd "$(dirname "$0")/.." && pwd)
campaign="$here/testdata/esso-osaka/campaign/campaign.ini"
out="$here/out/demo"
mkdir -p "$out"

echo "== pmm harmonics: every run of the simulated Esso Osaka campaign (3 depths)"
"$pmm" harmonics "$campaign" > "$out/harmonics.csv"
echo "   $(grep -vc '^#' "$out/harmonics.csv") lines (header + runs) written to out/demo/harmonics.csv"
echo
echo "== the pure-sway and yaw runs, for people (coefficients x 1e5)"
"$pmm" harmonics --format text "$campaign" | grep -E '^(#|run| *$|[^ ]+ +[CDEF] )' | head -n 40
echo
echo "== linear derivatives from pure sway and pure yaw, per depth (x 1e5)"
"$pmm" harmonics --linear --format text "$campaign" | tee "$out/linear.txt"
echo
echo "demo: outputs in $out"
