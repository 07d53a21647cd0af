#!/bin/sh
# Steady-force tables on testdata/steady-table (static drift and rudder runs,
# most given as a report's table of means, a few as logs): pmm check says
# which runs are table rows; pmm harmonics gives a table row's X', Y', N' as
# its means over 1/2 rho U^2 L^2 (L^3) with the row's own speed, and its
# standard error as sd / sqrt(samples); pmm fit fits the mixed campaign and
# gives the Y'v of the same campaign analysed from all its logs (-2420.2e-5,
# measured on the logs of plan.ini: the table holds their means to 6
# digits), and reports the two repeated points with the precision rule's
# verdict; pmm plot fit draws it.
# Usage: sh e2e_steady_table.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
C=$SRC/testdata/steady-table/campaign.ini

exits 0 "check" "$PMM" check "$C" >"$T/check" 2>"$T/check.err"
check "check: table rows named" 'grep -A1 "^run h11.9-A02:" "$T/check" | grep -q "none: a steady-force table row (.*runs.csv line 7)"'
check "check: logged rows read" 'grep -A1 "^run h11.9-A01: ok" "$T/check" | grep -q "runs/h11.9-A01.csv"'

exits 0 "harmonics" "$PMM" harmonics "$C" >"$T/h.csv" 2>"$T/h.err"
check "harmonics: 20 runs, all ok" '[ "$(grep -c ",ok$" "$T/h.csv")" -eq 20 ]'
# run A02: speed 0.584805 m/s, Y -87.7947 N (sd 0.202 N, 180 samples), N -177.584 N*m
awk -F, '$1 == "h11.9-A02" { q = 0.5 * 1000 * 0.584805 ^ 2; L = 8.125;
	y = -87.7947 / (q * L * L); n = -177.584 / (q * L ^ 3); se = 0.202 / (q * L * L) / sqrt(180);
	ok = ($4 == 0.584805 && $10 == 180 && ($25 - y) ^ 2 < (1e-12 * y) ^ 2 &&
	      ($28 - n) ^ 2 < (1e-12 * n) ^ 2 && ($34 - se) ^ 2 < (1e-12 * se) ^ 2) }
	END { exit !ok }' "$T/h.csv"
rc=$?
check "harmonics: U, samples, Y', N', se Y' of a table row by hand" '[ "$rc" -eq 0 ]'

exits 0 "fit" "$PMM" fit -e Y -m AB --terms "v v|v| d d|d| ddd" --select none "$C" >"$T/fit0" 2>"$T/fit0.err"
check "fit: 20 runs in one condition" 'grep -q "h/T 11.9, Fn 0.0655: 20 runs, 20 rows" "$T/fit0"'
check "fit: the two repeated points reported" 'grep -q "2 repeated test points, pure-error dof 2" "$T/fit0"'
check "fit: a point, its runs" 'grep -q "beta 8 deg, delta 0 deg, eta 1; h11.9-A08 h11.9-A08-repeat$" "$T/fit0"'
check "fit: the precision estimate kept" 'grep -q "precision, equation Y: the residual mean square .* the regression.s estimate is kept" "$T/fit0"'

# the same runs without the two repeats: the runs of the all-log fit
mkdir "$T/c" && cp "$SRC/testdata/steady-table/campaign.ini" "$T/c/" && ln -s "$SRC/testdata/steady-table/runs" "$T/c/runs" &&
	grep -v repeat "$SRC/testdata/steady-table/runs.csv" >"$T/c/runs.csv"
exits 0 "fit without repeats" "$PMM" fit -e Y -m AB --terms "v v|v| d d|d| ddd" --select none "$T/c/campaign.ini" >"$T/fit" 2>"$T/fit.err"
check "fit without repeats: 18 runs in one condition" 'grep -q "h/T 11.9, Fn 0.0655: 18 runs, 18 rows" "$T/fit"'
awk '$1 == "1<" { found = ($2 > -2420.7 && $2 < -2419.7) } END { exit !found }' "$T/fit"
rc=$?
check "fit: the Y'v of the all-log fit" '[ "$rc" -eq 0 ]'

"$PMM" plot fit drift -o "$T/drift.svg" "$T/h.csv" >/dev/null 2>"$T/plot.err"
rc=$?
check "plot fit drift: exit $rc" '[ "$rc" -eq 0 ] && [ -s "$T/drift.svg" ]'

# the same runs list as a decimal-comma spreadsheet export (BOM, semicolons,
# decimal commas, CRLF): the same harmonics and the same fit, byte for byte
X=$SRC/testdata/steady-table-excel/campaign.ini
"$PMM" harmonics "$X" >"$T/hx.csv" 2>"$T/hx.err"
rc=$?
check "harmonics of the spreadsheet export: exit $rc ($(head -c 300 "$T/hx.err"))" '[ "$rc" -eq 0 ]'
check "harmonics of the spreadsheet export: the same table" 'cmp -s "$T/h.csv" "$T/hx.csv"'
"$PMM" fit --all "$C" >"$T/all" 2>/dev/null
"$PMM" fit --all "$X" >"$T/allx" 2>/dev/null
check "fit --all of the spreadsheet export: the same Tables 3-5" 'cmp -s "$T/all" "$T/allx"'

e2e_end
