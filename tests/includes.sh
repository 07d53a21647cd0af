#!/bin/sh
# tests/includes.sh ROOT: every lib/<module>/*.c and *.h includes only the
# public headers (<pmm/X.h>) and private headers ("X.h", found in some
# lib/<module>/) of its own module and of the modules it may use, as
# tests/includes.map lists them (the directions of docs/architecture.md;
# "may use" is transitive: a module may use what the modules it uses may).
# Fails listing file:line, the header, its module and the rule broken.
# With --deps: prints the module -> module edges the includes make.
set -eu
deps=0
[ "${1:-}" = --deps ] && { deps=1; shift; }
root=${1:-.}
map=$root/tests/includes.map
[ -f "$map" ] || { echo "includes.sh: no $map" >&2; exit 2; }
ls -d "$root"/lib/*/ >/dev/null 2>&1 || { echo "includes.sh: no module folders in $root/lib" >&2; exit 2; }
awk -v root="$root" -v deps=$deps '
FNR == NR {
	sub(/#.*/, "")
	if ($1 == "header" && NF == 3) { owner["pmm/" $2] = $3; next }
	if ($1 == "module" && NF >= 2) {
		m = $2; sub(/:$/, "", m); known[m] = 1
		for (i = 3; i <= NF; i++) use[m, $i] = 1
		next
	}
	if (NF) { printf "includes.map:%d: cannot read \"%s\"\n", FNR, $0; bad = 1 }
	next
}
FILENAME == "-" { priv[$2] = $1; next }   # private header -> module (from the file list)
{
	f = FILENAME; m = f; sub(".*/lib/", "", m); sub("/.*", "", m)
	if (!(m in known)) { if (!(m in said)) printf "%s: module %s is not in includes.map\n", f, m; said[m] = 1; bad = 1; nextfile }
	if (match($0, /^[ \t]*#[ \t]*include[ \t]*[<"][^>"]+[>"]/)) {
		h = substr($0, RSTART, RLENGTH); q = h; sub(/^[^<"]*[<"]/, "", h); sub(/[>"]$/, "", h)
		sys = (q ~ /</)
		if (sys && h !~ /^pmm\//) next        # the C library, GSL, libcsv...
		if (sys) { if (!(h in owner)) { printf "%s:%d: <%s> is in no module of includes.map\n", f, FNR, h; bad = 1; next }; hm = owner[h] }
		else { if (!(h in priv)) { printf "%s:%d: \"%s\" is no private header of lib/\n", f, FNR, h; bad = 1; next }; hm = priv[h] }
		if (hm == m) next
		edge[m, hm] = 1
		if (!reach(m, hm)) { printf "%s:%d: %s includes %s (module %s), which it may not use (includes.map)\n", f, FNR, m, h, hm; bad = 1 }
	}
}
function reach(a, b,   k, s, i, n, stack, seen, x, y) {
	n = 1; stack[1] = a; seen[a] = 1
	while (n) {
		x = stack[n--]
		for (y in known) if (((x, y) in use) && !(y in seen)) { if (y == b) return 1; seen[y] = 1; stack[++n] = y }
	}
	return 0
}
END {
	if (deps) for (k in edge) { split(k, p, SUBSEP); print p[1], "->", p[2] }
	exit bad
}' "$map" - $(ls "$root"/lib/*/*.c "$root"/lib/*/*.h) <<LIST
$(for h in "$root"/lib/*/*.h; do m=${h#"$root"/lib/}; echo "${m%%/*} ${h##*/}"; done)
LIST
st=$?
[ $st -eq 0 ] && [ $deps -eq 0 ] && echo "includes.sh: every include of lib/ follows includes.map"
exit $st
