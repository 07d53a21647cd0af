#!/bin/sh
# cmake --install into a scratch prefix, then what a user of the installed
# pmm does: run pmm and read its man pages; build a small outside program
# (tests/outside/) against the installed libpmm once through pkg-config and
# once through find_package(pmm), and run it; check the shared library's
# versioned SONAME and its exported symbols (tests/symbols.sh), and that
# every command has a man page that names each long option of its --help.
# Run as: sh install.sh BUILD_DIR SOURCE_DIR CMAKE
. "$(dirname "$0")/e2e-lib.sh"
B=$1
SRC=$2
CMAKE=${3:-cmake}
e2e_tmp
P=$T/prefix
"$CMAKE" --install "$B" --prefix "$P" >"$T/install.log" 2>&1 || { cat "$T/install.log"; fail "cmake --install"; exit 1; }
LIBDIR=$(dirname "$(find "$P" -name 'libpmm.so' | head -n 1)")
[ -n "$LIBDIR" ] && [ -f "$LIBDIR/libpmm.a" ] && ok || fail "no libpmm.so and libpmm.a under $P"
for f in "$P/bin/pmm" "$P/include/pmm/pmm.h" "$P/include/pmm/version.h" "$LIBDIR/pkgconfig/pmm.pc" \
	"$LIBDIR/cmake/pmm/pmmConfig.cmake" "$P/share/man/man1/pmm.1" "$P/share/doc/pmm/outputs.md"; do
	[ -e "$f" ] && ok || fail "not installed: $f"
done
soname=$(readelf -d "$LIBDIR/libpmm.so" | sed -n 's/.*SONAME.*\[\(.*\)\]/\1/p')
[ "$soname" = "libpmm.so.0" ] && [ -e "$LIBDIR/$soname" ] && [ -L "$LIBDIR/libpmm.so" ] && ok || fail "SONAME '$soname'"
sh "$SRC/tests/symbols.sh" "$LIBDIR/$soname" "$SRC" "$P/include" && ok || fail "the installed library's symbols (tests/symbols.sh, above)"
"$P/bin/pmm" --version >/dev/null && ok || fail "installed pmm does not run"

# a library built with sanitizers (make test-sanitize, test-threads) needs
# them in the program too (their runtime must come first)
SAN=""
ldd "$LIBDIR/libpmm.so" | grep -q libasan && SAN="-fsanitize=address,undefined"
ldd "$LIBDIR/libpmm.so" | grep -q libtsan && SAN="-fsanitize=thread"

# pkg-config (relocatable .pc: the scratch prefix is found from the file)
export PKG_CONFIG_PATH="$LIBDIR/pkgconfig"
[ "$(pkg-config --modversion pmm)" = "$("$P/bin/pmm" --version | awk '{print $NF}')" ] && ok || fail "pkg-config version"
cc -std=c11 -Wall -Wextra -Werror $SAN "$SRC/tests/outside/main.c" -o "$T/outside-pc" $(pkg-config --cflags --libs pmm) -lm \
	2>"$T/cc.log" && ok || { cat "$T/cc.log"; fail "build against pkg-config"; }
LD_LIBRARY_PATH=$LIBDIR "$T/outside-pc" >"$T/pc.out" && grep -q "intercept 1 slope 2" "$T/pc.out" &&
	echo "ok: pkg-config build: $(cat "$T/pc.out")" && ok || fail "outside program (pkg-config): $(cat "$T/pc.out")"
ldd "$T/outside-pc" | grep -q "$LIBDIR/libpmm.so.0" 2>/dev/null || LD_LIBRARY_PATH=$LIBDIR ldd "$T/outside-pc" |
	grep -q "libpmm.so.0 => $LIBDIR" && ok || fail "outside program is not linked to the installed libpmm.so.0"

# find_package(pmm)
"$CMAKE" -S "$SRC/tests/outside" -B "$T/ob" -DCMAKE_PREFIX_PATH="$P" -DCMAKE_BUILD_TYPE=Release \
	-DCMAKE_C_FLAGS="$SAN" -DCMAKE_EXE_LINKER_FLAGS="$SAN" >"$T/cfg.log" 2>&1 &&
	"$CMAKE" --build "$T/ob" >>"$T/cfg.log" 2>&1 && ok || { tail -n 30 "$T/cfg.log"; fail "build with find_package(pmm)"; }
"$T/ob/outside" >"$T/fp.out" && grep -q "intercept 1 slope 2" "$T/fp.out" &&
	echo "ok: find_package build: $(cat "$T/fp.out")" && ok || fail "outside program (find_package): $(cat "$T/fp.out")"

# man pages: one per command, made from its --help (every long option there)
for cmd in $("$P/bin/pmm" --help | awk '/^Commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }'); do
	man=$P/share/man/man1/pmm-$cmd.1
	[ -s "$man" ] && ok || { fail "no man page for pmm $cmd"; continue; }
	text=$(sed 's/\\-/-/g; s/\\f[BRI]//g' "$man")
	for o in $("$P/bin/pmm" "$cmd" --help | grep -o -- '--[a-z][a-z-]*' | sort -u); do
		printf '%s\n' "$text" | grep -q -- "$o" && ok || fail "man page of pmm $cmd lacks $o"
	done
done
[ "$fails" -eq 0 ] && echo "ok: installed into a scratch prefix, used through pkg-config and find_package"
e2e_end
