#!/bin/sh
# Replays every kept fuzz input (testdata/fuzz/<parser>/*: the seeds and the
# crash inputs found so far) through its harness, built here with the
# ordinary C compiler against the CMake build's libpmm.a and
# fuzz/replay_main.c instead of libFuzzer: so a machine without clang still
# checks that no input that once crashed a parser, or broke one of the
# harnesses' checks (fuzz/*.c), does so again. With RUNNER set (e.g.
# "valgrind -q --error-exitcode=99") each replay runs under it.
# Usage: sh tests/regress_inputs.sh [BUILD_DIR]     (default: build)
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
case $build in /*) ;; *) build=$(pwd)/$build ;; esac
lib=$build/libpmm.a
[ -f "$lib" ] || { echo "regress_inputs: no $lib: build first (make build)" >&2; exit 2; }
out=$build/fuzz-replay
mkdir -p "$out"
cc=${CC:-cc}
libs="$(pkg-config --libs gsl inih plplot) -lcsv -lspqr -lcholmod -lsuitesparseconfig -lm"
fails=0
total=0
for h in series campaign runs model trials term plan; do
	bin=$out/replay_$h
	# shellcheck disable=SC2086
	if ! $cc -std=c11 -O1 -g -D_DEFAULT_SOURCE -I"$root/include" -I"$build/include" \
		"$root/fuzz/fuzz_$h.c" "$root/fuzz/fuzz_common.c" "$root/fuzz/replay_main.c" \
		"$lib" $libs -o "$bin"; then
		echo "FAIL: cannot build the $h replay" >&2
		fails=$((fails + 1))
		continue
	fi
	n=0
	for f in "$root/testdata/fuzz/$h"/*; do
		[ -f "$f" ] || continue
		n=$((n + 1))
		# shellcheck disable=SC2086
		if ! ${RUNNER:-} "$bin" "$f" >"$out/$h.log" 2>&1; then
			echo "FAIL: $h: $f" >&2
			tail -n 20 "$out/$h.log" >&2
			fails=$((fails + 1))
		fi
	done
	total=$((total + n))
	echo "regress_inputs: $h: $n inputs replayed"
done
echo "$((total - fails)) passed, $fails failed"
[ "$fails" -eq 0 ]
