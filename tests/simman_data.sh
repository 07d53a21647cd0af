#!/bin/sh
# The shipped simman-like campaign is exactly what tests/gen_simman.c writes
# from testdata/simman-like/true-model.csv: regenerate it into a temporary
# folder and compare every generated file byte for byte (README.md and the
# model are the inputs, not compared). Run as: sh simman_data.sh GEN SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
GEN=$PMM
D=$SRC/testdata/simman-like
"$GEN" "$D/true-model.csv" "$T/out" || { echo "FAIL: gen_simman exited $?"; exit 1; }
for f in campaign.ini runs.csv tolerances.csv; do
	cmp "$D/$f" "$T/out/$f" && ok || fail "$f differs from the regenerated one"
done
n=0
for f in "$T"/out/logs/*.csv; do
	b=$(basename "$f")
	cmp "$D/logs/$b" "$f" && ok || fail "logs/$b differs from the regenerated one"
	n=$((n + 1))
done
# no stale logs: every shipped log is one the generator writes
for f in "$D"/logs/*.csv; do
	[ -f "$T/out/logs/$(basename "$f")" ] && ok || fail "logs/$(basename "$f") is not generated"
done
[ "$n" -gt 0 ] && ok || fail "no logs generated"
# the committed data stay small
size=$(du -sk "$D" | awk '{print $1}')
[ "$size" -lt 2048 ] && ok || fail "testdata/simman-like holds ${size} KiB, more than 2 MiB"
[ "$fails" -eq 0 ] && echo "campaign.ini, runs.csv, tolerances.csv and $n logs regenerate byte for byte (${size} KiB)"
e2e_end
