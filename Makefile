# Anthesis: the whole set-up is `make run` and `make test` on a fresh Debian 12 machine.
BUILD ?= build
ASAN_BUILD ?= build-asan
TSAN_BUILD ?= build-tsan
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build run test test-quick test-release test-asan test-tsan bench fuzz format clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# Starts the app on the default petal (needs a display; see README for Xvfb).
run: deps build
	$(BUILD)/anthesis

# The whole suite, then again under AddressSanitizer + UndefinedBehaviorSanitizer, then the
# app core's threads (the simulation worker, the editor, crash recovery) under
# ThreadSanitizer.
test: deps
	$(MAKE) test-release
	$(MAKE) test-asan
	$(MAKE) test-tsan

test-release: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The edit-compile-test loop: the Release build, then the cases labelled quick (every case
# but the [slow] ones and the app's window tests; a few minutes). docs/RELIABILITY.md lists
# which case runs where.
test-quick: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) -L quick

$(ASAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANTHESIS_SANITIZE=ON $(CMAKE_FLAGS)

test-asan: $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(JOBS) --target anthesis-tests anthesis-render anthesis \
		anthesis-fuzz-regress anthesis-app-tests
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS)

$(TSAN_BUILD)/CMakeCache.txt:
	cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DANTHESIS_TSAN=ON $(CMAKE_FLAGS)

# Only the app core's tests: the rest of the suite runs on one thread.
test-tsan: $(TSAN_BUILD)/CMakeCache.txt
	cmake --build $(TSAN_BUILD) -j $(JOBS) --target anthesis-app-tests
	TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
	ctest --test-dir $(TSAN_BUILD) --output-on-failure -j $(JOBS) -R '^app-core:' --no-tests=error

bench: deps build
	$(BUILD)/anthesis-bench $(BENCH_ARGS)

# libFuzzer on the preset, scene and --set readers (clang, into build-fuzz; not part of
# `make test`): FUZZ_SECONDS per target; a crashing input lands in tests/fuzz/crashes/.
FUZZ_SECONDS ?= 60
fuzz: deps
	FUZZ_SECONDS=$(FUZZ_SECONDS) JOBS=$(JOBS) scripts/fuzz.sh build-fuzz

format:
	clang-format -i $$(find include src tests bench -name '*.cpp' -o -name '*.hpp' -o -name '*.inc')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
