#!/bin/sh
# End-to-end test of what bad input from outside and faults around pmm do
# (issue 18, docs/robustness.md): for each case the exit status, the stderr
# message, an empty stdout, and that the outputs of an earlier good run are
# intact (byte for byte against a copy).
#  - a key or section given twice in a campaign or plan: both lines named
#  - pmm verify with an unknown measure: nothing on stdout
#  - /dev/zero, an endless line through a FIFO, a FIFO without a writer, a
#    folder as the campaign file: bounded, refused with the limit named
#  - a NUL byte or a control character in a path of the runs list
#  - pmm synth into an existing campaign: interrupted (SIGTERM at several
#    moments, SIGKILL), two at once, a file-size limit: the old campaign or
#    the new one, whole, and no temporary folder left
# Usage: sh e2e_hardening.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
MODEL=$SRC/testdata/table2/model-4.csv
PLAN=$SRC/testdata/table2/plan.ini

# same DIR_A DIR_B: the two folders hold the same files, byte for byte
same() {
	diff -r "$1" "$2" >/dev/null 2>&1
}


# ---- a good campaign and model: the outputs that must survive ----
"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/camp" 2>"$T/err" && ok || fail "synth: $(cat "$T/err")"
"$PMM" fit --all "$T/camp/campaign.ini" -o "$T/model.csv" >/dev/null 2>"$T/err" && ok || fail "fit: $(cat "$T/err")"
cp "$T/model.csv" "$T/model.ref"
cp -r "$T/camp" "$T/camp.ref"

# ---- duplicates: a second [ship] with another Lpp, a key twice ----
cp -r "$T/camp" "$T/dup"
printf '\n[ship]\nlpp = 16.25 m\n' >>"$T/dup/campaign.ini"
first=$(grep -n '^\[ship\]' "$T/dup/campaign.ini" | head -1 | cut -d: -f1)
second=$(grep -n '^\[ship\]' "$T/dup/campaign.ini" | tail -1 | cut -d: -f1)
refuses 2 "section [ship] is given twice, at lines $first and $second" "second [ship]" \
	"$PMM" fit --all "$T/dup/campaign.ini" -o "$T/model.csv"
cmp -s "$T/model.csv" "$T/model.ref" && ok || fail "second [ship]: the old model file changed"
sed 's/^lpp = \(.*\)$/lpp = \1\nlpp = 16.25 m/' "$T/camp/campaign.ini" >"$T/dup/campaign.ini"
line=$(grep -n '^lpp' "$T/dup/campaign.ini" | head -1 | cut -d: -f1)
refuses 2 "[ship] lpp is given twice, at lines $line and $((line + 1))" "lpp twice" \
	"$PMM" harmonics "$T/dup/campaign.ini"
sed 's/^seed = \(.*\)$/seed = \1\nseed = 2/' "$PLAN" >"$T/dup/plan.ini"
grep -q '^seed = 2$' "$T/dup/plan.ini" || printf '[plan]\nseed = 1\n' >>"$T/dup/plan.ini"
refuses 2 "is given twice, at lines" "plan key twice" "$PMM" synth "$MODEL" "$T/dup/plan.ini" -o "$T/camp"
same "$T/camp" "$T/camp.ref" && ok || fail "plan key twice: the old campaign changed"
no_temp "plan key twice"

# ---- verify: an unknown measure prints nothing on stdout ----
TRIALS=$SRC/testdata/esso-osaka/trials.csv
sed 's/tactical diameter/tactical diamter/' "$TRIALS" >"$T/trials.csv"
refuses 2 "no measure 'tactical diamter'" "verify, unknown measure" \
	"$PMM" verify "$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv" "$T/trials.csv"
grep -qF "'tactical diameter' (m)" "$T/err" && ok || fail "verify: the known measures are not listed: $(cat "$T/err")"

# ---- bounded reading ----
refuses 2 "/dev/zero: cannot read: is a device, not a file" "/dev/zero as the campaign" \
	"$PMM" harmonics /dev/zero
cp -r "$T/camp" "$T/zero"
sed 's|^\([^,]*\),runs/\([^,]*\),|\1,/dev/zero,|' "$T/camp/runs.csv" >"$T/zero/runs.csv"
refuses 2 "/dev/zero: cannot read: is a device" "/dev/zero as a log" \
	"$PMM" fit --all "$T/zero/campaign.ini" -o "$T/model.csv"
cmp -s "$T/model.csv" "$T/model.ref" && ok || fail "/dev/zero log: the old model file changed"
mkfifo "$T/endless.fifo"
(tr '\000' a </dev/zero >"$T/endless.fifo" 2>/dev/null &)
refuses 2 "line longer than 65536 bytes (the limit PMM_LINE_MAX)" "an endless line through a FIFO" \
	env PMM_LINE_MAX=65536 "$PMM" harmonics "$T/endless.fifo"
mkfifo "$T/silent.fifo"
refuses 2 "a FIFO with no writer for 0.3 s (PMM_FIFO_WAIT)" "a FIFO without a writer" \
	env PMM_FIFO_WAIT=0.3 "$PMM" harmonics "$T/silent.fifo"
refuses 2 "is a folder, not a file; give the campaign file inside it" "a folder as the campaign" \
	"$PMM" harmonics "$T/camp"
refuses 2 "the limit PMM_HEADER_MAX" "a campaign above PMM_HEADER_MAX" \
	env PMM_HEADER_MAX=100 "$PMM" harmonics "$T/camp/campaign.ini"
refuses 2 "PMM_LINE_MAX: expected a whole number of bytes" "a bad PMM_LINE_MAX" \
	env PMM_LINE_MAX=-3 "$PMM" harmonics "$T/camp/campaign.ini"

# ---- paths with NUL or control characters ----
cp -r "$T/camp" "$T/nul"
awk 'NR == 3 { sub(/runs\//, "runs/\001") } { print }' "$T/camp/runs.csv" >"$T/nul/runs.csv"
refuses 2 "control character (byte 0x01" "a control character in a path" \
	"$PMM" fit --all "$T/nul/campaign.ini" -o "$T/model.csv"
printf 'id,file,mode\nA1,runs/\000x.csv,A\n' >"$T/nul/runs.csv"
refuses 2 "a NUL byte at byte 9 of the line" "a NUL byte in a path" \
	"$PMM" fit --all "$T/nul/campaign.ini" -o "$T/model.csv"
cmp -s "$T/model.csv" "$T/model.ref" && ok || fail "NUL path: the old model file changed"

# ---- pmm synth: the old campaign whole, or the new one whole ----
"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/seed7" 2>/dev/null && ok || fail "synth --seed 7"
no_temp "plain synth"
echo "our notes" >"$T/camp/README.md"
cp "$T/camp/README.md" "$T/camp.ref/README.md"
cp "$T/camp/README.md" "$T/seed7/README.md"
"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp" 2>"$T/err" && ok || fail "synth over a campaign: $(cat "$T/err")"
same "$T/camp" "$T/seed7" && ok || fail "synth over a campaign: not the new campaign with the README kept"
"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/camp" 2>/dev/null
same "$T/camp" "$T/camp.ref" && ok || fail "synth back: not the first campaign"
mkdir "$T/camp/mine"
refuses 2 "is not a file: pmm synth replaces the campaign folder whole" "a folder of the user's in the target" \
	"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp"
rmdir "$T/camp/mine"
same "$T/camp" "$T/camp.ref" && ok || fail "refused target: the campaign changed"

# interrupted at several moments (SIGTERM: a background job ignores SIGINT):
# exit 143 (or 0 when it finished first)
for d in 0.005 0.02 0.04 0.06 0.09 0.15; do
	"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp" 2>"$T/err" &
	pid=$!
	sleep "$d"
	kill -TERM "$pid" 2>/dev/null
	wait "$pid"
	code=$?
	# finished first: the new campaign; interrupted: the old one
	case $code in 0) whole=seed7 ;; 143) whole=camp.ref ;; *) whole= ;; esac
	[ -n "$whole" ] && ok || fail "SIGTERM after $d s: exit $code ($(cat "$T/err"))"
	same "$T/camp" "$T/${whole:-camp.ref}" && ok || fail "SIGTERM after $d s, exit $code: not the campaign $whole"
	[ "$code" -eq 0 ] && "$PMM" synth -q "$MODEL" "$PLAN" -o "$T/camp" 2>/dev/null
	no_temp "SIGTERM after $d s"
done
# killed outright: the old campaign intact; the next synth removes the leftovers
for d in 0.02 0.05; do
	"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp" 2>/dev/null &
	pid=$!
	sleep "$d"
	kill -KILL "$pid" 2>/dev/null
	wait "$pid" 2>/dev/null
	same "$T/camp" "$T/camp.ref" || same "$T/camp" "$T/seed7" && ok || fail "SIGKILL after $d s: a damaged campaign"
	"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/camp" 2>/dev/null && ok || fail "synth after SIGKILL"
	same "$T/camp" "$T/camp.ref" && ok || fail "synth after SIGKILL: not the campaign"
	no_temp "synth after SIGKILL"
done
# two_at_once DIR WHAT: two synths (seeds 1 and 7) into DIR at once: both
# succeed, and DIR holds one of the two campaigns, whole
two_at_once() {
	"$PMM" synth -q "$MODEL" "$PLAN" -o "$1" 2>"$T/err1" &
	a=$!
	"$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$1" 2>"$T/err2" &
	b=$!
	wait "$a" && ok || fail "$2 A: $(cat "$T/err1")"
	wait "$b" && ok || fail "$2 B: $(cat "$T/err2")"
	same "$1" "$T/camp.ref" || same "$1" "$T/seed7" && ok || fail "$2 ($i): a mixed campaign"
	no_temp "$2"
}
# two at once into one folder
for i in 1 2 3; do
	two_at_once "$T/camp" "concurrent synths"
done
# ... and two at once into a folder that does not exist yet
rm "$T/camp.ref/README.md" "$T/seed7/README.md"
for i in 1 2; do
	rm -rf "$T/new"
	two_at_once "$T/new" "concurrent synths into a new folder"
done
cp "$T/camp/README.md" "$T/camp.ref/README.md"
"$PMM" synth -q "$MODEL" "$PLAN" -o "$T/camp" 2>/dev/null
# a file-size limit of 10 KiB, below a log (SIGXFSZ is ignored: a write error, exit 1)
(ulimit -f 20; "$PMM" synth -q --seed 7 "$MODEL" "$PLAN" -o "$T/camp") >"$T/out" 2>"$T/err"
code=$?
[ "$code" -eq 1 ] && ok || fail "ulimit -f: exit $code, expected 1 ($(cat "$T/err"))"
grep -q "write failed (File too large)" "$T/err" && ok || fail "ulimit -f: message: $(cat "$T/err")"
same "$T/camp" "$T/camp.ref" && ok || fail "ulimit -f: the old campaign changed"
no_temp "ulimit -f"
"$PMM" harmonics "$T/camp/campaign.ini" >/dev/null 2>"$T/err" && ok || fail "harmonics after all: $(cat "$T/err")"

e2e_end
