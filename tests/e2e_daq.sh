#!/bin/sh
# The DAQ-format fixtures of testdata/daq (issue 13): pmm check reads each
# without a problem, and pmm harmonics gives the reference log's components
# X'0 .. N'out from the carriage ASCII export and the European Excel export
# to 1e-9 relative (the same digits in another layout), and from the kgf
# gauges with their zero run and moment transfer to 1e-7 (gauges written to
# 12 digits); the averaged cycle and the Fourier-coefficient table (both
# noise-free, from the derivatives) agree with each other to 1e-9 and with
# the noisy reference log within 5 of its standard errors.
# Usage: sh e2e_daq.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
D=$SRC/testdata/daq

for f in reference a-carriage b-excel d-gauges e-cycle f-fourier; do
	"$PMM" check "$D/$f.ini" >"$T/$f.check" 2>&1
	rc=$?
	check "check $f: exit $rc" '[ "$rc" -eq 0 ] && grep -q "^0 problem(s)" "$T/$f.check"'
	"$PMM" harmonics "$D/$f.ini" 2>"$T/$f.err" | grep -v '^#' | sed -n 2p >"$T/$f.row"
	cut -d, -f22-30 "$T/$f.row" >"$T/$f.h"
	check "harmonics $f" '[ -s "$T/$f.h" ]'
done
# |a - b| <= tol max(|a|, |b|, 1e-4 max|a|), column by column: components
# that are zero in theory (X'in of pure sway) are compared at 1e-4 of the
# largest one, where their round-off lives
same() {
	awk -F, -v tol="$3" 'NR == FNR { for (i = 1; i <= NF; i++) { a[i] = $i; x = $i < 0 ? -$i : $i; if (x > big) big = x }; next }
		{ for (i = 1; i <= NF; i++) { d = a[i] - $i; if (d < 0) d = -d; m = a[i] < 0 ? -a[i] : a[i];
		  n = $i < 0 ? -$i : $i; if (n > m) m = n; if (m < 1e-4 * big) m = 1e-4 * big;
		  if (d > tol * m) { printf "column %d: %s vs %s\n", i + 21, a[i], $i; bad = 1 } } }
		END { exit bad }' "$1" "$2"
}
check "a-carriage = reference (1e-9)" 'same "$T/reference.h" "$T/a-carriage.h" 1e-9'
check "b-excel = reference (1e-9)" 'same "$T/reference.h" "$T/b-excel.h" 1e-9'
check "d-gauges = reference (1e-7)" 'same "$T/reference.h" "$T/d-gauges.h" 1e-7'
check "f-fourier = e-cycle (1e-9)" 'same "$T/e-cycle.h" "$T/f-fourier.h" 1e-9'
# Y'in, Y'out, N'in, N'out (fields 26 27 29 30) within 5 se (fields 35 36 38 39) of the reference
near() {
	awk -F, 'NR == FNR { for (i = 1; i <= NF; i++) a[i] = $i; next }
		{ split("26 27 29 30", c, " "); for (k = 1; k <= 4; k++) { i = c[k]; d = a[i] - $i;
		  if (d < 0) d = -d; if (d > 5 * a[i + 9]) { printf "field %d: %s vs %s (se %s)\n", i, a[i], $i, a[i + 9]; bad = 1 } } }
		END { exit bad }' "$1" "$2"
}
check "e-cycle within 5 se of the reference" 'near "$T/reference.row" "$T/e-cycle.row"'
check "cycle not flagged short" 'grep -q ",ok$" "$T/e-cycle.row"'
check "fourier not flagged short" 'grep -q ",ok$" "$T/f-fourier.row"'
check "zero run said" 'grep -q "zero run .*d-zero.csv (50 samples) subtracted" "$T/d-gauges.err"'
check "moment transfer said" 'grep -q "N = N_meas + x Y" "$T/d-gauges.err"'
check "units from the header" 'grep -q "Y  *Y \[N\]  *6  N  *header" "$T/b-excel.check"'
check "byte-order mark seen" 'grep -q "semicolon-separated, decimal comma, UTF-8 byte-order mark" "$T/b-excel.check"'
check "columns by number" 'grep -q "header none (columns by number), whitespace-separated" "$T/a-carriage.check"'

e2e_end
