#!/bin/sh
# Every CSV output of every command, read back by pandas and by R with default
# arguments (pandas.read_csv(path), read.csv(path)), with column names and
# values checked against the text output of the same command
# (tests/csv_check.py says what each check compares). Needs the Debian
# packages python3-pandas and r-base-core (scripts/deps.sh installs them).
# Run as: sh e2e_csv.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
if ! "$PY" -c 'import pandas' 2>/dev/null || ! command -v Rscript >/dev/null; then
	echo "FAIL: python3-pandas and r-base-core are needed (sh scripts/deps.sh)"
	exit 1
fi
C=$SRC/testdata/esso-osaka/campaign/campaign.ini
M=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
TR=$SRC/testdata/esso-osaka/trials.csv
SIX="v vn v|v| v|v|n vnn vvv"
run() { # output, command...
	out=$1
	shift
	"$@" >"$T/$out" 2>"$T/err" && ok || fail "$*: $(cat "$T/err")"
}
run harmonics.csv "$PMM" harmonics "$C"
run harmonics.txt "$PMM" harmonics -f text "$C"
run linear.csv "$PMM" harmonics --linear "$C"
run linear.txt "$PMM" harmonics --linear -f text "$C"
run fit.csv "$PMM" fit "$C" -e N -m A --h-t 1.5 --terms "$SIX" -f csv --write-rows "$T/rows.csv"
run fit.txt "$PMM" fit "$C" -e N -m A --h-t 1.5 --terms "$SIX"
run refit.csv "$PMM" fit --table "$T/rows.csv" --response response --terms "$SIX" -f csv
# one campaign fit for both: its tables on stdout (CSV) and in DIR; the text
# tables of the model it wrote (the same numbers: they round-trip)
run all-stdout.csv "$PMM" fit --all "$C" -f csv -o "$T/all/"
run all.txt "$PMM" table "$T/all/model.csv"
run rows-all.csv "$PMM" fit "$C" -e X -m A -f csv --write-rows "$T/rows-astern.csv"
run table.csv "$PMM" table "$M" -f csv
run table.txt "$PMM" table "$M"
run sim.csv "$PMM" sim "$M" turn -d 1.5
run sim.txt "$PMM" sim "$M" turn -d 1.5 -f text
run history.csv "$PMM" sim "$M" zigzag -d 11.9 -s both -o history --dt 20
run events.csv "$PMM" sim "$M" zigzag -d 11.9 -o events
run linear-sim.csv "$PMM" sim "$M" linear -d 11.9
run verify.csv "$PMM" verify -f csv "$M" "$TR"
run verify.txt "$PMM" verify "$M" "$TR"
run mc.csv "$PMM" mc -n 4 -d 11.9 -m turn:35 -q --seed 3 --values "$T/mc-values.csv" "$C"
run mc.txt "$PMM" mc -n 4 -d 11.9 -m turn:35 -q --seed 3 -f text "$C"
run sensitivity.csv "$PMM" sensitivity -d 11.9 --iz-k 0.22,0.28 -q "$M"
run sensitivity.txt "$PMM" sensitivity -d 11.9 --iz-k 0.22,0.28 -q -f text "$M"
run remedies.csv "$PMM" remedies -d 11.9 -f csv --manoeuvres-csv "$T/remedies-manoeuvres.csv" "$C"
# no CSV output opens with a comment line, none holds two tables
for f in "$T"/*.csv "$T"/all/*.csv; do
	if head -n 1 "$f" | grep -q '^#' || grep -q '^$' "$f"; then fail "$f is not one table"; else ok; fi
done
"$PY" "$SRC/tests/csv_check.py" "$T" && ok || fail "the CSV outputs read back (tests/csv_check.py, above)"
e2e_end
