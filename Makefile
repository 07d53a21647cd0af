# The two commands a new user needs (see README.md):
#   make demo   install what is missing, build, run pmm on the shipped Esso Osaka campaign
#   make test   install what is missing, build, run the whole test suite (ctest)
# Others: make build, make test-sanitize (the suite under ASan+UBSan), make bench, make clean.
BUILD    ?= build
ASANBUILD ?= build-sanitize
JOBS     ?= $(shell nproc 2>/dev/null || echo 2)
CMAKEFLAGS ?=

.PHONY: all deps build demo test test-sanitize bench clean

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

bench: build
	sh scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD) $(ASANBUILD)
