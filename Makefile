# The two commands a new user needs (see README.md):
#   make demo   install what is missing, build, run pmm on the shipped Esso Osaka campaign
#   make test   install what is missing, build, run the whole test suite (ctest)
#   make install PREFIX=/usr/local   pmm, libpmm, headers, pkg-config, man pages
# Others: make build, make test-sanitize (the suite under ASan+UBSan), make test-threads
#         (the suite under ThreadSanitizer), make bench, make bench-compare, make clean.
# Hardening: make fuzz (each parser's libFuzzer harness for FUZZ_TIME s, fuzz/run.sh),
#            make valgrind (the kept fuzz inputs and the end-to-end tests under valgrind).
BUILD    ?= build
ASANBUILD ?= build-sanitize
TSANBUILD ?= build-tsan
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CMAKEFLAGS ?=

PREFIX   ?= /usr/local

.PHONY: all deps build demo test test-sanitize test-threads bench bench-compare clean fuzz valgrind install

all: build

deps:
	@sh scripts/deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPMM_WERROR=ON $(CMAKEFLAGS)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

demo: build
	sh scripts/demo.sh $(BUILD)/pmm

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-sanitize: deps
	cmake -S . -B $(ASANBUILD) -DCMAKE_BUILD_TYPE=Debug -DPMM_WERROR=ON -DPMM_SANITIZE=ON $(CMAKEFLAGS)
	cmake --build $(ASANBUILD) -j $(JOBS)
	cd $(ASANBUILD) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
		ctest --output-on-failure -j $(JOBS)

# a race is an error: halt_on_error makes the racing process exit 66
test-threads: deps
	cmake -S . -B $(TSANBUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPMM_WERROR=ON -DPMM_SANITIZE_THREAD=ON $(CMAKEFLAGS)
	cmake --build $(TSANBUILD) -j $(JOBS)
	cd $(TSANBUILD) && TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 ctest --output-on-failure -j $(JOBS)

bench: build
	sh scripts/bench.sh $(BUILD)

# pmm, libpmm (static and shared), headers, pkg-config and CMake package
# files, man pages and docs under PREFIX (docs/outputs.md, "Install")
install: build
	cmake --install $(BUILD) --prefix $(PREFIX)

# pmm's regression figures beside R, leaps, statsmodels and numpy where they
# are installed (optional peers; docs/robustness.md)
bench-compare: build
	sh scripts/bench-compare.sh $(BUILD)

fuzz: deps
	sh fuzz/run.sh

# The wrapper makes any memory error or definite leak exit 99, which every
# end-to-end test reports as a wrong exit code; -q keeps stderr to pmm's own
# messages, which the tests check.
# fuzz/valgrind.supp holds the leaks of third-party start-up code (Qt under
# PLplot's qt driver). e2e_demo is skipped: it runs the whole demo, whose commands
# the other end-to-end tests already run, and valgrind's slowdown (10-50x) would make
# it the longest step of CI. The tests run JOBS at a time (scripts/valgrind-e2e.sh).
VALGRIND ?= valgrind -q --error-exitcode=99 --leak-check=full --show-leak-kinds=definite,indirect \
	--errors-for-leak-kinds=definite,indirect --suppressions=$(CURDIR)/fuzz/valgrind.supp
VALGRIND_SKIP ?= e2e_demo
valgrind: build
	RUNNER="$(VALGRIND)" sh tests/regress_inputs.sh $(BUILD)
	VALGRIND="$(VALGRIND)" SKIP="$(VALGRIND_SKIP)" JOBS=$(JOBS) sh scripts/valgrind-e2e.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASANBUILD) $(TSANBUILD)
