#!/bin/sh
# The shipped simman-like campaign is exactly what tests/gen_simman.c writes
# from testdata/simman-like/true-model.csv: regenerate it into a temporary
# folder and compare every generated file byte for byte (README.md and the
# model are the inputs, not compared). Run as: sh simman_data.sh GEN SOURCE_DIR
set -u
GEN=$1
SRC=$2
D=$SRC/testdata/simman-like
T=$(mktemp -d "${TMPDIR:-/tmp}/pmm_simman.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT
"$GEN" "$D/true-model.csv" "$T/out" || { echo "FAIL: gen_simman exited $?"; exit 1; }
fail=0
for f in campaign.ini runs.csv tolerances.csv; do
	cmp "$D/$f" "$T/out/$f" || { echo "FAIL: $f differs from the regenerated one"; fail=1; }
done
n=0
for f in "$T"/out/logs/*.csv; do
	b=$(basename "$f")
	cmp "$D/logs/$b" "$f" || { echo "FAIL: logs/$b differs from the regenerated one"; fail=1; }
	n=$((n + 1))
done
# no stale logs: every shipped log is one the generator writes
for f in "$D"/logs/*.csv; do
	[ -f "$T/out/logs/$(basename "$f")" ] || { echo "FAIL: logs/$(basename "$f") is not generated"; fail=1; }
done
[ "$n" -gt 0 ] || { echo "FAIL: no logs generated"; fail=1; }
# the committed data stay small
size=$(du -sk "$D" | awk '{print $1}')
[ "$size" -lt 2048 ] || { echo "FAIL: testdata/simman-like holds ${size} KiB, more than 2 MiB"; fail=1; }
[ $fail -eq 0 ] && echo "ok: campaign.ini, runs.csv, tolerances.csv and $n logs regenerate byte for byte (${size} KiB)"
exit $fail
