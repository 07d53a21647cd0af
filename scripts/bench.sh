#!/bin/sh
# Runs every benchmark program of bench/ (built into BUILD/bench) and prints
# their figures. Usage: scripts/bench.sh BUILD
set -eu
build=${1:-build}
for b in "$build"/bench/bench_*; do
	[ -x "$b" ] || continue
	echo "== $(basename "$b")"
	"$b"
done
