#!/bin/sh
# End-to-end test of `pmm uncertainty` (and `pmm mc --measurement`) on the deep-water
# condition of the shipped Esso Osaka campaign with an [uncertainty] section: the
# formats, the tidy CSV (a header row first, unique names, one row per derivative,
# the same fields in every row), a hand check (0.1 % of speed moves every static
# derivative by 0.2 %), the same numbers on 1 and 2 threads, the chart, bad input.
# Usage: sh e2e_uncertainty.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"

shipped_campaign "$T/c" deep
cat >>"$T/c/campaign.ini" <<'INI'

[uncertainty]
speed = 0.1 %, normal, bias
Y = 0.25 % of reading
N = 0.25 % of reading, rectangular
mass = 0.2 %
timing = 2 ms, rectangular
INI
CA=$T/c/campaign.ini

expect 0 "" "--help" "$PMM" uncertainty --help
for opt in --inputs --draws --seed --threads --coverage --procedure --table --format --plot --quiet; do
	grep -q -- "$opt" "$T/out" && ok || fail "--help does not mention $opt"
done

expect 0 "" "text" "$PMM" uncertainty -n 0 -j 1 "$CA"
grep -q "^Y'v " "$T/out" && ok || fail "text: no Y'v row"
grep -q "X'u\." "$T/out" && ok || fail "text: no X'u. row"

expect 0 "" "csv 1 thread" "$PMM" uncertainty -n 2 -j 1 -q -f csv "$CA"
cp "$T/out" "$T/j1.csv"
expect 0 "" "csv 2 threads" "$PMM" uncertainty -n 2 -j 2 -q -f csv "$CA"
cmp -s "$T/out" "$T/j1.csv" && ok || fail "1 and 2 threads differ"
head -1 "$T/j1.csv" | grep -q '^h_T,Fn,equation,term,stage,value,fit_se,u_X,' && ok || fail "csv header: $(head -1 "$T/j1.csv")"
grep -q '^#' "$T/j1.csv" && fail "csv has comment lines" || ok
# unique column names, the same number of fields in every row
head -1 "$T/j1.csv" | tr ',' '\n' | sort | uniq -d | grep -q . && fail "duplicate csv column names" || ok
awk -F, 'NR == 1 { n = NF } NF != n { bad = 1 } END { exit bad }' "$T/j1.csv" && ok || fail "ragged csv"
[ "$(wc -l <"$T/j1.csv")" -gt 30 ] && ok || fail "csv: too few derivatives"
# the hand check: static-stage derivatives move by 2 x 0.1 % with the speed
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	$(c["stage"]) == "static" && $(c["value"]) != 0 {
		q = $(c["u_speed"]) / ($(c["value"]) < 0 ? -$(c["value"]) : $(c["value"]))
		if (q < 0.0019999 || q > 0.0020001) { print "static " $(c["term"]) ": " q; bad = 1 }
	} END { exit bad }' "$T/j1.csv" && ok || fail "speed 0.1 %: a static derivative did not move by 0.2 %"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	$(c["mc_n"]) != 2 { bad = 1 } END { exit bad }' "$T/j1.csv" && ok || fail "csv: Monte Carlo draws missing"

expect 0 "" "csv runs" "$PMM" uncertainty -n 0 -t runs -f csv "$CA"
head -1 "$T/out" | grep -q '^run,mode,h_T,force,component,value,' && ok || fail "runs csv header"
expect 0 "" "markdown" "$PMM" uncertainty -n 0 -f markdown "$CA"
grep -q '^| derivative | value |' "$T/out" && ok || fail "markdown table"
expect 0 "" "latex and the chart" "$PMM" uncertainty -n 0 -t derivatives -f latex --plot "$T/u.svg" "$CA"
grep -q 'begin{tabular}' "$T/out" && ok || fail "latex tabular"
[ -s "$T/u.svg" ] && ok || fail "no chart written"

# bad usage and bad input: exit 2 with a message naming the file and line
expect 2 "" "csv with both tables" "$PMM" uncertainty -f csv -t both "$CA"
expect 2 "" "missing inputs file" "$PMM" uncertainty -u "$T/none.ini" "$CA"
printf '[uncertainty]\nspeed = 0.1 %%, gaussian\n' >"$T/bad.ini"
expect 2 "" "bad distribution" "$PMM" uncertainty -n 0 -u "$T/bad.ini" "$CA"
grep -q "bad.ini:2:.*gaussian" "$T/err" && ok || fail "message: $(cat "$T/err")"
printf '[uncertainty]\ntemperature = 0.2 K\n' >"$T/bad2.ini"
expect 2 "" "temperature without the water temperature" "$PMM" uncertainty -n 0 -u "$T/bad2.ini" "$CA"
grep -q "water_temperature" "$T/err" && ok || fail "message: $(cat "$T/err")"

# pmm mc draws from the combined covariance
expect 0 "" "mc --measurement" "$PMM" mc --measurement -n 4 -q -d 11.9 -m zigzag:20/20 -f text "$CA"
grep -q "measurement covariance" "$T/out" && ok || fail "mc --measurement does not say so"
expect 2 "" "mc --measurement --method bootstrap" "$PMM" mc --measurement -M bootstrap "$CA"

e2e_end
