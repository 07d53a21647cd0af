#!/bin/sh
# The simman-like campaign's logged static drift (A) and static rudder (B)
# runs at the approach speed U0, analysed and fitted by pmm as it stands
# without named conditions, steady-force tables or modes G and H: the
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
set -u
PMM=$1
SRC=$2
D=$(cd "$SRC/testdata/simman-like" && pwd) || exit 1
T=$(mktemp -d "${TMPDIR:-/tmp}/pmm-e2e-simman-static.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
fails=0
fail() {
	echo "FAIL: $*" >&2
	fails=$((fails + 1))
}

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
[ "$nrun" -ge 20 ] || fail "only $nrun logged A and B runs at U0 = $U0 m/s found in runs.csv"

"$PMM" check "$T/campaign.ini" >"$T/check.out" 2>"$T/check.err" ||
	fail "pmm check exits $?: $(tail -3 "$T/check.err")"

# every run analysed, none flagged
"$PMM" harmonics -f csv "$T/campaign.ini" >"$T/h.csv" 2>"$T/h.err" ||
	fail "pmm harmonics exits $?: $(tail -3 "$T/h.err")"
nok=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next } $c["flags"] == "ok"' "$T/h.csv" | wc -l)
[ "$nok" -eq "$nrun" ] || fail "$nok of $nrun runs analysed ok: $(awk -F, 'NR > 1 && $NF != "ok" { print $1 ": " $NF }' "$T/h.csv" | head -5)"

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
	[ -n "$terms" ] || { fail "no static-U0 terms of $eq in tolerances.csv"; continue; }
	# shellcheck disable=SC2086
	"$PMM" fit --table "$T/rows.csv" --response $eq --terms "$terms" --select none -f csv \
		>"$T/fit-$eq.csv" 2>"$T/fit-$eq.err" || { fail "pmm fit --table for $eq exits $?: $(cat "$T/fit-$eq.err")"; continue; }
	awk -F, -v eq=$eq 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
		$c["chosen"] == 1 { t = $c["term"]; if (t == "vav") t = "v|v|"
			print eq "," t "," $c["estimate"] "," $c["std_error"] }' "$T/fit-$eq.csv" >>"$T/est.csv"
done
awk -F, -v fit=static-U0 -f "$SRC/tests/simman_compare.awk" "$D/tolerances.csv" "$T/est.csv" >"$T/cmp.out"
cmp_rc=$?
cat "$T/cmp.out"
[ $cmp_rc -eq 0 ] || fail "the static derivatives at U0 are not recovered (above)"


# 2. The whole campaign as the rows SPEC-14 defines (one per run: the terms
# at the measured mean state, the force with the rigid-body force added back,
# eta = (n/n0)(U0/U)), built without the features issue 14 adds: the logs'
# prime means by `pmm harmonics` (G logs read as static rudder runs, H logs as
# static drift runs: today's pmm takes neither mode and ignores a yaw rate),
# the yaw rate and propeller rate means of the logs, the rigid-body forces
# and the table rows' primes here. `pmm fit --table` with backward selection
# on eq. (5)'s candidates (with the G cross terms) must recover the model
# within the `full` tolerances, keep the required terms and drop the eta
# children vn, vvn, which the drift runs at eta = 1 +- 0.5 % cannot tell from
# their parents.
awk -F, -v dir="$D" 'BEGIN { OFS = "," }
	/^#/ { next }
	!h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1
	     print "id,file,mode,h_T,speed [m/s],drift [deg],rudder [deg]"; next }
	$c["file"] != "" { m = $c["mode"]; if (m == "G") m = "B"; if (m == "H") m = "A"
		print $c["id"], dir "/" $c["file"], m, $c["h_T"], $c["speed [m/s]"], $c["drift [deg]"], $c["rudder [deg]"] }' \
	"$D/runs.csv" >"$T/runs.csv"
"$PMM" harmonics -f csv "$T/campaign.ini" >"$T/all.csv" 2>"$T/all.err" ||
	fail "pmm harmonics of all logs exits $?: $(tail -3 "$T/all.err")"
# the particulars: Lpp, rho, U0 and m', x'G of the model; n0 of the campaign
n0=$(awk -F' *= *' '/^\[condition /{s = 1} s && $1 == "propeller_rate" { print $2 + 0; exit }' "$D/campaign.ini")
awk -F, -v dir="$D" -v n0="$n0" '
	function abs(x) { return x < 0 ? -x : x }
	# one row: state (U, beta, delta, n, r) and logged forces, SI
	function emit(U, beta, delta, n, r, X, Y, N,    u, v, q) {
		u = U * cos(beta); v = -U * sin(beta); q = 0.5 * rho * U * U * L * L
		X += m * (-v * r - xg * r * r); Y += m * u * r; N += m * xg * u * r
		printf "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", -sin(beta), abs(sin(beta)),
			r * L / U, abs(r * L / U), delta, (n / n0) * (u0 / U), X / q, Y / q, N / (q * L)
	}
	# the means of columns 3 (r) and 5 (n) over the steady window of a log
	function logmeans(f,    line, k, x, s3, s5) {
		k = 0; s3 = 0; s5 = 0
		while ((getline line < f) > 0) {
			if (line ~ /^#/ || line ~ /^time/) continue
			if (++k <= skip) continue
			split(line, x, ","); s3 += x[3]; s5 += x[5]
		}
		close(f); mr = s3 / (k - skip); mn = s5 / (k - skip)
	}
	BEGIN { pi = atan2(0, -1); skip = 60; print "v,av,r,ar,d,n,X,Y,N" }
	FILENAME ~ /true-model.csv$/ {
		if ($1 == "ship" && $5 == "Lpp") L = $6
		if ($1 == "ship" && $5 == "rho") rho = $6
		if ($1 == "condition") u0 = $6
		if ($1 == "mass" && $5 == "m") mp = $6
		if ($1 == "mass" && $5 == "xG") xgp = $6
		next
	}
	FILENAME ~ /all.csv$/ {
		if (FNR == 1) { for (i = 1; i <= NF; i++) a[$i] = i; m = mp * 0.5 * rho * L ^ 3; xg = xgp * L; next }
		id = $a["run"]; U[id] = $a["U [m/s]"]; B[id] = $a["beta [deg]"] * pi / 180; DL[id] = $a["delta [deg]"] * pi / 180
		q = 0.5 * rho * U[id] ^ 2 * L * L
		FX[id] = $a["X'"'"'0"] * q; FY[id] = $a["Y'"'"'0"] * q; FN[id] = $a["N'"'"'0"] * q * L
		next
	}
	/^#/ { next }
	!h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	$c["file"] != "" {
		id = $c["id"]; logmeans(dir "/" $c["file"])
		emit(U[id], B[id], DL[id], mn, $c["mode"] == "H" ? mr * pi / 180 : 0, FX[id], FY[id], FN[id]); next
	}
	{ Ut = $c["speed [m/s]"]; r = $c["yaw_rate [deg/s]"] == "" ? 0 : $c["yaw_rate [deg/s]"] * pi / 180
	  emit(Ut, $c["drift [deg]"] * pi / 180, $c["rudder [deg]"] * pi / 180, $c["eta"] * n0 * Ut / u0, r,
	       $c["X [N]"], $c["Y [N]"], $c["N [N*m]"]) }' \
	"$D/true-model.csv" "$T/all.csv" "$D/runs.csv" >"$T/rows-all.csv"
nrows=$(($(wc -l <"$T/rows-all.csv") - 1))
nall=$(awk '!/^#/' "$D/runs.csv" | wc -l)
[ "$nrows" -eq $((nall - 1)) ] || fail "$nrows rows built for $((nall - 1)) runs"
XT="0 n n*n v*v r*r d*d v*r v*d v*v*n d*d*n"
YT="0 n v r d v*n d*n v*av r*ar d*d*d v*v*r v*r*r v*v*d v*d*d"
: >"$T/est-all.csv"
for eq in X Y N; do
	terms=$YT
	[ $eq = X ] && terms=$XT
	"$PMM" fit --table "$T/rows-all.csv" --response $eq --terms "$terms" -f csv \
		>"$T/fitall-$eq.csv" 2>"$T/fitall-$eq.err" || { fail "pmm fit --table (all runs) for $eq exits $?: $(cat "$T/fitall-$eq.err")"; continue; }
	awk -F, -v eq=$eq 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
		$c["chosen"] == 1 { t = $c["term"]; sub(/^v\*av$/, "v|v|", t); sub(/^r\*ar$/, "r|r|", t); gsub(/\*/, "", t)
			print eq "," t "," $c["estimate"] "," $c["std_error"] }' "$T/fitall-$eq.csv" >>"$T/est-all.csv"
done
echo "== all $nrows runs as SPEC-14 rows, backward selection"
awk -F, -v fit=full -f "$SRC/tests/simman_compare.awk" "$D/tolerances.csv" "$T/est-all.csv" >"$T/cmp-all.out"
cmp_rc=$?
cat "$T/cmp-all.out"
[ $cmp_rc -eq 0 ] || fail "the campaign's rows do not recover the known model (above)"

if [ $fails -ne 0 ]; then
	echo "$fails failure(s)"
	exit 1
fi
echo "ok: $nrun logged static runs at U0 and all $nrows runs as rows: the known model within the tolerances"
