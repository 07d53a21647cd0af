#!/bin/sh
# End-to-end test of pmm on damaged inputs and failing outputs (issue 9,
# docs/robustness.md): a run log truncated mid-row, a campaign whose run
# files or runs list are missing, an output folder that cannot be written,
# a file-size limit hit in the middle of a write (`ulimit -f`: the same EFBIG path as a full disk), and
# standard output on /dev/full. Each case checks the exit code (2 bad input,
# 1 a failed write), the message on stderr, that nothing was printed that
# looks like a result, and that no finished-looking output file is left.
# The campaign is a small one written by `pmm synth` from testdata/table2.
# A log that changes while it is read is tests/test_damaged.c: only there
# can the bytes each read sees be fixed (pmm opens a log twice, and a FIFO
# shared by two opens pairs readers and writers by timing).
# Usage: sh e2e_damaged.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
MODEL=$SRC/testdata/table2/model-4.csv
PLAN=$SRC/testdata/table2/plan.ini
ESSO=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
# every command of expect at most 20 s
E2E_TIMEOUT=20
# says WHAT TEXT: stderr of the last command holds TEXT
says() {
	if grep -qF -- "$2" "$T/err"; then ok; else fail "$1: stderr lacks '$2': $(cat "$T/err")"; fi
}
# quiet WHAT: the last command printed nothing on stdout
quiet() {
	if [ -s "$T/out" ]; then fail "$1: stdout not empty: $(head -c 200 "$T/out")"; else ok; fi
}
# absent WHAT FILE...: none of the files exists
absent() {
	what=$1
	shift
	for f in "$@"; do
		if [ -e "$f" ]; then fail "$what: $f was left behind"; else ok; fi
	done
}

# ---- a good campaign to damage ----
"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/good" 2>"$T/err" || { cat "$T/err"; exit 1; }
expect 0 "" "the undamaged campaign" "$PMM" harmonics "$T/good/campaign.ini"
cp "$T/out" "$T/good.harmonics"
LOG=$(sed -n 's/^[^#][^,]*,\(runs\/[^,]*\),.*/\1/p' "$T/good/runs.csv" | head -n 1)
[ -n "$LOG" ] || { echo "no run in the synthesised campaign"; exit 1; }

# copy NAME: a fresh copy of the good campaign in $T/NAME
copy() {
	rm -rf "${T:?}/$1"
	cp -R "$T/good" "$T/$1"
}

# ---- a run log truncated mid-row ----
# (a) cut just after a delimiter: the next field is empty
copy trunc
head -n 30 "$T/good/$LOG" >"$T/trunc/$LOG"
printf '%s,' "$(sed -n 31p "$T/good/$LOG" | cut -d, -f1-3)" >>"$T/trunc/$LOG"
expect 2 "" "log truncated after a delimiter" "$PMM" harmonics "$T/trunc/campaign.ini"
says "log truncated after a delimiter" "$LOG:31:4:"
says "log truncated after a delimiter" "empty field"
quiet "log truncated after a delimiter"
# (b) inside a number's exponent: '1.5e' is not a number
head -n 30 "$T/good/$LOG" >"$T/trunc/$LOG"
printf '%s' "$(sed -n 31p "$T/good/$LOG" | cut -d, -f1-2),1.5e" >>"$T/trunc/$LOG"
expect 2 "" "log truncated inside a number" "$PMM" harmonics "$T/trunc/campaign.ini"
says "log truncated inside a number" "$LOG:31:3:"
says "log truncated inside a number" "expected a finite decimal number, found '1.5e'"
quiet "log truncated inside a number"
# (c) whole fields lost at the end of the last row
head -n 30 "$T/good/$LOG" >"$T/trunc/$LOG"
printf '%s\n' "$(sed -n 31p "$T/good/$LOG" | cut -d, -f1-3)" >>"$T/trunc/$LOG"
expect 2 "" "log truncated to three fields" "$PMM" harmonics "$T/trunc/campaign.ini"
says "log truncated to three fields" "ragged row: 3 fields"
quiet "log truncated to three fields"
# (d) with --keep-going the other runs are analysed, INCOMPLETE is said (on
# stderr: the CSV on stdout stays one table of the runs that were analysed)
# and the exit status is still 2: the damaged run is never silently dropped
expect 2 "" "--keep-going over a truncated log" "$PMM" harmonics -k "$T/trunc/campaign.ini"
says "--keep-going over a truncated log" "ragged row"
if grep -q "INCOMPLETE" "$T/err" && ! grep -q '^#' "$T/out" && [ "$(wc -l <"$T/out")" -gt 1 ]; then ok
else fail "--keep-going: INCOMPLETE not said, or the CSV is not one table"; fi

# ---- a campaign whose runs are missing ----
copy missing
rm -f "$T/missing/$LOG"
expect 2 "" "a run file missing" "$PMM" harmonics "$T/missing/campaign.ini"
says "a run file missing" "$LOG"
says "a run file missing" "cannot open"
quiet "a run file missing"
rm -rf "$T/missing/runs"
expect 2 "" "the runs folder missing" "$PMM" harmonics "$T/missing/campaign.ini"
says "the runs folder missing" "cannot open"
quiet "the runs folder missing"
expect 2 "" "fit: the runs folder missing" "$PMM" fit --all -o "$T/missing/model.csv" "$T/missing/campaign.ini"
says "fit: the runs folder missing" "cannot open"
absent "fit: the runs folder missing" "$T/missing/model.csv" "$T/missing/model.csv.tmp"
rm -f "$T/missing/runs.csv"
expect 2 "" "the runs list missing" "$PMM" harmonics "$T/missing/campaign.ini"
says "the runs list missing" "runs.csv"
says "the runs list missing" "cannot open"
quiet "the runs list missing"
printf 'id,file,mode,h_T,speed\n' >"$T/missing/runs.csv"
expect 2 "" "a runs list without rows" "$PMM" harmonics "$T/missing/campaign.ini"
says "a runs list without rows" "no runs"

# ---- an output folder that cannot be written ----
: >"$T/afile"
expect 1 "" "fit -o into a non-folder" "$PMM" fit --all -o "$T/afile/model.csv" "$T/good/campaign.ini"
says "fit -o into a non-folder" "$T/afile/model.csv"
expect 1 "" "table -o into a missing folder" "$PMM" table --h-t 5 -o "$T/nowhere/model.csv" "$ESSO"
says "table -o into a missing folder" "$T/nowhere/model.csv"
says "table -o into a missing folder" "No such file or directory"
expect 1 "" "synth -o under a file" "$PMM" synth -q "$MODEL" "$PLAN" -o "$T/afile/campaign"
says "synth -o under a file" "cannot create the folder"
if [ "$(id -u)" -ne 0 ]; then  # root writes anywhere: the mode test needs a user
	mkdir "$T/ro" && chmod 555 "$T/ro"
	expect 1 "" "synth -o into a read-only folder" "$PMM" synth -q "$MODEL" "$PLAN" -o "$T/ro"
	says "synth -o into a read-only folder" "Permission denied"
	absent "synth -o into a read-only folder" "$T/ro/campaign.ini"
	chmod 755 "$T/ro"
fi

# ---- a write that fails half-way: a file-size limit (EFBIG, like ENOSPC) ----
# SIGXFSZ is ignored so that the write fails instead of killing pmm. The
# limit counts 512-byte blocks; stdout goes to /dev/null (no size limit) and
# stderr through a pipe (no limit either: its notes may pass 512 bytes).
limited() {
	blocks=$1
	shift
	{ (trap '' XFSZ; ulimit -f "$blocks"; exec "$@" 2>&1 >/dev/null); echo $? >"$T/rc"; } | cat >"$T/err"
	return "$(cat "$T/rc")"
}
limited 1 "$PMM" fit --all -o "$T/full-model.csv" "$T/good/campaign.ini"
got=$?
if [ $got -eq 1 ]; then ok; else fail "fit -o, file-size limit: exit $got, expected 1: $(cat "$T/err")"; fi
says "fit -o, file-size limit" "write failed"
absent "fit -o, file-size limit" "$T/full-model.csv" "$T/full-model.csv.tmp"
limited 2 "$PMM" table --h-t 5 -o "$T/full-table.csv" "$ESSO"
got=$?
if [ $got -eq 1 ]; then ok; else fail "table -o, file-size limit: exit $got, expected 1: $(cat "$T/err")"; fi
says "table -o, file-size limit" "write failed"
absent "table -o, file-size limit" "$T/full-table.csv" "$T/full-table.csv.tmp"
# synth over an existing campaign: the campaign is built beside it and
# swapped in only when whole, so the old one stays, file for file, and no
# temporary folder is left
copy regen
limited 8 "$PMM" synth -q "$MODEL" "$PLAN" -o "$T/regen"
got=$?
if [ $got -eq 1 ]; then ok; else fail "synth, file-size limit: exit $got, expected 1: $(cat "$T/err")"; fi
says "synth, file-size limit" "write failed"
if diff -r "$T/good" "$T/regen" >/dev/null; then ok; else fail "synth, file-size limit: the old campaign changed"; fi
if ls -a "$T" | grep -q '\.synth-'; then fail "synth, file-size limit: a temporary folder left"; else ok; fi
expect 0 "" "harmonics on the old campaign" "$PMM" harmonics "$T/regen/campaign.ini"

# ---- standard output on a full device ----
if [ -w /dev/full ]; then
	"$PMM" harmonics "$T/good/campaign.ini" >/dev/full 2>"$T/err"
	got=$?
	if [ $got -eq 1 ]; then ok; else fail "harmonics > /dev/full: exit $got, expected 1"; fi
	says "harmonics > /dev/full" "error writing to standard output"
	"$PMM" table "$ESSO" >/dev/full 2>"$T/err"
	got=$?
	if [ $got -eq 1 ]; then ok; else fail "table > /dev/full: exit $got, expected 1"; fi
	says "table > /dev/full" "error writing to standard output"
fi

e2e_end
