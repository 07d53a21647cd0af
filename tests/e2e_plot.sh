#!/bin/sh
# End-to-end test of `pmm plot` (issue 7, the pictures): every plot command
# writes a valid SVG (xmllint) with the expected number of data series and
# labelled axes, read from the <g class="pmm-series"> / "pmm-xlabel" /
# "pmm-ylabel" groups pmm writes around PLplot's drawing (docs/plots.md).
# The checker is shown to fail on a figure with one series or one label
# taken away. Also: nothing on stdout, bad input exits 2 with file:line,
# PDF and PNG when the installed PLplot drivers write them.
# Usage: sh e2e_plot.sh PMM_BINARY SOURCE_DIR   (run from the build dir)
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
MODEL=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
TRIALS=$SRC/testdata/esso-osaka/trials.csv

command -v xmllint >/dev/null 2>&1 || { echo "xmllint missing: install libxml2-utils (scripts/deps.sh)"; exit 1; }

# The text of every label group of class $2 in SVG $1, one per line.
labels() {
	n=$(xmllint --xpath "count(//*[@class='$2'])" "$1" 2>/dev/null)
	i=1
	while [ "$i" -le "${n:-0}" ]; do
		xmllint --xpath "normalize-space((//*[@class='$2'])[$i])" "$1" 2>/dev/null | tr -d '\n'
		echo
		i=$((i + 1))
	done
}

# check_svg FILE SERIES XLABELS YLABELS: valid XML, SERIES series groups,
# and the x and y axis labels, each list "|"-separated in panel order.
# Returns 0 when all hold, else prints why and returns 1.
check_svg() {
	f=$1
	xmllint --noout "$f" 2>"$T/xml.err" || { echo "  $f: not valid XML: $(head -2 "$T/xml.err")"; return 1; }
	n=$(xmllint --xpath "count(//*[@class='pmm-series'])" "$f")
	[ "$n" = "$2" ] || { echo "  $f: $n series, expected $2"; return 1; }
	for axis in x y; do
		if [ $axis = x ]; then want=$3; else want=$4; fi
		got=$(labels "$f" "pmm-${axis}label" | paste -sd'|' -)
		[ "$got" = "$want" ] || { echo "  $f: $axis labels '$got', expected '$want'"; return 1; }
	done
	# PLplot drew the label text: every label group holds a non-empty <text>
	empty=$(xmllint --xpath "count(//*[@class='pmm-xlabel' or @class='pmm-ylabel'][not(.//*[local-name()='text'][normalize-space(.)!=''])])" "$f")
	[ "$empty" = 0 ] || { echo "  $f: $empty labels without text"; return 1; }
	return 0
}

expect_svg() {
	if ! check_svg "$@"; then fail "$1"; else ok; fi
}

# run_plot NAME ARGS...: pmm plot ARGS, exit 0, nothing on stdout
run_plot() {
	name=$1
	shift
	"$PMM" plot "$@" >"$T/$name.out" 2>"$T/$name.err"
	rc=$?
	[ $rc -eq 0 ] && ok || fail "pmm plot $* exited $rc: $(cat "$T/$name.err")"
	[ ! -s "$T/$name.out" ] && ok || fail "pmm plot $*: wrote to stdout: $(head -3 "$T/$name.out")"
}

"$PMM" harmonics "$SRC/testdata/esso-osaka/campaign/campaign.ini" >"$T/h.csv" && ok || fail "pmm harmonics"

# ---- fit plots (Figs. 3-12): 3 depths; per panel and depth a curve and the
# test points, and the residuals in the panel below ----
B='β [deg]'
D='δ [deg]'
run_plot drift fit drift -m "$MODEL" "$T/h.csv" -o "$T/drift.svg"
expect_svg "$T/drift.svg" 27 "$B|$B|$B|$B|$B|$B" \
	"X' [-]|Y' [-]|N' [-]|X' residual [-]|Y' residual [-]|N' residual [-]"
run_plot rudder fit rudder -m "$MODEL" "$T/h.csv" -o "$T/rudder.svg"
expect_svg "$T/rudder.svg" 27 "$D|$D|$D|$D|$D|$D" \
	"X' [-]|Y' [-]|N' [-]|X' residual [-]|Y' residual [-]|N' residual [-]"
V="v'a [-]"
VD="v̇'a [-]"
run_plot sway fit sway -m "$MODEL" "$T/h.csv" -o "$T/sway.svg"
expect_svg "$T/sway.svg" 36 "$V|$VD|$V|$VD|$V|$VD|$V|$VD" \
	"Y'out [-]|Y'in [-]|Y' residual [-]|Y' residual [-]|N'out [-]|N'in [-]|N' residual [-]|N' residual [-]"
R="r'a [-]"
RD="ṙ'a [-]"
run_plot yaw fit yaw -m "$MODEL" "$T/h.csv" -o "$T/yaw.svg"
expect_svg "$T/yaw.svg" 36 "$R|$RD|$R|$RD|$R|$RD|$R|$RD" \
	"Y'out [-]|Y'in [-]|Y' residual [-]|Y' residual [-]|N'out [-]|N'in [-]|N' residual [-]|N' residual [-]"
run_plot surge fit surge -m "$MODEL" --include-flagged "$T/h.csv" -o "$T/surge.svg"
expect_svg "$T/surge.svg" 18 "u'a [-]|u̇'a [-]|u'a [-]|u̇'a [-]" "X'out [-]|X'in [-]|X' residual [-]|X' residual [-]"
# without a model: the test points only, no residual series
run_plot nomodel fit drift -e Y "$T/h.csv" -o "$T/nomodel.svg"
expect_svg "$T/nomodel.svg" 3 "$B|$B" "Y' [-]|Y' residual [-]"
# every eta: a series per depth and eta (3 x 3), one legend entry each
run_plot alleta fit drift -e N --eta all --no-residuals -m "$MODEL" "$T/h.csv" -o "$T/alleta.svg"
expect_svg "$T/alleta.svg" 18 "$B" "N' [-]"
n=$(xmllint --xpath "count(//*[@class='pmm-legend-entry'])" "$T/alleta.svg")
[ "$n" = 9 ] && ok || fail "alleta.svg: $n legend entries, expected 9"

# ---- the checker fails when a series or a label is missing ----
sed '0,/class="pmm-series"/s//class="removed"/' "$T/drift.svg" >"$T/cut1.svg"
check_svg "$T/cut1.svg" 27 "$B|$B|$B|$B|$B|$B" \
	"X' [-]|Y' [-]|N' [-]|X' residual [-]|Y' residual [-]|N' residual [-]" >/dev/null &&
	fail "the checker accepted a figure with a series missing" || ok
sed '0,/class="pmm-ylabel"/s//class="removed"/' "$T/drift.svg" >"$T/cut2.svg"
check_svg "$T/cut2.svg" 27 "$B|$B|$B|$B|$B|$B" \
	"X' [-]|Y' [-]|N' [-]|X' residual [-]|Y' residual [-]|N' residual [-]" >/dev/null &&
	fail "the checker accepted a figure with an axis label missing" || ok
head -c 20000 "$T/drift.svg" >"$T/cut3.svg"
check_svg "$T/cut3.svg" 27 x y >/dev/null 2>&1 && fail "the checker accepted a truncated SVG" || ok

# ---- manoeuvre plots (Figs. 13-19) from pmm sim ----
"$PMM" sim "$MODEL" turn -d 11.9 -s both -o history >"$T/turn11.csv" && ok || fail "pmm sim turn 11.9"
"$PMM" sim "$MODEL" turn -d 1.5 -s port -o history >"$T/turn15.csv" && ok || fail "pmm sim turn 1.5"
"$PMM" sim "$MODEL" zigzag -d 11.9 -s port -o history >"$T/zz11.csv" && ok || fail "pmm sim zigzag 11.9"
"$PMM" sim "$MODEL" zigzag -d 1.5 -s port -o history >"$T/zz15.csv" && ok || fail "pmm sim zigzag 1.5"
"$PMM" sim "$MODEL" spiral -d 1.5 -o spiral >"$T/sp15.csv" && ok || fail "pmm sim spiral 1.5"
"$PMM" sim "$MODEL" reverse-spiral -d 11.9 -o spiral >"$T/rsp11.csv" && ok || fail "pmm sim reverse-spiral 11.9"

run_plot track manoeuvre track "$T/turn11.csv" "$T/turn15.csv" -o "$T/track.svg"
expect_svg "$T/track.svg" 3 "y0 (to starboard) [L]" "x0 (along the approach) [L]"
run_plot trackkm manoeuvre track --unit km "$T/turn11.csv" -o "$T/trackkm.svg"
expect_svg "$T/trackkm.svg" 2 "y0 (to starboard) [km]" "x0 (along the approach) [km]"
run_plot history manoeuvre history "$T/turn11.csv" "$T/turn15.csv" -o "$T/history.svg"
expect_svg "$T/history.svg" 12 "t [s]|t [s]|t [s]|t [s]" "U [kn]|r [deg/s]|ψ [deg]|β [deg]"
# trials: the first overshoots at h/T 11.9 and 1.5 are overlaid as lines
run_plot zigzag manoeuvre zigzag --trials "$TRIALS" "$T/zz11.csv" "$T/zz15.csv" -o "$T/zigzag.svg"
expect_svg "$T/zigzag.svg" 6 "t [s]|t [s]" "ψ [deg]|δ [deg] (model's sign)"
labels "$T/zigzag.svg" pmm-legend-entry | grep -q "trial 1st overshoot 9.5°, h/T 11.9" && ok ||
	fail "zigzag.svg: no legend entry for the trial overshoot at h/T 11.9"
run_plot spiral manoeuvre spiral "$T/sp15.csv" "$T/rsp11.csv" -o "$T/spiral.svg"
expect_svg "$T/spiral.svg" 2 "δ [deg] (model's sign)" "r' [-]"

# ---- PDF and PNG where the installed drivers allow ----
# Under LeakSanitizer, Qt's never-freed platform objects (pngqt, pdfqt) are
# suppressed for these runs only: see tests/lsan-plplot-qt.supp.
LSAN_SAVED=${LSAN_OPTIONS-}
LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$SRC/tests/lsan-plplot-qt.supp"
export LSAN_OPTIONS
"$PMM" plot devices >"$T/devices" && ok || fail "pmm plot devices"
if ! grep -q '^pdf (none' "$T/devices"; then
	run_plot pdf fit drift -m "$MODEL" "$T/h.csv" -o "$T/drift.pdf"
	[ "$(head -c 4 "$T/drift.pdf")" = "%PDF" ] && ok || fail "drift.pdf is not a PDF"
else
	echo "skip: no PDF driver"
fi
if ! grep -q '^png (none' "$T/devices"; then
	run_plot png manoeuvre track "$T/turn11.csv" -o "$T/track.png"
	[ "$(head -c 4 "$T/track.png" | tail -c 3)" = "PNG" ] && ok || fail "track.png is not a PNG"
else
	echo "skip: no PNG driver"
fi

if [ -n "$LSAN_SAVED" ]; then LSAN_OPTIONS=$LSAN_SAVED; else unset LSAN_OPTIONS; fi

# ---- bad input: exit 2, file:line:column, no figure ----
expect_exit() {
	want=$1
	pattern=$2
	shift 2
	"$PMM" "$@" >"$T/bad.out" 2>"$T/bad.err"
	rc=$?
	[ $rc -eq "$want" ] && ok || fail "pmm $*: exit $rc, expected $want ($(cat "$T/bad.err"))"
	grep -q -- "$pattern" "$T/bad.err" && ok || fail "pmm $*: stderr lacks '$pattern': $(cat "$T/bad.err")"
}
# Y'0 (field 25) of one static drift run is not a number
awk -F, 'BEGIN{OFS=","} /^h11.9-A03,/{$25="oops"} {print}' "$T/h.csv" >"$T/badnum.csv"
line=$(grep -n '^h11.9-A03,' "$T/badnum.csv" | cut -d: -f1)
expect_exit 2 "badnum.csv:$line:25:" plot fit drift "$T/badnum.csv" -o "$T/bad.svg"
grep -v '^#' "$T/h.csv" | cut -d, -f1-20 >"$T/short.csv"
expect_exit 2 "short.csv" plot fit drift "$T/short.csv" -o "$T/bad.svg"
expect_exit 2 "unknown KIND" plot fit wobble "$T/h.csv"
expect_exit 2 "must end in" plot fit drift "$T/h.csv" -o "$T/bad.txt"
expect_exit 2 "cannot write" plot fit drift "$T/h.csv" -o "$T/no/such/dir/x.svg"
expect_exit 2 "no such file\|cannot open" plot fit drift "$T/missing.csv" -o "$T/bad.svg"
expect_exit 2 "no usable runs" plot fit drift --eta 7 "$T/h.csv" -o "$T/bad.svg"
expect_exit 2 "Try" plot fit drift --size 10x10 "$T/h.csv"
expect_exit 2 "sp15.csv" plot manoeuvre track "$T/sp15.csv" -o "$T/bad.svg"
[ ! -e "$T/bad.svg" ] && ok || fail "a figure was written despite bad input"

# ---- the residuals of a fit's rows (pmm fit --write-rows): pure sway rows are
# mean, cos and sin rows, a series of each kind in each of the two panels ----
"$PMM" fit "$SRC/testdata/esso-osaka/campaign/campaign.ini" -e N -m C --h-t 1.5 --write-rows "$T/rows.csv" \
	>/dev/null 2>"$T/rows.err" && ok || fail "fit --write-rows: $(cat "$T/rows.err")"
run_plot rows rows "$T/rows.csv" -o "$T/rows.svg"
expect_svg "$T/rows.svg" 6 "fitted value [-]|leverage h_ii [-]" "residual y - fitted [-]|studentized residual [-]"
"$PMM" plot rows "$T/h.csv" -o "$T/notrows.svg" 2>"$T/err" && fail "plot rows accepted a harmonics table" || ok
grep -q "no 'row_kind' column" "$T/err" && ok || fail "plot rows of a harmonics table: $(cat "$T/err")"
"$PMM" plot --help >"$T/help" && grep -q "pmm plot fit KIND" "$T/help" && ok || fail "pmm plot --help"

# ---- layout rules, on every figure drawn above: tick labels never run into
# each other, and no legend covers data (tests/svg_ticks.py) ----
PY=/usr/bin/python3
[ -x "$PY" ] || PY=python3
figs=$(ls "$T"/*.svg | grep -v '/cut[0-9]*\.svg$')
"$PY" "$SRC/tests/svg_ticks.py" $figs >"$T/ticks.out" 2>&1 && echo "ok: $(tail -n 1 "$T/ticks.out")" && ok ||
	fail "layout: $(cat "$T/ticks.out")"

e2e_end
