#!/bin/sh
# End-to-end checks of `pmm mc` (and, when present, `pmm sensitivity` and `pmm remedies`): help,
# exit codes (0 ok, 2 bad usage or input), the summary rows, the same numbers on 1 and 2 threads
# and with the same seed, the per-draw values file, the bootstrap's note on single-run modes.
# Run as: sh e2e_mc.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
CA=$SRC/testdata/esso-osaka/campaign/campaign.ini
EX=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
exits 0 "mc --help" "$PMM" mc --help > "$T/out"
grep -q "Usage: pmm mc" "$T/out" && ok || fail "help text"
exits 2 "zero draws" "$PMM" mc --draws 0 "$CA" 2> /dev/null
exits 2 "unknown method" "$PMM" mc --method jackknife "$CA" 2> /dev/null
exits 2 "unknown manoeuvre" "$PMM" mc -m loop:3 "$CA" 2> /dev/null
exits 2 "missing campaign" "$PMM" mc -n 10 "$SRC/no/such/campaign.ini" 2> /dev/null
exits 2 "no such depth" "$PMM" mc -n 10 -d 3.3 -q "$CA" > /dev/null 2>&1
exits 0 "mc 1 thread" "$PMM" mc -n 60 -d 11.9 -j 1 -q --seed 5 "$CA" > "$T/j1" 2> "$T/e1"
exits 0 "mc 2 threads" "$PMM" mc -n 60 -d 11.9 -j 2 -q --seed 5 --values "$T/val" "$CA" > "$T/j2"
grep -q "^11.9,turn 35,tactical diameter,m," "$T/j1" && ok || fail "tactical diameter row"
grep -q "^11.9,zigzag 20/20 starboard first,overshoot 1,deg," "$T/j1" && ok || fail "overshoot row"
grep -q "60 of 60 draws completed" "$T/e1" && ok || fail "draw counts (on stderr)"
head -n 1 "$T/j1" | grep -q "^h/T,manoeuvre,measure," && ! grep -q "^#" "$T/j1" && ok || fail "the CSV is not one table"
grep -v "^# pmm" "$T/j1" > "$T/a"; grep -v "^# pmm" "$T/j2" > "$T/b"
cmp -s "$T/a" "$T/b" && ok || fail "1 and 2 threads differ"
[ "$(grep '^11.9,turn 35,' "$T/val" | cut -d, -f3 | sort -u | wc -l)" = 60 ] && ok || fail "values file draws"
[ "$(grep -c '^11.9,turn 35,[0-9]*,tactical diameter,m,' "$T/val")" = 60 ] && ok || fail "values file rows"
"$PMM" mc -n 60 -d 11.9 -q --seed 6 "$CA" | grep -v "^# pmm" > "$T/c"
cmp -s "$T/a" "$T/c" && fail "seeds 5 and 6 give the same output" || ok
exits 0 "bootstrap" "$PMM" mc -M bootstrap -n 30 -d 1.2 -m turn:35 -q -f text "$CA" > "$T/out"
# both surge runs of h/T 1.2 enter (the snr verdict judges the estimate,
# issue 13): no mode is left with a single run to resample
grep -q "mode F has a single run" "$T/out" && fail "bootstrap note: a surge run left out" || ok
grep -qi "nan" "$T/j1" && fail "NaN in the summary" || ok
# the crash stop: the ahead coefficients drawn, the fitted astern block laid over them
exits 0 "mc stop" "$PMM" mc -n 20 -d 11.9 -V 3.5 -m stop:35 -q "$CA" > "$T/out"
grep -q "^11.9,stop 35,track reach,m," "$T/out" && ok || fail "stop track reach row"
grep -q "^11.9,stop 35,astern overlay,-,1,1,0,1,1,20" "$T/out" && ok || fail "stop without the astern block"
exits 2 "stop rudder beyond 90" "$PMM" mc -m stop:95 "$CA" 2> /dev/null
if "$PMM" --help | grep -q "^  sensitivity"; then
	exits 0 "sensitivity" "$PMM" sensitivity -d 11.9 --iz-k 0.22,0.28 --xg 0 --rate 2.33 --eta default -q "$EX" > "$T/out"
	grep -q "radius of gyration" "$T/out" && ok || fail "sensitivity rows"
	exits 2 "sensitivity bad radius" "$PMM" sensitivity --iz-k -1 "$EX" 2> /dev/null
fi
if "$PMM" --help | grep -q "^  remedies"; then
	exits 0 "remedies" "$PMM" remedies -d 11.9 -f text "$CA" > "$T/out"
	grep -q "ridge" "$T/out" && ok || fail "remedies ridge rows"
	grep -q "tsvd" "$T/out" && ok || fail "remedies tsvd rows"
fi
e2e_end
