#!/bin/sh
# End-to-end tests of the test-condition rules (docs/campaign-format.md, "Test
# conditions") on the small steady campaigns of testdata/conditions/ (written by
# its generate.py from a known prime-system model):
# - a campaign whose measured speeds scatter by +-0.4 % forms one condition, not
#   three, and recovers the derivatives of the scatter-free campaign;
# - group_tolerance groups nominal speeds; speed_tolerance refuses a run;
# - a carriage speed logged in mm/s under a map that says m/s is refused, naming
#   the run and both speeds;
# - an under-determined condition is left out with a note (rows against terms,
#   the missing mode), the other condition is fitted, exit 0;
# - --condition picks one condition, by name or by h/T,Fn;
# - a rudder series at five speeds at constant n pools into one condition with
#   eta = (n/n0)(U0/U) (checked against eta computed by hand from the logs) and
#   recovers the model's X'0, X'eta, X'eta eta, Y'delta, Y'delta eta.
# Usage: sh e2e_conditions.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
D=$SRC/testdata/conditions
TERMS="--select none --format csv"
fit_all() { "$PMM" fit --all "$@" --x-terms "0 vv dd" --y-terms "v vvv d" --n-terms "v vvv d" $TERMS; }

# the model of generate.py at eta = 1: X'vv, X'dd, Y'v, Y'vvv, Y'd = Yd + Ydn, N'v, N'vvv, N'd
REF='X vv -0.025 X dd -0.006 Y v -0.25 Y vvv -1.2 Y d 0.08 N v -0.08 N vvv -0.15 N d -0.04'
# check_model CSV TOL: every reference term within TOL (relative)
check_model() {
	awk -F, -v ref="$REF" -v tol="$2" '
		NR == 1 { for (j = 1; j <= NF; j++) c[$j] = j; next }
		{ v[$c["equation"] " " $c["term"]] = $c["estimate"]; conds[$c["h_T"] " " $c["Fn"]] = 1 }
		END {
			n = split(ref, r, " ")
			for (i = 1; i <= n; i += 3) {
				k = r[i] " " r[i + 1]; want = r[i + 2]
				if (!(k in v)) { print "no " k; bad = 1; continue }
				d = v[k] - want; if (d < 0) d = -d
				if (d > tol * (want < 0 ? -want : want)) { print k " = " v[k] ", expected " want; bad = 1 }
			}
			exit bad
		}' "$1"
}

# 1. speed scatter of +-0.4 %: one condition, the clean campaign's derivatives
fit_all "$D/clean/campaign.ini" >"$T/clean.csv" 2>"$T/clean.err" || fail "clean fit: $(cat "$T/clean.err")"
fit_all "$D/scatter/campaign.ini" >"$T/scatter.csv" 2>"$T/scatter.err" || fail "scatter fit: $(cat "$T/scatter.err")"
grep -q "^pmm fit: 1 condition formed" "$T/scatter.err" && ok || fail "scatter: not one condition: $(cat "$T/scatter.err")"
grep -qF "h/T 10 Fn 0.2258: 13 runs (A 7, B 6); U 0.996 to 1.004 m/s" "$T/scatter.err" && ok ||
	fail "scatter: the printed condition: $(cat "$T/scatter.err")"
[ "$(tail -n +2 "$T/scatter.csv" | cut -d, -f2,3 | sort -u)" = "10,0.2258" ] && ok || fail "scatter: conditions in the table"
check_model "$T/clean.csv" 1e-3 >"$T/msg" && ok || fail "clean: the model: $(cat "$T/msg")"
check_model "$T/scatter.csv" 1e-3 >"$T/msg" && ok || fail "scatter: the model: $(cat "$T/msg")"
# the same derivatives as the scatter-free campaign: the prime means are equal
paste -d, "$T/clean.csv" "$T/scatter.csv" | awk -F, 'NR > 1 { d = $6 - $14; if (d < 0) d = -d; s = $6 < 0 ? -$6 : $6
	if (d > 1e-6 * s + 1e-12) { print $1 " " $5 ": " $6 " against " $14; bad = 1 } } END { exit bad }' >"$T/msg" &&
	ok || fail "scatter against clean: $(cat "$T/msg")"

# a condition without dynamic runs: fitted without the terms they identify, and said so
expect 0 "condition h/T 10 Fn 0.2258: equation Y fitted without its terms v. r. r r|r| vvr vrr: no dynamic run identifies them (runs: A 7, B 6; missing modes: C (pure sway), D (yaw), E (combined sway and yaw))" \
	"the dynamic terms' note" "$PMM" fit --all "$D/clean/campaign.ini"

# 2. the tolerances: [conditions] speed_tolerance refuses the 0.4 % runs by name
mkdir -p "$T/tol" && cp -r "$D/scatter/logs" "$D/scatter/runs.csv" "$T/tol/"
{ cat "$D/scatter/campaign.ini"; printf '[conditions]\nspeed_tolerance = 0.3 %%\n'; } >"$T/tol/campaign.ini"
expect 2 "run 'A1' (condition h/T 10 Fn 0.2258): mean carriage speed 1.004 m/s, nominal 1 m/s" \
	"speed_tolerance 0.3 %" "$PMM" harmonics "$T/tol/campaign.ini"
# nominal speeds 1.0 and 1.003 (one run listed at its measured speed): one
# condition within the default group_tolerance of 1 %, two within 0.1 %
mkdir -p "$T/grp" && cp -r "$D/scatter/logs" "$T/grp/"
sed 's/^A1,logs\/A1.csv,A,10,1.0,/A1,logs\/A1.csv,A,10,1.003,/' "$D/scatter/runs.csv" >"$T/grp/runs.csv"
cp "$D/scatter/campaign.ini" "$T/grp/campaign.ini"
expect 0 "1 condition formed" "group_tolerance 1 %" fit_all "$T/grp/campaign.ini"
printf '[conditions]\ngroup_tolerance = 0.001\n' >>"$T/grp/campaign.ini"
expect 0 "2 conditions formed" "group_tolerance 0.1 %" fit_all "$T/grp/campaign.ini"
printf 'speed_tolerance = 60 %%\n' >>"$T/grp/campaign.ini"
expect 2 "[conditions] speed_tolerance: expected a tolerance above 0 and below 50 %" "speed_tolerance 60 %" \
	"$PMM" harmonics "$T/grp/campaign.ini"

# 3. a speed logged in mm/s under a map in m/s: refused, the run and both values named
for cmd in harmonics "fit --all"; do
	expect 2 "run 'B3' (condition h/T 10 Fn 0.2258): mean carriage speed 1000 m/s, nominal 1 m/s" \
		"mm/s speed, pmm $cmd" "$PMM" $cmd "$D/mm-per-s/campaign.ini"
done

# 4. an under-determined condition left out with its note; the other fitted, exit 0
expect 0 "condition h/T 1.5 Fn 0.2258: equation Y left out: its static stage has 2 observation rows for 3 candidate terms (runs: A 2; missing modes: B (static rudder), G (static drift and rudder))" \
	"under-determined condition" fit_all "$D/underdetermined/campaign.ini"
grep -qF "condition h/T 1.5 Fn 0.2258 left out: the data determine none of its equations" "$T/err" && ok ||
	fail "under-determined: the condition's note: $(cat "$T/err")"
[ "$(tail -n +2 "$T/out" | cut -d, -f2,3 | sort -u)" = "10,0.2258" ] && ok || fail "under-determined: the fitted conditions: $(cat "$T/out")"
check_model "$T/out" 1e-3 >"$T/msg" && ok || fail "under-determined: the deep condition: $(cat "$T/msg")"
# one equation, every condition: the same note, the deep one fitted
expect 0 "h/T 1.5, Fn 0.2258: 2 runs, 2 rows: 2 observation rows for 3 terms: too few runs for the model (need more rows than terms); runs: A 2; missing modes: B (static rudder)" \
	"pmm fit -e Y: the under-determined condition" "$PMM" fit "$D/underdetermined/campaign.ini" -e Y -m AB --terms "v vvv d"
# --condition picks one: h/T,Fn; a condition that is not there is a usage error listing them
expect 0 "1 condition formed" "--condition 10,0.2258" fit_all "$D/underdetermined/campaign.ini" --condition 10,0.2258
[ "$(tail -n +2 "$T/out" | cut -d, -f2,3 | sort -u)" = "10,0.2258" ] && ok || fail "--condition: the fitted condition"
expect 2 "no condition of the campaign could be fitted: condition h/T 1.5 Fn 0.2258: equation X left out" \
	"--condition on the under-determined one" fit_all "$D/underdetermined/campaign.ini" --condition 1.5,0.2258
expect 2 "--condition '2,0.1': no such condition with runs" "--condition absent" \
	fit_all "$D/underdetermined/campaign.ini" --condition 2,0.1
expect 0 "" "pmm fit -e N --condition" "$PMM" fit "$D/underdetermined/campaign.ini" -e N -m AB --condition 1.5,0.2258 --terms "v"
grep -q "h/T 1.5, Fn 0.2258: 2 runs" "$T/out" && ! grep -q "h/T 10" "$T/out" && ok || fail "pmm fit -e N --condition: $(cat "$T/out")"

# 5. the speed series pooled through eta = (n/n0)(U0/U), n = n0 = 10 rps, U0 = 1 m/s
"$PMM" harmonics "$D/pooled/campaign.ini" >"$T/h.csv" 2>"$T/err" || fail "pooled harmonics: $(cat "$T/err")"
for f in "$D"/pooled/logs/*.csv; do
	id=$(basename "$f" .csv)
	# eta by hand: the log's mean speed over the steady window, which is the record's
	# last 90 % (steady_skip 10 %): here the speeds are constant, so the whole mean
	awk -F, -v id="$id" 'NR > 1 { s += $2; n++ } END { printf "%s %.10f\n", id, 1.0 / (s / n) }' "$f"
done | sort >"$T/eta.hand"
awk -F, '/^#/ { next } !h { for (j = 1; j <= NF; j++) c[$j] = j; h = 1; next }
	{ printf "%s %.10f\n", $c["run"], $c["eta"] }' "$T/h.csv" | sort >"$T/eta.pmm"
[ "$(wc -l <"$T/eta.hand")" -eq 22 ] && ok || fail "pooled: 22 runs expected"
join "$T/eta.hand" "$T/eta.pmm" | awk '{ d = $2 - $3; if (d < 0) d = -d; if (d > 1e-9) { print; bad = 1 } } END { exit bad }' \
	>"$T/msg" && ok || fail "pooled: eta against (n/n0)(U0/U) by hand: $(cat "$T/msg")"
"$PMM" fit --all "$D/pooled/campaign.ini" --x-terms "0 n nn vv dd" --y-terms "v vvv d dn" --n-terms "v vvv d dn" \
	$TERMS -o "$T/pooled-model.csv" >"$T/pooled.csv" 2>"$T/err" || fail "pooled fit: $(cat "$T/err")"
grep -qF "series (h/T 10, Fn 0.2258): 22 runs (A 7, B 15); U0 1 m/s, n0 10 rps; U 0.7972 to 1.201 m/s; eta 0.833 to 1.254" "$T/err" &&
	ok || fail "pooled: the printed condition: $(cat "$T/err")"
REF='X 0 -0.012 X n -0.003 X nn 0.015 X vv -0.025 Y d 0.05 Y dn 0.03 N d -0.025 N dn -0.015 Y v -0.25'
check_model "$T/pooled.csv" 2e-3 >"$T/msg" && ok || fail "pooled: the model: $(cat "$T/msg")"
grep -q "^condition,10,0.2258,ahead,U0,1,.*reference speed U0" "$T/pooled-model.csv" && ok || fail "pooled: the model's speed is not U0: $(grep U0 "$T/pooled-model.csv")"
# pool = no: the runs at other speeds are refused by name
mkdir -p "$T/nopool" && cp -r "$D/pooled/logs" "$D/pooled/runs.csv" "$T/nopool/"
sed 's/^pool = yes/pool = no/' "$D/pooled/campaign.ini" >"$T/nopool/campaign.ini"
expect 2 "run 'B08-20': nominal speed 0.8 m/s, but its condition 'series' has U0 = 1 m/s" "pool = no" \
	"$PMM" harmonics "$T/nopool/campaign.ini"
sed 's/^propeller_rate = 10 rps//' "$D/pooled/campaign.ini" >"$T/nopool/campaign.ini"
expect 2 "[condition series] has pool = yes and needs propeller_rate" "pool without n0" \
	"$PMM" harmonics "$T/nopool/campaign.ini"
sed 's/,series$/,serie/' "$D/pooled/runs.csv" >"$T/nopool/runs.csv"
cp "$D/pooled/campaign.ini" "$T/nopool/campaign.ini"
expect 2 "run 'A1': unknown condition 'serie' (the campaign's [condition NAME] sections: series)" \
	"unknown condition" "$PMM" harmonics "$T/nopool/campaign.ini"

e2e_end
