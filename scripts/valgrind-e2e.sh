#!/bin/sh
# The end-to-end tests (tests/e2e_*.sh) and the bad-input cases (testdata/bad/*/)
# with pmm under valgrind, JOBS at a time (`make valgrind`). Each test writes
# its log to BUILD/<test>.valgrind.log; a failing one is named with the tail
# of its log, and the script exits 1 if any failed.
# Usage: sh scripts/valgrind-e2e.sh BUILD_DIR
# Environment: VALGRIND  the valgrind command line (Makefile's VALGRIND)
#              SKIP      space-separated e2e test names left out (e2e_demo)
#              JOBS      tests at once (default: the number of cores)
set -u
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: valgrind-e2e.sh BUILD_DIR}
case $build in /*) ;; *) build=$(pwd)/$build ;; esac
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
: "${VALGRIND:?set VALGRIND to the valgrind command line}"
wrapper=$build/pmm-valgrind
printf '#!/bin/sh\nexec %s "%s" "$@"\n' "$VALGRIND" "$build/pmm" >"$wrapper"
chmod +x "$wrapper"

# one line per job: KIND PATH
list=$build/valgrind-jobs.txt
: >"$list"
# the longest first, so that JOBS at a time end together: by size, as a
# stand-in for run time
for t in $(ls -S "$root"/tests/e2e_*.sh); do
	name=$(basename "$t" .sh)
	case " ${SKIP:-} " in *" $name "*) echo "valgrind: skipped $name"; continue ;; esac
	echo "e2e $t" >>"$list"
done
for d in "$root"/testdata/bad/*/; do
	echo "bad $d" >>"$list"
done

status=0
# xargs runs the jobs JOBS at a time; a job failing makes xargs exit 123
# each line of the list is one job: KIND PATH (paths hold no blanks)
xargs -P "$jobs" -L 1 sh -c '
	build=$0; root=$1; wrapper=$2; kind=$3; path=$4
	if [ "$kind" = e2e ]; then
		log=$build/$(basename "$path" .sh).valgrind.log
		(cd "$build" && sh "$path" "$wrapper" "$root") >"$log" 2>&1
	else
		log=$build/bad-$(basename "$path").valgrind.log
		sh "$root/tests/bad_input.sh" "$wrapper" "$path" >"$log" 2>&1
	fi
	rc=$?
	if [ $rc -ne 0 ]; then
		echo "FAIL: $path (exit $rc, see $log)"
		tail -n 20 "$log"
		exit 1
	fi
	[ "$kind" = e2e ] && echo "valgrind: $(basename "$path") ok"
	exit 0
' "$build" "$root" "$wrapper" <"$list" || status=1
[ $status -eq 0 ] && echo "valgrind: every end-to-end test and bad-input case ran clean"
exit $status
