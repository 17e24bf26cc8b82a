# Thin wrapper: every target installs what is missing, configures and builds under build/.
JOBS ?= $(shell nproc)
BUILD ?= build
ASAN_BUILD ?= build-asan
SCENARIO ?= configs/scenarios/paper_table1.yaml
OUT ?= out

.PHONY: all deps build run test test-asan fuzz bench format tidy clean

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

format:
	clang-format -i $$(git ls-files '*.h' '*.cc')

tidy: build
	clang-tidy -p $(BUILD) --quiet $$(git ls-files 'src/*.cc' 'apps/*.cc')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)
