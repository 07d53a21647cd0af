#!/bin/sh
# End-to-end checks of `pmm replay`, `pmm plot replay` and `pmm identify`: a record made from
# pmm sim's own 20/20 zig-zag history (every step, degrees through the
# channel map) replays to rounding level and gives the simulator's overshoot;
# the outputs are valid CSV with units; bad records exit 2 with the line and
# what was expected. Run as: sh e2e_replay.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
EX=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
exits 0 "replay --help" "$PMM" replay --help > "$T/out"
grep -q "Usage: pmm replay" "$T/out" && ok || fail "help text"
exits 0 "sim history" "$PMM" sim "$EX" zigzag -d 11.9 -o history --dt 0 > "$T/zz.csv"
{
	printf '# the 20/20 zig-zag of pmm sim as a record\n# scale = full\n# h/T = 11.9\n'
	printf '# channel time = "t [s]" s\n# channel rudder = "delta [deg]" deg\n# channel u = "u [m/s]"\n'
	printf '# channel v = "v [m/s]"\n# channel r = "r [deg/s]" deg/s\n# channel psi = "psi [deg]" deg\n'
	printf '# channel x = "x0 [m]" m\n# channel y = "y0 [m]" m\n'
	grep -v '^#' "$T/zz.csv" | awk -F, 'NR == 1 { print $0 ",rate"; next } { print $0 ",1" }'
} > "$T/rec.csv"
exits 0 "summary" "$PMM" replay "$EX" "$T/rec.csv" > "$T/out"
grep -q "^record .* heading .* deg" "$T/out" && ok || fail "heading error row"
grep -q "tested range: not recorded" "$T/out" && ok || fail "tested-range note"
exits 0 "errors csv" "$PMM" replay "$EX" "$T/rec.csv" -o errors > "$T/err.csv"
awk -F, '$1 == "record" && $4 == "heading" { if ($6 + 0 < 1e-6) ok = 1 } END { exit !ok }' "$T/err.csv" \
	&& ok || fail "own record not reproduced (heading RMS)"
exits 0 "measures csv" "$PMM" replay "$EX" "$T/rec.csv" -o measures > "$T/m.csv"
grep -q "^zigzag starboard first,overshoot 1,deg,9.225[0-9]*,9.225" "$T/m.csv" && ok || fail "overshoot 1 row"
exits 0 "series csv" "$PMM" replay "$EX" "$T/rec.csv" -o series > "$T/s.csv"
head -n 5 "$T/s.csv" | grep -q "^t \[s\],delta \[deg\],eta \[-\],measured u \[m/s\],predicted u \[m/s\]" \
	&& ok || fail "series header"
n=$(grep -v '^#' "$T/s.csv" | awk -F, '{ print NF }' | sort -u | wc -l)
[ "$n" = 1 ] && ok || fail "ragged series CSV"
exits 0 "plot replay" "$PMM" plot replay "$T/s.csv" -o "$T/r.svg"
grep -q "pmm-xlabel" "$T/r.svg" && ok || fail "replay figure axes"
exits 2 "summary is not csv" "$PMM" replay "$EX" "$T/rec.csv" -f csv > /dev/null 2>&1
printf 't,delta,rate\n0,0,1\n1,0,1\n' > "$T/bad.csv"
exits 2 "no u" "$PMM" replay "$EX" "$T/bad.csv" > /dev/null 2> "$T/e"
grep -q "no u channel" "$T/e" && ok || fail "message for a record without u"
printf '# channel rudder = delta parsec\nt,delta,u,rate\n0,0,1,1\n1,0,1,1\n' > "$T/bad.csv"
exits 2 "bad unit" "$PMM" replay "$EX" "$T/bad.csv" > /dev/null 2> "$T/e"
grep -q "bad.csv:1: .*unknown angle unit 'parsec'" "$T/e" && ok || fail "bad unit message: $(cat "$T/e")"
exits 2 "no such depth" "$PMM" replay "$EX" "$T/rec.csv" -d 3.3 > /dev/null 2>&1
# pmm identify: N'r 20 % off recovered from the record, the model written whole and atomically
awk -F, 'BEGIN { OFS = "," } $1 == "N" && $2 == "11.9" && $4 == "ahead" && $5 == "r" { $6 = $6 * 1.2 } { print }' \
	"$EX" > "$T/start.csv"
exits 0 "identify" "$PMM" identify --terms "N:r N:v" "$T/start.csv" "$T/rec.csv" -o "$T/id.csv" > "$T/out"
grep -q "^N'r .* -0.003385 " "$T/out" && ok || fail "N'r not recovered: $(grep "^N'r" "$T/out")"
grep -q "correlation matrix" "$T/out" && ok || fail "no correlation matrix"
grep -q "^N,11.9,0.0655,ahead,r,-0.003384999" "$T/id.csv" && ok || fail "written model"
[ "$(grep -c '^condition,' "$T/id.csv")" = 6 ] && ok || fail "the written model lost conditions"
ls "$T"/id.csv.tmp.* > /dev/null 2>&1 && fail "a temporary file left behind" || ok
exits 2 "prior without std_error" "$PMM" identify --terms "N:r" --prior "$T/start.csv" "$T/rec.csv" > /dev/null 2> "$T/e"
grep -q "has no std_error" "$T/e" && ok || fail "prior message: $(cat "$T/e")"
exits 2 "bad term" "$PMM" identify --terms "N:qq" "$T/start.csv" "$T/rec.csv" > /dev/null 2>&1
exits 2 "term not in the model" "$PMM" identify --terms "N:vvv" "$T/start.csv" "$T/rec.csv" > /dev/null 2> "$T/e"
grep -q "not in the model condition" "$T/e" && ok || fail "missing-term message: $(cat "$T/e")"
# the campaign fit as the prior (its coefficients and full covariance; the start has no std_error)
CI=$SRC/testdata/esso-osaka/campaign/campaign.ini
exits 0 "campaign prior" "$PMM" identify --terms "N:r N:v" --prior-campaign "$CI" "$T/start.csv" "$T/rec.csv" > "$T/out"
grep -q "prior: the sequential fit of campaign .*full covariance" "$T/out" && ok || fail "campaign prior header"
grep -q "^N'r .* -0.003385[0-9]* .* -0.00338" "$T/out" && ok || fail "N'r prior mean: $(grep "^N'r" "$T/out")"
exits 2 "campaign prior without the term" \
	"$PMM" identify --terms "N:r N:vrr" --prior-campaign "$CI" "$T/start.csv" "$T/rec.csv" > /dev/null 2> "$T/e"
grep -q "N'vrr is not among the campaign fit's chosen coefficients" "$T/e" && ok || fail "message: $(cat "$T/e")"
exits 2 "bad procedure" \
	"$PMM" identify --terms "N:r" --prior-campaign "$CI" --procedure nope "$T/start.csv" "$T/rec.csv" > /dev/null 2>&1
e2e_end
