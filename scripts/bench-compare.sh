#!/bin/sh
# pmm's least-squares and subset-selection figures beside R's lm + summary,
# leaps::regsubsets, statsmodels and numpy.linalg.lstsq on the same designs
# (the numbers pmm's benchmarks write), pinned to one core, in alternating
# rounds (pmm, peer, pmm, peer, ...), medians. Prints pmm's figure, the
# peer's, and how many times faster pmm is (> 1: pmm ahead).
#
# Usage: scripts/bench-compare.sh [BUILD] (make bench-compare). Environment:
#   ROUNDS   rounds per figure (default 5)
#   CPU      the core to pin to (default: the last one)
#   ROWS     rows of the stacked design (default 1000000)
#   OPENBLAS a directory holding OpenBLAS's libblas.so.3 and liblapack.so.3
#            (default: the first of Debian's openblas-serial, -pthread,
#            -openmp directories that exists); numpy and statsmodels are run
#            on the system's BLAS and, when this exists, on OpenBLAS too
#            (OPENBLAS_NUM_THREADS=1).
#   ONLY     dense, subsets or stacked: that part alone (default: all)
#   CONSTANT subsets: candidate (default: the constant term searched like the
#            others, leaps with intercept = FALSE), forced (in both), or both
#   CLOCK    cpu (default): every figure is process CPU time (pmm's
#            PMM_BENCH_CLOCK=cpu, R's user + system, Python's process_time),
#            fair on a shared machine; wall: elapsed time.
# Peers are optional (Debian: r-base-core, r-cran-leaps, python3-statsmodels,
# python3-pandas); a missing one is reported and skipped. Nothing here is
# needed by `make test`.
set -eu
build=${1:-build}
ROUNDS=${ROUNDS:-5}
CPU=${CPU:-$(($(nproc) - 1))}
ROWS=${ROWS:-1000000}
CLOCK=${CLOCK:-cpu}
ONLY=${ONLY:-}
want() { [ -z "$ONLY" ] || [ "$ONLY" = "$1" ]; }
export PMM_BENCH_CLOCK=$CLOCK
PY=${PYTHON:-/usr/bin/python3}
[ -x "$build/bench/bench_regress" ] && [ -x "$build/bench/bench_select" ] ||
	{ echo "bench-compare: build first (make build): no $build/bench/bench_regress" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
pin="taskset -c $CPU"
command -v taskset >/dev/null 2>&1 || pin=""

if [ -z "${OPENBLAS:-}" ]; then
	for d in /usr/lib/x86_64-linux-gnu/openblas-serial /usr/lib/x86_64-linux-gnu/openblas-pthread \
		/usr/lib/x86_64-linux-gnu/openblas-openmp; do
		[ -e "$d/libblas.so.3" ] && { OPENBLAS=$d; break; }
	done
fi
OPENBLAS=${OPENBLAS:-}
have_r=0; have_leaps=0; have_sm=0
command -v Rscript >/dev/null 2>&1 && have_r=1
[ $have_r = 1 ] && Rscript -e 'suppressMessages(library(leaps))' >/dev/null 2>&1 && have_leaps=1
"$PY" -c 'import numpy, statsmodels' >/dev/null 2>&1 && have_sm=1
sysblas=$(readlink -f /usr/lib/x86_64-linux-gnu/libblas.so.3 2>/dev/null || echo unknown)
echo "bench-compare: core $CPU, $ROUNDS alternating rounds, medians, $CLOCK time; system BLAS $sysblas;" \
	"OpenBLAS: ${OPENBLAS:-none}"
echo "pmm: GSL $(pkg-config --modversion gsl 2>/dev/null || echo '?') (its own CBLAS for the p x p steps); libpmm's row-block QR"

median() { sort -g | awk '{v[NR] = $1} END {if (NR == 0) print "nan"; else print v[int((NR + 1) / 2)]}'; }
# row FIGURE PMM PEERNAME PEER MODE: MODE rate (higher is better) or time
row() {
	awk -v f="$1" -v a="$2" -v n="$3" -v b="$4" -v m="$5" 'BEGIN {
		r = (a + 0 > 0 && b + 0 > 0) ? (m == "rate" ? a / b : b / a) : 0;
		ratio = "-"; if (r > 0) ratio = sprintf("x%.2f", r)
		printf "%-34s pmm %-12s %-24s %-12s %s\n", f, a, n, b, ratio }'
}

# ---- the designs ----
$pin "$build/bench/bench_regress" --only dense --rounds 1 --write "$work" >/dev/null
$pin "$build/bench/bench_select" --csv "$work" --rounds 1 >/dev/null

cat >"$work/lm.R" <<'EOF'
a <- commandArgs(TRUE); n <- 10000; p <- 20
tm <- function() { t <- proc.time(); if (Sys.getenv("PMM_BENCH_CLOCK") == "cpu") t[["user.self"]] + t[["sys.self"]] else t[["elapsed"]] }
X <- matrix(readBin(file.path(a[1], "dense_X.f64"), "double", n * p), nrow = n, byrow = TRUE)
y <- readBin(file.path(a[1], "dense_y.f64"), "double", n)
Xs <- X[, -1]; s <- summary(lm(y ~ Xs)) # warm up
fits <- 0; t0 <- tm()
repeat { s <- summary(lm(y ~ Xs)); fits <- fits + 1; t <- tm() - t0; if (t >= 0.5) break }
cat(sprintf("%.1f\n", fits / t))
EOF
# leaps solves pmm's problem: with "candidate" the constant (column 1, term
# "0") is a column like the others (intercept = FALSE), as in pmm's default;
# with "forced" it is leaps' intercept and pmm forces it in (--force-constant).
cat >"$work/leaps.R" <<'EOF'
suppressMessages(library(leaps))
a <- commandArgs(TRUE); d <- read.csv(a[1]); forced <- a[2] == "forced"
tm <- function() { t <- proc.time(); if (Sys.getenv("PMM_BENCH_CLOCK") == "cpu") t[["user.self"]] + t[["sys.self"]] else t[["elapsed"]] }
X <- as.matrix(if (forced) d[, -c(1, ncol(d))] else d[, -ncol(d)]); y <- d$y
one <- function() summary(regsubsets(X, y, nvmax = ncol(X), nbest = 1, method = "exhaustive",
                                     really.big = TRUE, intercept = forced))
s <- one() # warm up
k <- 0; t0 <- tm()  # repeated for 0.5 s: proc.time ticks in ms
repeat { s <- one(); k <- k + 1; t <- tm() - t0; if (t >= 0.5) break }
cat(sprintf("%.6f\n", t / k))
EOF
cat >"$work/sm.py" <<'EOF'
import os, resource, sys, time
import numpy as np
import statsmodels.api as sm
what, d = sys.argv[1], sys.argv[2]
clock = time.process_time if os.environ.get("PMM_BENCH_CLOCK") == "cpu" else time.perf_counter
def full(X, y):
    r = sm.OLS(y, X).fit()
    return (r.params, r.bse, r.tvalues, r.pvalues, r.conf_int(), r.rsquared, r.rsquared_adj,
            r.fvalue, r.f_pvalue, r.aic, r.bic, r.condition_number)
if what == "dense":
    X = np.fromfile(d + "/dense_X.f64").reshape(10000, 20); y = np.fromfile(d + "/dense_y.f64")
    full(X, y)  # warm up
    fits, t0 = 0, clock()
    while True:
        full(X, y); fits += 1; t = clock() - t0
        if t >= 0.5: break
    print("%.1f" % (fits / t))
else:
    y = np.fromfile(d + "/stacked_y.f64"); X = np.fromfile(d + "/stacked_X.f64").reshape(len(y), -1)
    t0 = clock()
    if what == "lstsq":
        np.linalg.lstsq(X, y, rcond=None)
    else:
        full(X, y)
    t = clock() - t0
    print("%.3f %.0f" % (t, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0))
EOF

if want dense; then
# ---- dense 10 000 x 20, full statistics: fits/s ----
# the first line: the default (refinement by the rule)
pmm_dense() { $pin "$build/bench/bench_regress" --only dense --rounds 1 | sed -n '1s/.*: \([0-9.]*\) fits\/s.*/\1/p'; }
: >"$work/d.pmm"; : >"$work/d.r"; : >"$work/d.sm"; : >"$work/d.smo"
for k in $(seq "$ROUNDS"); do
	pmm_dense >>"$work/d.pmm"
	[ $have_r = 1 ] && $pin Rscript "$work/lm.R" "$work" >>"$work/d.r"
	[ $have_sm = 1 ] && $pin "$PY" "$work/sm.py" dense "$work" >>"$work/d.sm"
	[ $have_sm = 1 ] && [ -n "$OPENBLAS" ] &&
		LD_LIBRARY_PATH="$OPENBLAS" OPENBLAS_NUM_THREADS=1 $pin "$PY" "$work/sm.py" dense "$work" >>"$work/d.smo"
done
dp=$(median <"$work/d.pmm")
echo "== dense 10000 x 20, full statistics (fits/s, higher is better)"
[ $have_r = 1 ] && row "dense fits/s" "$dp" "R lm+summary" "$(median <"$work/d.r")" rate
[ $have_sm = 1 ] && row "dense fits/s" "$dp" "statsmodels (sys BLAS)" "$(median <"$work/d.sm")" rate
[ -s "$work/d.smo" ] && row "dense fits/s" "$dp" "statsmodels (OpenBLAS)" "$(median <"$work/d.smo")" rate
[ $have_r = 1 ] || [ $have_sm = 1 ] || echo "dense: pmm $dp fits/s; no peer installed (r-base-core, python3-statsmodels)"

fi

if want subsets; then
# ---- all subsets, best model of each size: seconds ----
# Two pmm figures: "RSS only" is the search alone, what regsubsets + summary
# return (the best model of each size, its RSS, R^2, Cp, BIC): like for
# like. "refitted" is pmm_select as users get it, every kept model refitted
# by the dense engine with full statistics (t, VIF, leverages, PRESS, cond).
# CONSTANT=candidate (default), forced or both: the constant searched like
# the other candidates (2^p - 1 subsets), or forced in (2^(p-1)); both
# programs solve the same problem and keep the same models.
echo "== all subsets, 200 rows, best model of each size (s, lower is better)"
for c in $(if [ "${CONSTANT:-candidate}" = both ]; then echo candidate forced; else echo "${CONSTANT:-candidate}"; fi); do
for p in 20 24 30; do
	: >"$work/s.pmm"; : >"$work/s.rss"; : >"$work/s.leaps"
	flag=""; label="subsets $p"
	[ "$c" = forced ] && { flag="--force-constant"; label="subsets $p, constant in"; }
	for k in $(seq "$ROUNDS"); do
		$pin "$build/bench/bench_select" --only "$p" --rounds 5 $flag >"$work/s.out"
		sed -n 's/.*each size: \([0-9.]*\) s (branch.*/\1/p' "$work/s.out" >>"$work/s.pmm"
		sed -n 's/.*RSS only: \([0-9.]*\) s (search.*/\1/p' "$work/s.out" >>"$work/s.rss"
		[ $have_leaps = 1 ] && $pin Rscript "$work/leaps.R" "$work/subsets_$p.csv" "$c" >>"$work/s.leaps"
	done
	if [ $have_leaps = 1 ]; then
		row "$label, RSS only" "$(median <"$work/s.rss")" "leaps::regsubsets" "$(median <"$work/s.leaps")" time
		row "$label, refitted" "$(median <"$work/s.pmm")" "leaps::regsubsets" "$(median <"$work/s.leaps")" time
	else
		echo "$label: pmm $(median <"$work/s.rss") s RSS only, $(median <"$work/s.pmm") s refitted; leaps not installed (r-cran-leaps)"
	fi
done
done

fi

if want stacked; then
# ---- stacked ROWS x 30: seconds and peak MiB ----
echo "== stacked $ROWS x 30, ~8 nonzeros a row (s, lower is better; peak RSS MiB)"
$pin "$build/bench/bench_regress" --only stacked --rows "$ROWS" --write "$work" >/dev/null
: >"$work/t.pmm"; : >"$work/t.ls"; : >"$work/t.lso"; : >"$work/t.sm"
pmm_stacked() { $pin "$build/bench/bench_regress" --only stacked --rows "$ROWS" |
	awk '/^sparse/ {for (i = 1; i <= NF; i++) {if ($i == "s,") t = $(i - 1); if ($i == "MiB") {m = $(i - 1); break}} print t, m}'; }
rounds_big=$(( ROUNDS < 3 ? ROUNDS : 3 ))
for k in $(seq "$rounds_big"); do
	pmm_stacked >>"$work/t.pmm"
	if [ $have_sm = 1 ]; then
		$pin "$PY" "$work/sm.py" lstsq "$work" >>"$work/t.ls"
		[ -n "$OPENBLAS" ] && LD_LIBRARY_PATH="$OPENBLAS" OPENBLAS_NUM_THREADS=1 \
			$pin "$PY" "$work/sm.py" lstsq "$work" >>"$work/t.lso"
		[ -n "$OPENBLAS" ] && LD_LIBRARY_PATH="$OPENBLAS" OPENBLAS_NUM_THREADS=1 \
			$pin "$PY" "$work/sm.py" full "$work" >>"$work/t.sm"
	fi
done
tp=$(cut -d' ' -f1 "$work/t.pmm" | median); mp=$(cut -d' ' -f2 "$work/t.pmm" | median)
echo "pmm (full statistics): $tp s, peak $mp MiB"
if [ $have_sm = 1 ]; then
	row "stacked s" "$tp" "numpy lstsq (sys BLAS)" "$(cut -d' ' -f1 "$work/t.ls" | median)" time
	echo "   numpy lstsq peak $(cut -d' ' -f2 "$work/t.ls" | median) MiB (no statistics)"
	if [ -s "$work/t.lso" ]; then
		row "stacked s" "$tp" "numpy lstsq (OpenBLAS)" "$(cut -d' ' -f1 "$work/t.lso" | median)" time
		row "stacked s" "$tp" "statsmodels (OpenBLAS)" "$(cut -d' ' -f1 "$work/t.sm" | median)" time
		echo "   statsmodels peak $(cut -d' ' -f2 "$work/t.sm" | median) MiB"
	fi
fi
fi
