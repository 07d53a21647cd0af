#!/bin/sh
# Replays every kept fuzz input (testdata/fuzz/<parser>/*: the seeds and the
# crash inputs found so far) through its harness, built here with the
# ordinary C compiler against the CMake build's libpmm.a and
# fuzz/replay_main.c instead of libFuzzer: so a machine without clang still
# checks that no input that once crashed a parser, or broke one of the
# harnesses' checks (fuzz/*.c), does so again. With RUNNER set (e.g.
# "valgrind -q --error-exitcode=99") each replay runs under it.
# Usage: sh tests/regress_inputs.sh [BUILD_DIR]     (default: build)
. "$(dirname "$0")/e2e-lib.sh"
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
case $build in /*) ;; *) build=$(pwd)/$build ;; esac
lib=$build/libpmm.a
[ -f "$lib" ] || { echo "regress_inputs: no $lib: build first (make build)" >&2; exit 2; }
out=$build/fuzz-replay
mkdir -p "$out"
e2e_tmp
cc=${CC:-cc}
libs="$(pkg-config --libs gsl inih plplot) -lcsv -lspqr -lcholmod -lsuitesparseconfig -lm"
for h in series campaign runs model trials term plan; do
	bin=$out/replay_$h
	# shellcheck disable=SC2086
	if ! $cc -std=c11 -O1 -g -D_DEFAULT_SOURCE -I"$root/include" -I"$build/include" \
		"$root/fuzz/fuzz_$h.c" "$root/fuzz/fuzz_common.c" "$root/fuzz/replay_main.c" \
		"$lib" $libs -o "$bin"; then
		fail "cannot build the $h replay"
		continue
	fi
	n=0
	for f in "$root/testdata/fuzz/$h"/*; do
		[ -f "$f" ] || continue
		n=$((n + 1))
		# shellcheck disable=SC2086
		if ${RUNNER:-} "$bin" "$f" >"$out/$h.log" 2>&1; then
			ok
		else
			fail "$h: $f"
			tail -n 20 "$out/$h.log" >&2
		fi
	done
	echo "regress_inputs: $h: $n inputs replayed"
done
e2e_end
