#!/bin/sh
# The simman-like campaign's logged static drift (A) and static rudder (B)
# runs at the approach speed U0 alone, fitted from their means: the
# derivatives at eta = 1 (Y'd + Y'd eta and so on, the `static-U0` rows of
# testdata/simman-like/tolerances.csv) must come back within the tolerances
# derived from the noise (4 Monte Carlo standard deviations).
#
# The runs go through `pmm harmonics` (prime means of each run, at its own
# measured speed) and `pmm fit --table` on those means: a campaign fit would
# split these runs into conditions by their measured Froude number (the
# +-0.5 % speed scatter), which is issue 14's first complaint and is checked
# by the full-campaign test, not here.
# Usage: sh e2e_simman_static.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
D=$(cd "$SRC/testdata/simman-like" && pwd) || exit 1

# the approach speed of the known model
U0=$(awk -F, '$1 == "condition" { print $6; exit }' "$D/true-model.csv")
[ -n "$U0" ] || { echo "FAIL: no U0 in true-model.csv"; exit 1; }

# a campaign of the logged A and B runs at U0: the shipped campaign.ini
# without its [condition] section, and their rows of runs.csv in the
# columns pmm already knows (logs by absolute path)
awk '/^\[/ { skip = ($0 ~ /^\[condition /) } !skip' "$D/campaign.ini" >"$T/campaign.ini"
awk -F, -v dir="$D" -v u0="$U0" 'BEGIN { OFS = "," }
	/^#/ { next }
	!h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1
	     print "id,file,mode,h_T,speed [m/s],drift [deg],rudder [deg],repeat,note"; next }
	$c["file"] != "" && ($c["mode"] == "A" || $c["mode"] == "B") && $c["speed [m/s]"] == u0 {
		print $c["id"], dir "/" $c["file"], $c["mode"], $c["h_T"], $c["speed [m/s]"],
		      $c["drift [deg]"], $c["rudder [deg]"], $c["repeat"], $c["note"] }' \
	"$D/runs.csv" >"$T/runs.csv"
nrun=$(($(wc -l <"$T/runs.csv") - 1))
[ "$nrun" -ge 20 ] && ok || fail "only $nrun logged A and B runs at U0 = $U0 m/s found in runs.csv"

"$PMM" check "$T/campaign.ini" >"$T/check.out" 2>"$T/check.err" && ok ||
	fail "pmm check exits $?: $(tail -3 "$T/check.err")"

# every run analysed, none flagged
"$PMM" harmonics -f csv "$T/campaign.ini" >"$T/h.csv" 2>"$T/h.err" && ok ||
	fail "pmm harmonics exits $?: $(tail -3 "$T/h.err")"
nok=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["flags"] == "ok"' "$T/h.csv" | wc -l)
[ "$nok" -eq "$nrun" ] && ok || fail "$nok of $nrun runs analysed ok: $(awk -F, 'NR > 1 && $NF != "ok" { print $1 ": " $NF }' "$T/h.csv" | head -5)"

# the runs' means as a table of the terms' columns: v' = -sin(beta), delta in rad
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; pi = atan2(0, -1)
		print "run,v,vav,vv,d,ddd,dd,X,Y,N"; next }
	{ b = $c["beta [deg]"] * pi / 180; d = $c["delta [deg]"] * pi / 180; v = -sin(b)
	  printf "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%s,%s\n", $c["run"], v, v * (v < 0 ? -v : v),
		v * v, d, d * d * d, d * d, $c["X'"'"'0"], $c["Y'"'"'0"], $c["N'"'"'0"] }' "$T/h.csv" >"$T/rows.csv"

# each equation on the terms of the tolerance table, without selection (the
# estimator of the Monte Carlo)
: >"$T/est.csv"
for eq in X Y N; do
	terms=$(awk -F, -v eq=$eq '$1 == "static-U0" && $2 == eq { t = $3; if (t == "v|v|") t = "vav"; s = s " " t }
		END { print s }' "$D/tolerances.csv")
	[ -n "$terms" ] && ok || { fail "no static-U0 terms of $eq in tolerances.csv"; continue; }
	# shellcheck disable=SC2086
	"$PMM" fit --table "$T/rows.csv" --response $eq --terms "$terms" --select none -f csv \
		>"$T/fit-$eq.csv" 2>"$T/fit-$eq.err" && ok || { fail "pmm fit --table for $eq exits $?: $(cat "$T/fit-$eq.err")"; continue; }
	awk -F, -v eq=$eq 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
		$c["chosen"] == 1 { t = $c["term"]; if (t == "vav") t = "v|v|"
			print eq "," t "," $c["estimate"] "," $c["std_error"] }' "$T/fit-$eq.csv" >>"$T/est.csv"
done
awk -F, -v fit=static-U0 -f "$SRC/tests/simman_compare.awk" "$D/tolerances.csv" "$T/est.csv" >"$T/cmp.out"
cmp_rc=$?
cat "$T/cmp.out"
[ $cmp_rc -eq 0 ] && ok || fail "the static derivatives at U0 are not recovered (above)"


# The whole campaign (modes G and H, the steady-force table, the named
# condition with its speed series) is fitted by tests/e2e_simman.sh.

[ "$fails" -eq 0 ] && echo "$nrun logged static runs at U0: the known model within the tolerances"
e2e_end
