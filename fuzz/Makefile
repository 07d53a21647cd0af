# fuzz/Makefile: the libFuzzer harnesses of pmm's parsers, built with clang
# against the library sources (not the CMake build), each source compiled
# with AddressSanitizer, UBSan and the fuzzer's coverage instrumentation.
#
#   make -C fuzz            build every harness into $(OUT) (default ../build-fuzz)
#   make -C fuzz run        build, then run each harness (fuzz/run.sh)
#   make -C fuzz clean
#
# Needs the Debian packages clang and libclang-rt-14-dev (the libFuzzer
# runtime), both installed by scripts/deps.sh. The plotting sources are left
# out: no parser uses them, and PLplot's drivers slow every start-up. The
# series reader's block is 4 KiB here instead of 1 MiB (lib/series.c).
CC       ?= clang
ifeq ($(origin CC),default)
CC       := clang
endif
ROOT     := $(abspath $(dir $(lastword $(MAKEFILE_LIST)))/..)
OUT      ?= $(ROOT)/build-fuzz
SAN      := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
PKGS     := gsl inih plplot
CFLAGS   := -std=c11 -O1 -g -Wall -Wextra -Wno-unused-parameter -D_DEFAULT_SOURCE -DPMM_SERIES_BLOCK=4096 \
            -I$(ROOT)/include -I$(OUT)/include $(patsubst %/,-I%,$(wildcard $(ROOT)/lib/*/)) -I/usr/include/suitesparse \
            $(shell pkg-config --cflags $(PKGS))
LIBS     := $(shell pkg-config --libs $(PKGS)) -lcsv -lspqr -lcholmod -lsuitesparseconfig -lm

HARNESSES := series campaign runs model trials term plan
LIB_SRC   := $(filter-out $(ROOT)/lib/plot/%.c,$(wildcard $(ROOT)/lib/*/*.c))
LIB_OBJ   := $(patsubst $(ROOT)/lib/%.c,$(OUT)/lib/%.o,$(LIB_SRC))
VERSION   := $(shell sed -n '/^project/s/.* VERSION \([0-9.]*\).*/\1/p' $(ROOT)/CMakeLists.txt)

.PHONY: all run clean
all: $(patsubst %,$(OUT)/fuzz_%,$(HARNESSES))

run: all
	sh $(ROOT)/fuzz/run.sh

$(OUT)/include/pmm/version.h: $(ROOT)/include/pmm/version.h.in $(ROOT)/CMakeLists.txt
	@mkdir -p $(dir $@)
	v="$(VERSION)"; IFS=.; set -- $$v; \
	sed -e "s/@PROJECT_VERSION_MAJOR@/$$1/" -e "s/@PROJECT_VERSION_MINOR@/$$2/" \
	    -e "s/@PROJECT_VERSION_PATCH@/$$3/" -e "s/@PROJECT_VERSION@/$(VERSION)/" $< > $@

$(OUT)/lib/%.o: $(ROOT)/lib/%.c $(OUT)/include/pmm/version.h $(ROOT)/fuzz/Makefile \
		$(wildcard $(ROOT)/include/pmm/*.h $(ROOT)/lib/*/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(SAN) -fsanitize=fuzzer-no-link -c $< -o $@

$(OUT)/libpmm-fuzz.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

$(OUT)/fuzz_common.o: $(ROOT)/fuzz/fuzz_common.c $(ROOT)/fuzz/fuzz_common.h $(OUT)/include/pmm/version.h
	$(CC) $(CFLAGS) $(SAN) -c $< -o $@

$(OUT)/fuzz_%: $(ROOT)/fuzz/fuzz_%.c $(OUT)/fuzz_common.o $(OUT)/libpmm-fuzz.a $(wildcard $(ROOT)/fuzz/*.h)
	$(CC) $(CFLAGS) $(SAN) -fsanitize=fuzzer $< $(OUT)/fuzz_common.o $(OUT)/libpmm-fuzz.a $(LIBS) -o $@

clean:
	rm -rf $(OUT)
