# Thin wrapper: every target installs what is missing, configures and builds under build/.
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build-asan
SCENARIO ?= configs/scenarios/paper_table1.yaml
OUT ?= out

.PHONY: all deps build run test test-asan fuzz bench results results-quick golden golden-update check-doc-links format tidy clean

all: build

deps:
	@./scripts/install-deps.sh

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

run: build
	./$(BUILD)/swarmplan map $(SCENARIO) --out $(OUT)/map
	./$(BUILD)/swarmplan sim $(SCENARIO) --mode cdd --delay-ms 50 --out $(OUT)/sim
	./$(BUILD)/swarmplan view $(OUT)/sim

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

$(ASAN_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=Debug -DSWARMPLAN_SANITIZE=ON -DSWARMPLAN_BENCH=OFF \
	  -DCMAKE_CXX_FLAGS="-O1"

test-asan: deps $(ASAN_BUILD)/CMakeCache.txt
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	cd $(ASAN_BUILD) && SWARMPLAN_TEST_SCALE=small LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp ctest --output-on-failure -j $(JOBS)

# libFuzzer targets (fuzz/, clang + ASan + UBSan) in their own build directory, each run for
# FUZZ_SECONDS on its seed corpus (scripts/run-fuzz.sh).
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 40
$(FUZZ_BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS=-O1 -DCMAKE_C_FLAGS=-O1 -DCMAKE_C_COMPILER=clang \
	  -DCMAKE_CXX_COMPILER=clang++ -DSWARMPLAN_FUZZ=ON -DSWARMPLAN_BENCH=OFF

fuzz: deps $(FUZZ_BUILD)/CMakeCache.txt
	cmake --build $(FUZZ_BUILD) --target fuzz_targets -j $(JOBS)
	./scripts/run-fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS)

bench: build
	./$(BUILD)/swarmplan_bench --benchmark_min_time=0.2

# docs/results.md from the committed benchmark directories results/*/ (scripts/results.sh: each
# table stamped with the commit its runs recorded and the command that flies it again).
results: build
	./scripts/results.sh --out docs/results.md

# The quick suite flown now (24 runs, measured compute; a fresh directory, so no run is reused)
# and its table in the same format: $(BUILD)/results-quick.md. CI can run it (docs/benchmarks.md).
QUICK_JOBS ?= 2
results-quick: build
	rm -rf $(BUILD)/results-quick
	./$(BUILD)/swarmplan bench configs/bench/quick.yaml --out $(BUILD)/results-quick --jobs $(QUICK_JOBS)
	./scripts/results.sh --title "Quick suite" --out $(BUILD)/results-quick.md $(BUILD)/results-quick

# The golden set: seed-pinned regression flights (configs/bench/golden.yaml) flown afresh and
# compared with configs/bench/golden.csv; golden-update rewrites it on purpose (review the diff).
golden: build
	./scripts/golden.sh check

golden-update: build
	./scripts/golden.sh update

# Every relative link in README.md and docs/**/*.md resolves to a file.
check-doc-links:
	./scripts/check-doc-links.sh

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

tidy: build
	clang-tidy -p $(BUILD) --quiet $$(git ls-files 'src/*.cc' 'apps/*.cc')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
