#!/bin/sh
# Builds the libFuzzer harnesses (fuzz/Makefile) and runs each for a bounded
# time on its seed corpus testdata/fuzz/<parser>/, which also replays every
# kept crash input there first. Fails (exit 1) when a harness crashes, leaks,
# hangs or breaks one of its checks; the input is then left in
# $OUT/artifacts/<parser>/ and the command to replay it is printed.
#
# Usage: sh fuzz/run.sh [PARSER...]      (default: every harness)
# Environment: FUZZ_TIME  seconds per harness (default 25)
#              OUT        build folder (default build-fuzz)
#              FUZZ_ARGS  extra libFuzzer options
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
out=${OUT:-$root/build-fuzz}
time=${FUZZ_TIME:-25}
all="series campaign runs model trials term plan"
list=${*:-$all}

make -s -C "$root/fuzz" OUT="$out" || { echo "fuzz: build failed" >&2; exit 1; }

failed=""
for h in $list; do
	bin="$out/fuzz_$h"
	seeds="$root/testdata/fuzz/$h"
	[ -x "$bin" ] || { echo "fuzz: no harness '$h' (known: $all)" >&2; exit 2; }
	mkdir -p "$out/corpus/$h" "$out/artifacts/$h"
	dict=""
	[ -f "$root/fuzz/$h.dict" ] && dict="-dict=$root/fuzz/$h.dict"
	log="$out/fuzz_$h.log"
	echo "fuzz: $h for ${time}s (log $log)"
	# The writable corpus comes first: libFuzzer adds its new inputs there
	# and only reads the seeds.
	# shellcheck disable=SC2086
	"$bin" -max_total_time="$time" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
		-artifact_prefix="$out/artifacts/$h/" $dict ${FUZZ_ARGS:-} \
		"$out/corpus/$h" "$seeds" >"$log" 2>&1
	rc=$?
	stats=$(grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" |
		sed 's/^stat:://' | tr -s ' ' | tr '\n' ' ')
	cov=$(grep -E '#[0-9]+.*(DONE|INITED)' "$log" | tail -n 1 | grep -oE 'cov: [0-9]+ ft: [0-9]+')
	echo "fuzz: $h: exit $rc; $cov; $stats"
	if [ $rc -ne 0 ]; then
		failed="$failed $h"
		grep -E 'ERROR|broken promise|SUMMARY|Test unit written' "$log" | head -n 8
		echo "fuzz: replay with: $bin $out/artifacts/$h/<file>"
	fi
done
if [ -n "$failed" ]; then
	echo "fuzz: FAILED:$failed"
	exit 1
fi
echo "fuzz: all harnesses ran clean"
