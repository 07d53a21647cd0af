#!/bin/sh
# The shared libpmm exports only its API: every dynamic symbol it defines
# must be declared in a public header (include/pmm/*.h, and the generated
# version.h) as a function, `name(`; internal code (lib/*_private.h and the
# other private headers mark it hidden, or it is static) must not leak.
# Run as: sh symbols.sh LIBPMM_SO SOURCE_DIR [GENERATED_INCLUDE_DIR]
set -u
LIB=$1
SRC=$2
GEN=${3:-}
[ -f "$LIB" ] || { echo "FAIL: no shared library $LIB"; exit 1; }
syms=$(nm -D --defined-only "$LIB" | awk 'NF == 3 { print $3 }' | sort -u)
[ -n "$syms" ] || { echo "FAIL: $LIB exports nothing"; exit 1; }
decl=$(cat "$SRC"/include/pmm/*.h ${GEN:+"$GEN"/pmm/version.h} | sed 's|/\*.*\*/||g' | tr -s ' \t' ' ' |
	grep -o '[A-Za-z_][A-Za-z_0-9]* *(' | tr -d ' (' | LC_ALL=C sort -u)
fail=0
n=$(printf '%s\n' "$syms" | wc -l)
D=$(mktemp "${TMPDIR:-/tmp}/pmm_decl.XXXXXX")
trap 'rm -f "$D"' EXIT
printf '%s\n' "$decl" >"$D"
undeclared=$(printf '%s\n' "$syms" | LC_ALL=C sort -u | LC_ALL=C comm -23 - "$D")
for s in $undeclared; do
	echo "FAIL: $LIB exports '$s', which no header in include/pmm/ declares"
	fail=1
done
# and the API is there: a few functions every user needs
for s in pmm_version pmm_error_string pmm_regress_dense pmm_campaign_read pmm_number_text pmm_design_add_runs; do
	printf '%s\n' "$syms" | grep -qx "$s" || { echo "FAIL: $LIB does not export $s"; fail=1; }
done
[ $fail -eq 0 ] && echo "ok: $n symbols exported, each declared in include/pmm/"
exit $fail
