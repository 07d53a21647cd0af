# Compares fitted coefficients with the known model of the simman-like
# campaign (testdata/simman-like/README.md), within the tolerances that
# tests/gen_simman.c derived from the noise by Monte Carlo.
#   awk -F, -v fit=NAME -f simman_compare.awk TOLERANCES ESTIMATES
# TOLERANCES: testdata/simman-like/tolerances.csv; the rows of fit NAME
#   (fit,equation,term,true,mean,sd,tolerance,expected_t,required).
# ESTIMATES: CSV rows equation,term,estimate,std_error (no header).
# Every estimated term must be a term of the model within its tolerance; a
# term the model has with required = yes (expected t >= 10) must be there.
# Prints one line per term; the last line is "N failure(s)"; exits 1 on any.
FNR == 1 && NR == 1 { next }
NR == FNR {
	if ($1 != fit)
		next
	k = $2 SUBSEP $3
	truth[k] = $4; sd[k] = $6; tol[k] = $7; req[k] = $9
	order[++nt] = k
	next
}
{
	k = $1 SUBSEP $2
	if (k in est) {
		printf "FAIL %s'%s: estimated twice\n", $1, $2
		bad++
	}
	est[k] = $3; se[k] = $4
	eorder[++ne] = k
}
function abs(x) { return x < 0 ? -x : x }
END {
	if (nt == 0) {
		printf "FAIL: no tolerances for the fit '%s'\n", fit
		exit 1
	}
	for (i = 1; i <= nt; i++) {
		k = order[i]
		split(k, p, SUBSEP)
		if (!(k in est)) {
			if (req[k] == "yes") {
				printf "FAIL %s'%s: missing (true %s, expected t %.3g)\n", p[1], p[2], truth[k], abs(truth[k]) / sd[k]
				bad++
			} else
				printf "ok   %s'%s: left out (true %s, expected t %.3g: not required)\n", p[1], p[2], truth[k], abs(truth[k]) / sd[k]
			continue
		}
		d = est[k] - truth[k]
		okay = abs(d) <= tol[k]
		printf "%s %s'%s: %.6g, true %s, off by %.3g = %.2f sd (tolerance %s = 4 sd; reported se %.3g)\n", okay ? "ok  " : "FAIL", p[1], p[2], est[k], truth[k], d, d / sd[k], tol[k], se[k]
		if (!okay)
			bad++
	}
	for (i = 1; i <= ne; i++) {
		k = eorder[i]
		if (k in truth)
			continue
		split(k, p, SUBSEP)
		printf "FAIL %s'%s: %s kept, a term that the true model lacks or that no run determines (no tolerance for it)\n", p[1], p[2], est[k]
		bad++
	}
	printf "%d failure(s)\n", bad
	exit bad > 0
}
