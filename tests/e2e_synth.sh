#!/bin/sh
# End-to-end test of `pmm synth`: regenerates the shipped simulated Esso Osaka
# campaign (testdata/esso-osaka/campaign) into a temporary folder and fails
# if any file differs from the shipped one, byte for byte (so the shipped
# files can never drift from the code); checks that pmm harmonics reads it,
# that the options act, and that bad input exits 2 with a message.
# Usage: sh e2e_synth.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
MODEL=$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv
PLAN=$SRC/testdata/esso-osaka/plan.ini
SHIPPED=$SRC/testdata/esso-osaka/campaign

# --help: to stdout, exit 0, and it names every option the docs describe
expect 0 "" "--help" "$PMM" synth --help
for opt in --output --seed --noise --depth --quiet --help; do
	grep -q -- "$opt" "$T/out" && ok || fail "--help does not mention $opt"
done

# the shipped campaign, regenerated exactly as its README says
expect 0 "" "regenerate" "$PMM" synth "$MODEL" "$PLAN" -o "$T/campaign"
grep -q "246 runs of 6 condition" "$T/err" && ok || fail "summary (on stderr): $(cat "$T/err")"
[ -s "$T/out" ] && fail "synth wrote to stdout: $(head -3 "$T/out")" || ok
if ! diff -r -x README.md "$SHIPPED" "$T/campaign" >"$T/diff"; then
	fail "the shipped campaign differs from a fresh one (regenerate it, see its README):"
	head -20 "$T/diff" >&2
else
	ok
fi

# pmm harmonics reads it unchanged; no run is flagged, the surge runs
# included: their X' first harmonic is judged on the standard error of its
# estimate (issue 13), which the per-sample noise of the log does not decide
expect 0 "" "harmonics" "$PMM" harmonics "$T/campaign/campaign.ini"
flagged=$(grep -v '^#' "$T/out" | grep -v '^run,' | grep -cv ',ok$')
[ "$flagged" -eq 0 ] && ok || fail "harmonics: $flagged flagged runs"
surge_ok=$(grep -v '^#' "$T/out" | grep '^h[0-9.]*-F' | grep -c ',ok$')
[ "$surge_ok" -eq 6 ] && ok || fail "harmonics: $surge_ok of the 6 surge runs ok"
expect 0 "" "harmonics --linear" "$PMM" harmonics --linear "$T/campaign/campaign.ini"

# options: another seed changes the logs, not the campaign; --noise 0 and
# --depth select; -q is quiet
expect 0 "" "--seed" "$PMM" synth -q --seed 7 --depth 1.5 "$MODEL" "$PLAN" -o "$T/seed7"
[ -s "$T/out" ] || [ -s "$T/err" ] && fail "-q printed: $(cat "$T/out" "$T/err")" || ok
cmp -s "$T/seed7/runs/h1.5-C01.csv" "$T/campaign/runs/h1.5-C01.csv" && fail "--seed did not change the noise" || ok
[ -e "$T/seed7/runs/h11.9-A01.csv" ] && fail "--depth 1.5 wrote deep-water runs" || ok
expect 0 "" "--noise 0" "$PMM" synth --noise 0 -d 11.9 "$MODEL" "$PLAN" -o "$T/clean"
grep -q "Noise sd per sample (SI: m/s, m, rad, rps, N, N m): none" "$T/clean/campaign.ini" && ok ||
	fail "--noise 0 left noise in the campaign's statement"

# bad input: exit 2 with a message naming the problem
sed 's/^drift = -20:4:20 deg$/drfit = -20:4:20 deg/' "$PLAN" >"$T/badkey.ini"
expect 2 "" "bad plan key" "$PMM" synth "$MODEL" "$T/badkey.ini" -o "$T/x"
grep -q "unknown key 'drfit'" "$T/err" && ok || fail "bad key message: $(cat "$T/err")"
sed 's/^\[mode F\]$/[mode Q]/' "$PLAN" >"$T/badmode.ini"
expect 2 "" "unknown mode" "$PMM" synth "$MODEL" "$T/badmode.ini" -o "$T/x"
grep -q "unknown mode" "$T/err" && ok || fail "unknown mode message: $(cat "$T/err")"
expect 2 "" "missing condition" "$PMM" synth --depth 2.0 "$MODEL" "$PLAN" -o "$T/x"
grep -q "no ahead condition at h/T 2" "$T/err" && ok || fail "missing condition message: $(cat "$T/err")"
# propeller astern on a model without an astern condition (the Table-2 model)
expect 2 "" "astern runs, no astern block" "$PMM" synth --depth 1.5 "$SRC/testdata/table2/model-4.csv" "$PLAN" -o "$T/x"
grep -q "run h1.5-A34 has eta < 0 (propeller astern), but the model has no astern condition at h/T 1.5" "$T/err" && ok ||
	fail "astern message: $(cat "$T/err")"
[ -e "$T/x/campaign.ini" ] && fail "astern runs without a block: a campaign was written" || ok
expect 2 "" "no -o" "$PMM" synth "$MODEL" "$PLAN"
expect 2 "" "bad --noise" "$PMM" synth --noise -1 "$MODEL" "$PLAN" -o "$T/x"
expect 2 "" "bad --seed" "$PMM" synth --seed x "$MODEL" "$PLAN" -o "$T/x"
expect 2 "" "missing plan" "$PMM" synth "$MODEL" "$T/no-such-plan.ini" -o "$T/x"
expect 2 "" "one file" "$PMM" synth "$MODEL" -o "$T/x"

e2e_end
