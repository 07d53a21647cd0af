#!/bin/sh
# End-to-end test of the simman-like campaign (testdata/simman-like/README.md):
# a SIMMAN-style series of steady captive tests on a known model (static
# drift to +-30 deg, static rudder at six carriage speeds at one propeller
# rate, drift and rudder combined (mode G), a rotating arm at four radii with
# drift (mode H), repeats, +-0.5 % speed scatter, logs and a steady-force
# table in one runs list). Checks, against the known model true-model.csv:
#   - pmm check and pmm harmonics accept every run, none flagged;
#   - pmm fit --all forms ONE condition ('deep', U0 1.179 m/s, the speed
#     series pooled through eta = (n/n0)(U0/U): eta 0.9 to 1.67), prints
#     Tables 3-5 and names the condition;
#   - the fitted coefficients are the model's within the tolerances derived
#     from the noise (tolerances.csv, rows `full`: 4 Monte Carlo standard
#     deviations); every term with expected t >= 10 is kept, no term the
#     model lacks is kept (vn, vvn: the eta-children of v and vv, aliased
#     with them because the drift runs all run at eta = 1 +- 0.5 %: the
#     parent stays), with both procedures;
#   - the repeats' scatter is reported (groups A-zero, G-8/15, H-23/4 marked
#     in the runs list; A 8 deg and B 10 deg repeated unmarked).
# It needs issue 14's named conditions and pooling, steady-force tables,
# modes G and H and repeats: it lives in tests/pending/ until they are
# merged (the e2e_*.sh glob of tests/CMakeLists.txt does not look here).
# Usage: sh e2e_simman.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
D=$(cd "$SRC/testdata/simman-like" && pwd) || exit 1
C=$D/campaign.ini
TOL=$D/tolerances.csv
CMP=$(cd "$SRC/tests" && pwd)/simman_compare.awk

# the candidate terms: eq. (5)'s (docs/campaign-fit.md) with the drift-rudder
# cross terms of mode G; d|d| left out, because beside d and ddd it is a
# second shape of the same stall that 35 deg of rudder cannot tell apart
XT="0 n nn vv rr dd vr vd vvn ddn"
YT="0 n v r d vn dn v|v| r|r| ddd vvr vrr vvd vdd"

nrun=$(awk -F, '!/^#/ && !h { h = 1; next } !/^#/' "$D/runs.csv" | wc -l)
nlog=$(awk -F, '!/^#/ && !h { h = 1; next } !/^#/ && $2 != ""' "$D/runs.csv" | wc -l)

# 1. the dry run and the analysis: every run accepted, none flagged
"$PMM" check "$C" >"$T/check.out" 2>"$T/check.err" && ok || fail "pmm check exits $?: $(tail -5 "$T/check.err")"
"$PMM" harmonics -f csv "$C" >"$T/h.csv" 2>"$T/h.err" && ok || fail "pmm harmonics exits $?: $(tail -5 "$T/h.err")"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } { print $c["run"] "," $c["flags"] }' "$T/h.csv" >"$T/flags"
nh=$(wc -l <"$T/flags")
[ "$nh" -ge "$nlog" ] && ok || fail "pmm harmonics lists $nh runs, the campaign logs $nlog"
bad=$(awk -F, '$2 != "ok"' "$T/flags" | head -5)
[ -z "$bad" ] && ok || fail "flagged runs in a clean campaign: $bad"

# condition_count MODEL: the number of condition rows of a model file
condition_count() { awk -F, '$1 == "condition"' "$1" | wc -l; }

# 2. the default fit, as a user runs it: one condition, Tables 3-5
"$PMM" fit --all -o "$T/default.csv" "$C" >"$T/default.out" 2>"$T/default.err" && ok ||
	fail "pmm fit --all exits $?: $(tail -5 "$T/default.err")"
if [ -f "$T/default.csv" ]; then
	n=$(condition_count "$T/default.csv")
	[ "$n" -eq 1 ] && ok || fail "pmm fit --all formed $n conditions, expected one: $(awk -F, '$1 == "condition" { printf "h/T %s Fn %s %s; ", $2, $3, $4 }' "$T/default.csv")"
fi
for t in "Table 3" "Table 4" "Table 5"; do
	grep -q "$t" "$T/default.out" && ok || fail "pmm fit --all prints no $t"
done
cat "$T/default.out" "$T/default.err" | grep -q "deep" && ok || fail "pmm fit --all never names the condition 'deep'"

# 3. recovery of the known model, joint and sequential, on the explicit candidates
for proc in joint sequential; do
	M=$T/$proc.csv
	"$PMM" fit --all --procedure $proc --x-terms "$XT" --y-terms "$YT" --n-terms "$YT" -o "$M" "$C" \
		>"$T/$proc.out" 2>"$T/$proc.err" && ok || { fail "pmm fit --all --procedure $proc exits $?: $(tail -5 "$T/$proc.err")"; continue; }
	n=$(condition_count "$M")
	[ "$n" -eq 1 ] && ok || { fail "$proc: $n conditions formed, expected one"; continue; }
	# the condition's reference speed is the declared U0, and its tested
	# range spans the pooled speed series and the arm's yaw rates
	awk -F, '
		$1 == "condition" { u0 = $6 }
		$1 == "range" { r[$5] = $6 }
		function abs(x) { return x < 0 ? -x : x }
		END {
			if (abs(u0 - 1.179) > 1e-6) { print "U0 " u0 " m/s, expected the declared 1.179"; bad = 1 }
			if (!("eta_max" in r) || r["eta_max"] < 1.6 || r["eta_min"] > 0.93) {
				print "eta range [" r["eta_min"] ", " r["eta_max"] "], expected about [0.91, 1.67]: the speed series is not pooled"; bad = 1 }
			if (!("r_max" in r) || r["r_max"] < 0.6) { print "r range up to " r["r_max"] ", expected 0.61: rotating-arm runs missing"; bad = 1 }
			if (!("beta_max" in r) || r["beta_max"] < 0.52 || r["beta_min"] > -0.52) {
				print "drift range [" r["beta_min"] ", " r["beta_max"] "] rad, expected +-30 deg"; bad = 1 }
			exit bad
		}' "$M" >"$T/$proc.range" && ok || fail "$proc: $(cat "$T/$proc.range")"
	awk -F, '($1 == "X" || $1 == "Y" || $1 == "N") { print $1 "," $5 "," $6 "," $7 }' "$M" >"$T/$proc.est"
	echo "== $proc procedure"
	awk -F, -v fit=full -f "$CMP" "$TOL" "$T/$proc.est" >"$T/$proc.cmp"
	rc=$?
	cat "$T/$proc.cmp"
	[ $rc -eq 0 ] && ok || fail "$proc: the known model is not recovered within its tolerances (above)"
done

# 4. the repeats' scatter is reported: every marked group is named, with the
# word "repeat", in what check, harmonics or fit --all say
cat "$T/check.out" "$T/check.err" "$T/h.err" "$T/default.out" "$T/default.err" >"$T/all.txt"
grep -qi "repeat" "$T/all.txt" && ok || fail "no output mentions the repeat runs"
for g in $(awk -F, '!/^#/ && !h { for (i = 1; i <= NF; i++) if ($i == "repeat") c = i; h = 1; next }
		!/^#/ && $c != "" { print $c }' "$D/runs.csv" | sort -u); do
	grep -qF -- "$g" "$T/all.txt" && ok || fail "the repeat group '$g' (marked in runs.csv) is not reported"
done

# 5. the fit plots of the pooled speed series: the rudder runs at 0.6 U0
# (eta 1.67) get the pooled condition's curves, not "test points only"
eta_slow=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	$c["mode"] == "B" && (m == "" || $c["U [m/s]"] < m) { m = $c["U [m/s]"]; e = $c["eta"] } END { print e }' "$T/h.csv")
"$PMM" plot fit rudder -m "$T/default.csv" --eta "$eta_slow" -o "$T/rudder-slow.svg" "$T/h.csv" \
	>/dev/null 2>"$T/plot.err" && ok || fail "plot fit rudder --eta $eta_slow exits $?: $(cat "$T/plot.err")"
grep -q "test points only" "$T/plot.err" &&
	fail "plot fit rudder at eta $eta_slow: the pooled condition's curves are missing: $(cat "$T/plot.err")" || ok

[ "$fails" -eq 0 ] && echo "$nrun runs ($nlog logged) form one condition; the known model recovered within its tolerances by both procedures"
e2e_end
