#!/bin/sh
# End-to-end test of `pmm fit`, the paper's Table 2 rebuilt: the static drift
# tests of testdata/table2/plan.ini are sailed by `pmm synth` on a model with
# N'v, N'v eta and N'v|v| only (testdata/table2/model-4.csv, the paper's model 4
# values) with a realistic scatter; fitting the six terms of the paper's model 1
# must give a high R and F > FT while most |t| < tT and large VIFs (the
# multicollinearity the paper describes), and backward elimination must end at
# model 4's three terms, each with |t| > tT. Then `pmm fit` on the shipped
# campaign for the same case, `--all`, and its bad-input refusals.
# Usage: sh e2e_fit.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"

SIX="v vn v|v| v|v|n vnn vvv"
"$PMM" synth "$SRC/testdata/table2/model-4.csv" "$SRC/testdata/table2/plan.ini" -o "$T/c" -q || fail "synth"
"$PMM" fit "$T/c/campaign.ini" -e N -m A --terms "$SIX" --vif --format csv >"$T/t2.csv" 2>"$T/err" || fail "fit: $(cat "$T/err")"

# the tidy CSV (one row per model and term, docs/outputs.md); columns by name
# (the reasons, which may hold quoted commas, come last)
COLS='NR == 1 { for (j = 1; j <= NF; j++) c[$j] = j; next }'
# model 1: R > 0.99, F > FT; most |t| < tT; max VIF > 100
awk -F, "$COLS"'
	$c["model"] == 1 { R = $c["R"]; F = $c["F"]; FT = $c["F_crit"]; tT = $c["t_crit"]; t = $c["t_value"]
		if ((t < 0 ? -t : t) < tT) weak++
		if ($c["vif"] + 0 > vmax) vmax = $c["vif"] + 0 }
	END {
		if (!(R > 0.99)) { print "model 1: R = " R; bad = 1 }
		if (!(F > FT)) { print "model 1: F = " F " not > FT = " FT; bad = 1 }
		if (!(weak >= 3)) { print "model 1: only " weak " of 6 |t| < tT"; bad = 1 }
		if (!(vmax > 100)) { print "model 1: largest VIF " vmax; bad = 1 }
		exit bad
	}' "$T/t2.csv" >"$T/msg" && ok || fail "Table 2 model 1: $(cat "$T/msg")"

# the chosen model: exactly v, vn, v|v|, each |t| > tT and significant
chosen=$(awk -F, "$COLS"' $c["chosen"] == 1 { print $c["model"]; exit }' "$T/t2.csv")
[ -n "$chosen" ] && ok || fail "no chosen model in the report"
awk -F, -v m="$chosen" "$COLS"'
	$c["model"] == m { terms = terms " " $c["term"]; t = $c["t_value"]; if (t < 0) t = -t
		if (!(t > $c["t_crit"]) || $c["significant"] != 1) { print "term " $c["term"] " |t| " t; bad = 1 } }
	END {
		if (terms != " v vn v|v|") { print "not model 4:" terms; bad = 1 }
		exit bad
	}' "$T/t2.csv" >"$T/msg" && ok || fail "chosen model $chosen: $(cat "$T/msg")"

# the same on the shipped campaign (the full Esso Osaka model behind it), h/T 1.5
"$PMM" fit "$SRC/testdata/esso-osaka/campaign/campaign.ini" -e N -m A --h-t 1.5 --terms "$SIX" >"$T/shipped.txt" 2>"$T/err"
grep -q "^chosen: model 4:" "$T/shipped.txt" && grep -q "removed vnn" "$T/shipped.txt" && ok ||
	fail "shipped campaign, N mode A h/T 1.5: $(tail -n 3 "$T/shipped.txt")"

# other formats run and say what they are
for f in markdown latex text; do
	"$PMM" fit "$T/c/campaign.ini" -e N -m A --terms "$SIX" --format $f >"$T/f.$f" 2>&1 && ok || fail "format $f"
done
grep -q '^| 1' "$T/f.markdown" && grep -q 'begin{tabular}' "$T/f.latex" && ok || fail "markdown/latex layout"

# --all: Tables 3-5 and a model file that pmm table reads back
"$PMM" fit --all "$SRC/testdata/esso-osaka/campaign/campaign.ini" -o "$T/fitted.csv" >"$T/all.txt" 2>"$T/err" && ok ||
	fail "fit --all: $(cat "$T/err")"
grep -q "Table 3" "$T/all.txt" && grep -q "Table 4" "$T/all.txt" && grep -q "Table 5" "$T/all.txt" && ok ||
	fail "fit --all: tables missing"
[ ! -e "$T/fitted.csv.tmp" ] && "$PMM" table "$T/fitted.csv" -e Y >"$T/back.txt" 2>&1 && ok || fail "model file not readable"

# bad input: exit 2 with a clear message
C=$SRC/testdata/esso-osaka/campaign/campaign.ini
expect 2 "column 6" "bad term (the missing bar after v|v)" "$PMM" fit "$C" -e N -m A --terms "v v|v vn"
expect 2 "unknown mode 'Q'" "bad mode" "$PMM" fit "$C" -e N -m Q
expect 2 "--equation X, Y or N is required" "no equation" "$PMM" fit "$C" -m A
expect 2 "too few runs for the model" "too few runs" "$PMM" fit "$C" -e X -m F --h-t 1.5 --terms "u. 0 n nn u uu uuu" --select none
expect 2 "collinear terms: d = 0" "collinear terms" "$PMM" fit "$C" -e N -m A --h-t 1.5 --terms "v d v|v|" --select none
# pure sway runs are all at eta = 1: vn is v, and the fit keeps v and says so
# (docs/selection.md, eta-children of constant eta), with or without selection
expect 0 "" "eta-child of constant eta" "$PMM" fit "$C" -e N -m C --h-t 1.5 --terms "v vn v|v|" --select none
grep -q "^note: N'v eta not determined: eta = 1 in the 5 runs that determine N'v; N'v includes it" "$T/out" && ok ||
	fail "fit --select none: no note of vn in v: $(cat "$T/out")"
expect 2 "breaks the parity rule" "parity" "$PMM" fit "$C" -e N -m A --terms "v vv"
expect 2 "cannot open" "missing campaign" "$PMM" fit "$T/nothing.ini" -e N -m A
expect 0 "" "help" "$PMM" fit --help
# the constant term among harmonic rows is a regressor, not an intercept
expect 0 "" "constant term with harmonic rows" "$PMM" fit "$C" -e N -m C --h-t 1.5 --terms "0 v v. v|v|"

# propeller astern (the straight runs at Fn 0.0319 with eta < 0): X is fitted on
# its terms in eta alone, Y and N leave the condition out and say so
"$PMM" fit "$C" -e X -m A --h-t 1.5 --format csv >"$T/xa.csv" 2>"$T/err" || fail "fit -e X -m A: $(cat "$T/err")"
if grep -q "^X,A,1.5,0.0319,1,[01],0," "$T/xa.csv" && grep -q "^X,A,1.5,0.0319,1,[01],nn," "$T/xa.csv"; then ok
else fail "fit -e X -m A: no astern report on 0 n nn"; fi
"$PMM" fit "$C" -e N -m A --h-t 1.5 >"$T/na.txt" 2>"$T/err" || fail "fit -e N -m A: $(cat "$T/err")"
grep -q "Fn 0.0319 left out: its runs have the propeller astern" "$T/err" && ok ||
	fail "fit -e N -m A: no note on the astern condition: $(cat "$T/err")"

# forced terms that are not in eta alone do not apply to the astern condition
expect 0 "does not apply" "--force-in vv with an astern condition" "$PMM" fit "$C" -e X -m A --h-t 1.5 --force-in vv
# --x-terms without a term in eta: the astern conditions are left out, the rest is fitted
expect 0 "add 0 n nn to the X terms" "--x-terms without eta terms" "$PMM" fit "$C" --all --x-terms "u. rr vr dd" -o "$T/mx.csv"
grep -q "model written to $T/mx.csv (3 conditions)" "$T/err" && ok || fail "--x-terms: $(cat "$T/err")"

# forces that still include the model's inertia cannot make a model file: the
# first such run in run order is named, whatever the threads
shipped_campaign "$T/inertia"
sed 's/^\[campaign\]$/[campaign]\nremove_inertia = no/' "$SRC/testdata/esso-osaka/campaign/campaign.ini" >"$T/inertia/campaign.ini"
for j in 1 2; do
	expect 2 "run 'h11.9-C01': the forces include the model's inertia" "inertia included, -j $j" \
		"$PMM" fit "$T/inertia/campaign.ini" --all -j $j -o "$T/inertia.csv"
done
[ -e "$T/inertia.csv" ] && fail "inertia included: a model file was written"

# threads: the same bytes whatever the number of threads, and --threads checked
"$PMM" fit "$C" --all -j 1 -o "$T/m1.csv" >"$T/all1.txt" 2>"$T/err1" || fail "fit --all -j 1"
"$PMM" fit "$C" --all -j 3 -o "$T/m3.csv" >"$T/all3.txt" 2>"$T/err3" || fail "fit --all -j 3"
if cmp -s "$T/m1.csv" "$T/m3.csv" && cmp -s "$T/all1.txt" "$T/all3.txt" &&
	[ "$(sed 's/m1[.]csv/M/' "$T/err1")" = "$(sed 's/m3[.]csv/M/' "$T/err3")" ]; then ok
else fail "fit --all: 1 and 3 threads differ"; fi
"$PMM" fit "$C" -e N -m A -j 1 --format csv >"$T/a1.csv" 2>&1 || fail "fit -e N -m A -j 1"
"$PMM" fit "$C" -e N -m A -j 4 --format csv >"$T/a4.csv" 2>&1 || fail "fit -e N -m A -j 4"
if cmp -s "$T/a1.csv" "$T/a4.csv"; then ok; else fail "fit -e N -m A: 1 and 4 threads differ"; fi
"$PMM" harmonics "$C" -j 1 >"$T/h1.csv" || fail "harmonics -j 1"
"$PMM" harmonics "$C" -j 2 >"$T/h2.csv" || fail "harmonics -j 2"
if cmp -s "$T/h1.csv" "$T/h2.csv"; then ok; else fail "harmonics: 1 and 2 threads differ"; fi
expect 2 "--threads: a whole number from 1 to 64" "--threads 0" "$PMM" fit "$C" --all -j 0
expect 2 "--threads: a whole number from 1 to 64" "--threads 65" "$PMM" harmonics "$C" --threads 65
expect 2 "--threads: a whole number from 1 to 64" "--threads two" "$PMM" harmonics "$C" --threads two

# --table: a textbook regression against its certified values (NIST StRD,
# testdata/table/README.md): the coefficients and standard errors of Longley
# (7 terms, the intercept 0 among them), residual SD, R^2 and F, relative 1e-9
# (its collinear columns lose about 7 digits); Wampler1's products of x
# (a quintic) give 1 for every coefficient
certified() { # dat file, fit CSV: compares and prints the worst relative error
	awk -F, -v dat="$1" '
		BEGIN { while ((getline l < dat) > 0) { split(l, w, " ")
			if (w[1] == "coef") { b[w[2]] = w[3]; se[w[2]] = w[4] }
			if (w[1] == "residual_sd") sd = w[2]; if (w[1] == "r_squared") r2 = w[2]
			if (w[1] == "f_statistic") f = w[2] } }
		function rel(a, c) { d = a - c; if (d < 0) d = -d; c = c < 0 ? -c : c; return c > 0 ? d / c : d }
		function worst(e) { if (e > m) m = e }
		NR == 1 { for (j = 1; j <= NF; j++) col[$j] = j; next }
		{ k = NR - 2; worst(rel($col["estimate"], b[k])); if (se[k] > 0) worst(rel($col["std_error"], se[k]))
		  if (sd > 0) { worst(rel($col["sigma"], sd)); worst(rel($col["F"], f)) }; worst(rel($col["R2"], r2)); n++ }
		END { printf "%d terms, worst relative error %.3g\n", n, m; exit !(n > 0 && m < 1e-9) }' "$2"
}
"$PMM" fit --table "$SRC/testdata/table/longley.csv" --response employed \
	--terms "0 deflator GNP unemployed armed_forces population year" --select none -f csv >"$T/longley.csv" 2>"$T/err" &&
	certified "$SRC/testdata/nist/Longley.dat" "$T/longley.csv" >"$T/msg" && ok ||
	fail "Longley through --table: $(cat "$T/msg" "$T/err")"
"$PMM" fit --table "$SRC/testdata/table/wampler1.csv" --response y \
	--terms "0 x x*x x*x*x x*x*x*x x*x*x*x*x" --select none -f csv >"$T/wampler.csv" 2>"$T/err" &&
	certified "$SRC/testdata/nist/Wampler1.dat" "$T/wampler.csv" >"$T/msg" && ok ||
	fail "Wampler1 through --table: $(cat "$T/msg" "$T/err")"
# selection on a table: backward elimination drops Longley's weak terms by t
"$PMM" fit --table "$SRC/testdata/table/longley.csv" --response employed \
	--terms "0 deflator GNP unemployed armed_forces population year" >"$T/lb.txt" 2>"$T/err" &&
	grep -q "removed deflator" "$T/lb.txt" && ok || fail "Longley backward: $(cat "$T/err")"
expect 2 "no column 'GDP'" "--table: a term that is no column" "$PMM" fit --table "$SRC/testdata/table/longley.csv" \
	--response employed --terms "0 GDP"
expect 2 "no response column 'jobs'" "--table: no response column" "$PMM" fit --table "$SRC/testdata/table/longley.csv" \
	--response jobs --terms "0 GNP"
expect 2 "--table needs --response" "--table without --response" "$PMM" fit --table "$SRC/testdata/table/longley.csv" --terms "0 GNP"
printf 'x,y\n1,2\n2,abc\n' >"$T/bad.csv"
expect 2 "bad.csv:3:2: column 'y': expected a finite number, found 'abc'" "--table: text for a number" \
	"$PMM" fit --table "$T/bad.csv" --response y --terms "0 x"

# the architecture's error-record cases: -k beyond the runs' harmonics uses the
# ones they have (it printed "invalid argument" from an uninitialised record);
# a force of 1e308 in a log: a clear message, never stale or uninitialised text
"$PMM" fit "$C" -e N -m C --h-t 1.5 -k 5 >"$T/k5.txt" 2>"$T/err" && grep -q "Table 2" "$T/k5.txt" &&
	grep -q "their rows use 3 (not -k 5)" "$T/err" && ! grep -q "invalid argument" "$T/err" && ok ||
	fail "fit -k 5: $(cat "$T/err")"
shipped_campaign "$T/big"
awk -F, '/^#/ { print; next } !c { for (j = 1; j <= NF; j++) if ($j == "X") c = j; print; next } { $c = "1e308" } 1' OFS=, "$T/big/runs/h1.2-A01.csv" >"$T/big/a" && mv "$T/big/a" "$T/big/runs/h1.2-A01.csv"
expect 2 "h1.2-A01.csv: run 'h1.2-A01': X' is not finite" "fit --all, a force of 1e308" "$PMM" fit --all "$T/big/campaign.ini"
expect 2 "h1.2-A01.csv: run 'h1.2-A01': X' is not finite" "fit -e X, a force of 1e308" "$PMM" fit "$T/big/campaign.ini" -e X -m A

e2e_end
