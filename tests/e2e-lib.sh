# The shared parts of the end-to-end test scripts (tests/e2e_*.sh,
# tests/bad_input.sh, tests/simman_data.sh, tests/install.sh,
# tests/regress_inputs.sh), sourced by each from its own folder, so that it is
# found whatever the working folder and build tree (ctest in build/,
# build-sanitize/, build-tsan/; scripts/valgrind-e2e.sh; a clean clone):
#     . "$(dirname "$0")/e2e-lib.sh"
#     e2e_begin "$@"          # PMM, SRC, T, the counters
#     ...checks...
#     e2e_end                 # the summary line and the exit status
# POSIX sh (the scripts run under /bin/sh, dash). The name stays outside the
# e2e_*.sh glob of tests/CMakeLists.txt and scripts/valgrind-e2e.sh: this
# file is no test.
#
# A check is counted once, passed (ok) or failed (fail: its FAIL line on the
# stderr the script was started with, so also from inside a redirected call);
# the summary is "NAME: P passed, F failed" and the status 1 on any failure,
# or when no check ran at all.
set -u

# e2e_tmp: the scratch folder T, removed on exit, and the counters at 0
e2e_tmp() {
	E2E_NAME=${E2E_NAME:-$(basename "$0" .sh)}
	T=$(mktemp -d "${TMPDIR:-/tmp}/pmm-$E2E_NAME.XXXXXX") || exit 1
	trap 'rm -rf "$T"' EXIT
	trap 'exit 1' INT TERM
	pass=0 fails=0
	exec 3>&2
}

# e2e_begin PMM_BINARY SOURCE_DIR: PMM, SRC (absolute), then e2e_tmp
e2e_begin() {
	E2E_NAME=$(basename "$0" .sh)
	if [ $# -ne 2 ]; then
		echo "usage: sh $0 PMM_BINARY SOURCE_DIR" >&2
		exit 2
	fi
	PMM=$1
	SRC=$(cd "$2" 2>/dev/null && pwd) || { echo "FAIL: $E2E_NAME: no source folder '$2'" >&2; exit 1; }
	e2e_tmp
}

ok() { pass=$((pass + 1)); }
# fail TEXT...: a failed check, said; returns 0, so that `COND && ok || fail` and
# `COND && fail ... || ok` count one check each
fail() {
	echo "FAIL: $*" >&3
	fails=$((fails + 1))
	return 0
}

# check DESCRIPTION EXPRESSION: one check, the expression eval'ed
check() { if eval "$2"; then ok; else fail "$1"; fi; }

# exits CODE DESCRIPTION COMMAND...: runs COMMAND with the redirections of the
# call, and checks its exit status
exits() {
	e2e_want=$1 e2e_what=$2
	shift 2
	"$@"
	e2e_got=$?
	if [ "$e2e_got" -eq "$e2e_want" ]; then ok; else fail "$e2e_what: exit $e2e_got, expected $e2e_want"; fi
}

# expect CODE TEXT DESCRIPTION COMMAND...: runs COMMAND (stdout to $T/out,
# stderr to $T/err, at most E2E_TIMEOUT seconds where that is set); one check:
# the exit status is CODE and, where TEXT is not empty, stderr holds TEXT
expect() { e2e_expect - "$@"; }
# refuses CODE TEXT DESCRIPTION COMMAND...: expect, and nothing on stdout (a
# refusal prints nothing that looks like a result)
refuses() { e2e_expect quiet "$@"; }
e2e_expect() {
	e2e_quiet=$1 e2e_want=$2 e2e_text=$3 e2e_what=$4
	shift 4
	${E2E_TIMEOUT:+timeout "$E2E_TIMEOUT"} "$@" >"$T/out" 2>"$T/err"
	e2e_got=$?
	if [ "$e2e_got" -ne "$e2e_want" ]; then
		fail "$e2e_what: exit $e2e_got, expected $e2e_want: $(cat "$T/err")"
	elif [ -n "$e2e_text" ] && ! grep -qF -- "$e2e_text" "$T/err"; then
		fail "$e2e_what: stderr lacks '$e2e_text': $(cat "$T/err")"
	elif [ "$e2e_quiet" = quiet ] && [ -s "$T/out" ]; then
		fail "$e2e_what: stdout is not empty: $(head -c 200 "$T/out")"
	else
		ok
	fi
}

# shipped_campaign DIR [deep]: a copy of the shipped Esso Osaka campaign
# (testdata/esso-osaka/campaign) in DIR to change; with `deep`, its deep-water
# runs (h/T 11.9: 82 of 246) alone
shipped_campaign() {
	cp -r "$SRC/testdata/esso-osaka/campaign" "$1" || exit 1
	if [ "${2:-}" = deep ]; then
		grep -v '^h1\.[25]-' "$1/runs.csv" >"$1/runs.csv.tmp" && mv "$1/runs.csv.tmp" "$1/runs.csv" || exit 1
		rm -f "$1"/runs/h1.2-*.csv "$1"/runs/h1.5-*.csv
	fi
}

# no_temp WHAT: one check, no temporary folder of pmm synth left in $T
no_temp() {
	left=$(ls -a "$T" | grep '\.synth-' || true)
	[ -z "$left" ] && ok || fail "$1: temporary names left: $left"
}

# e2e_end: the summary; exit 1 on a failure or when no check ran
e2e_end() {
	echo "$E2E_NAME: $pass passed, $fails failed"
	[ "$fails" -eq 0 ] && [ "$pass" -gt 0 ] || exit 1
	exit 0
}
