#!/bin/sh
# End-to-end test of the eta rule (docs/selection.md, "eta-children of constant
# eta"): testdata/eta-alias/plan.ini sails static drift runs all at eta = 1 and
# static rudder runs at eta 0.5, 1, 1.5 on the Esso Osaka model at h/T 1.5
# (true Y'v -3273.7e-5, Y'v eta -294.1e-5). The drift rows cannot tell v from vn
# (nor vv from vvn in X), so every fit must keep the parent, Y'v (about
# Y'v + Y'v eta = -3568e-5), drop Y'v eta, and say so in every output that
# shows the model: the Table-2 report (text, Markdown, CSV), --all's stderr,
# Tables 3-5 (pmm fit --all and pmm table, text, Markdown, LaTeX) and the model
# file's note on the parent. Y'v must be the number of a fit whose candidates
# leave vn out by hand. The shipped campaign, whose drift runs are at three
# etas, keeps both terms and has no such note.
# Usage: sh e2e_eta_alias.sh PMM_BINARY SOURCE_DIR
. "$(dirname "$0")/e2e-lib.sh"
e2e_begin "$@"
has() { # has FILE TEXT WHAT: a fixed text in a file
	if grep -qF -- "$2" "$1"; then ok; else fail "$3: '$2' not in: $(cat "$1")"; fi
}
hasnt() {
	if grep -qF -- "$2" "$1"; then fail "$3: '$2' found in: $(cat "$1")"; else ok; fi
}

"$PMM" synth "$SRC/testdata/esso-osaka/models/esso-osaka-exchanged.csv" "$SRC/testdata/eta-alias/plan.ini" \
	-o "$T/c" -q || { echo "FAIL: synth" >&2; exit 1; }
C=$T/c/campaign.ini
NOTE="Y'v eta not determined: eta = 1 in the 10 runs that determine Y'v; Y'v includes it"

# the Table-2 report of Y in modes A and B: text, Markdown, CSV
"$PMM" fit "$C" -e Y -m AB >"$T/y.txt" 2>"$T/err" || fail "fit -e Y: $(cat "$T/err")"
has "$T/y.txt" "note: $NOTE" "text report"
has "$T/y.txt" "model 1: start: all 8 candidates; eta constant: v includes vn" "text report, the path"
"$PMM" fit "$C" -e Y -m AB -f markdown >"$T/y.md" 2>"$T/err" || fail "fit -f markdown: $(cat "$T/err")"
has "$T/y.md" "- note: \$Y'_{v\\eta}\$ not determined: \$\\eta\$ = 1 in the 10 runs that determine \$Y'_{v}\$; \$Y'_{v}\$ includes it" \
	"markdown report"
"$PMM" fit "$C" -e Y -m AB -f csv >"$T/y.csv" 2>"$T/err" || fail "fit -f csv: $(cat "$T/err")"
has "$T/y.csv" ",start: all 8 candidates; eta constant: v includes vn," "csv report, step_reason"
# no row of vn in any model, a row of v in the chosen one
awk -F, 'NR > 1 && $7 == "vn" { bad = 1 } NR > 1 && $6 == 1 && $7 == "v" { v = 1 }
	END { exit !(v && !bad) }' "$T/y.csv" && ok || fail "csv report: v chosen, no vn: $(cat "$T/y.csv")"

# --all: stderr notes, Tables 3-5, the model file
"$PMM" fit --all "$C" -o "$T/model.csv" >"$T/all.txt" 2>"$T/all.err" || fail "fit --all: $(cat "$T/all.err")"
has "$T/all.err" "pmm fit: h/T 1.5 Fn 0.0655, equation Y, static stage: $NOTE" "--all stderr, Y"
has "$T/all.err" "equation N, static stage: N'v eta not determined: eta = 1 in the 10 runs that determine N'v" \
	"--all stderr, N"
has "$T/all.err" "equation X, static stage: X'vv eta not determined" "--all stderr, X"
has "$T/all.txt" "note, h/T 1.5 Fn 0.0655: $NOTE" "--all, Table 4 footnote"
grep -q "^Y'v  " "$T/all.txt" && ok || fail "--all: no Y'v row in Table 4"
hasnt "$T/all.txt" "Y'v eta   " "--all: a Y'v eta row in Table 4"
grep -q '^Y,1.5,0.0655,ahead,v,.*,fitted,"includes vn: eta = 1 in the 10 runs that determine v"$' "$T/model.csv" && ok ||
	fail "model file: the note on Y'v: $(grep '^Y' "$T/model.csv")"
grep -q '^Y,1.5,0.0655,ahead,vn,' "$T/model.csv" && fail "model file: a Y'v eta row" || ok
# Y'v is Y'v + Y'v eta of the truth (eta = 1), within 1 %
awk -F, '$1 == "Y" && $5 == "v" { x = $6 / (-0.032737 - 0.002941); exit !(x > 0.99 && x < 1.01) }' "$T/model.csv" &&
	ok || fail "Y'v $(grep '^Y,.*,v,' "$T/model.csv")"
# the same number as a fit with vn left out of the candidates by hand
"$PMM" fit --all "$C" -o "$T/hand.csv" --y-terms "v. r. 0 n v r d dn v|v| r|r| d|d| ddd vvr vrr" \
	>/dev/null 2>"$T/err" || fail "fit --all --y-terms: $(cat "$T/err")"
a=$(awk -F, '$1 == "Y" && $5 == "v" { print $6, $7, $8 }' "$T/model.csv")
b=$(awk -F, '$1 == "Y" && $5 == "v" { print $6, $7, $8 }' "$T/hand.csv")
[ -n "$a" ] && [ "$a" = "$b" ] && ok || fail "Y'v '$a', by hand '$b'"

# pmm table reads the note back: text, Markdown, LaTeX; CSV stays one table
"$PMM" table "$T/model.csv" -e Y >"$T/t.txt" 2>"$T/err" || fail "table: $(cat "$T/err")"
has "$T/t.txt" "note, h/T 1.5 Fn 0.0655: $NOTE" "table, text"
"$PMM" table "$T/model.csv" -e N -f markdown >"$T/t.md" 2>"$T/err" || fail "table -f markdown: $(cat "$T/err")"
has "$T/t.md" "- h/T 1.5 Fn 0.0655: \$N'_{v\\eta}\$ not determined" "table, markdown"
"$PMM" table "$T/model.csv" -e X -f latex >"$T/t.tex" 2>"$T/err" || fail "table -f latex: $(cat "$T/err")"
hasnt "$T/t.tex" "not determined" "table, latex: X'vv was not selected, no footnote"
"$PMM" table "$T/model.csv" -e Y -f latex >"$T/t.tex" 2>"$T/err" || fail "table -f latex: $(cat "$T/err")"
has "$T/t.tex" "% h/T 1.5 Fn 0.0655: $NOTE" "table, latex"
"$PMM" table "$T/model.csv" -f csv >"$T/t.csv" 2>"$T/err" || fail "table -f csv: $(cat "$T/err")"
hasnt "$T/t.csv" "not determined" "table, csv"

# the shipped campaign: drift runs at three etas, both terms stay, no note
E=$SRC/testdata/esso-osaka/campaign/campaign.ini
"$PMM" fit "$E" -e Y -m AB --h-t 1.5 >"$T/e.txt" 2>"$T/err" || fail "fit shipped: $(cat "$T/err")"
hasnt "$T/e.txt" "not determined" "shipped campaign, Y"
hasnt "$T/e.txt" "eta constant" "shipped campaign, Y"
grep -q "^ *[0-9]*< .*-" "$T/e.txt" && ok || fail "shipped campaign: no chosen model"

e2e_end
