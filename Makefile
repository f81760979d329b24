# think2sing — the two commands a user needs are `make demo` and `make test`.
# Everything else here is a building block of those two.

BUILD    ?= build
JOBS     ?= $(shell nproc)
BIN      := $(BUILD)/bin/think2sing
DEMO_OUT ?= demo-out
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: setup configure build binary test demo model voice-model results clean fuzz test-sanitize

setup:
	bash scripts/setup.sh

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: setup configure
	cmake --build $(BUILD) -j $(JOBS)
	bash scripts/setup.sh --check-blas $(BIN)

# Only the binary: what `make demo` needs (the test programs are built by `make test`).
binary: setup configure
	cmake --build $(BUILD) -j $(JOBS) --target think2sing
	bash scripts/setup.sh --check-blas $(BIN)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# Runs the furthest stage of the pipeline that exists on the bundled song.
demo: binary
	bash scripts/demo.sh $(BIN) $(DEMO_OUT)

# Retrains the embedded default model (models/think2sing-small.*) from scratch; see docs/MODEL.md.
model: binary
	bash scripts/make-model.sh $(BIN) $(BUILD)/model-work

# Retrains the shipped singing-voice detector (models/think2sing-voice.npz); see docs/VOICE.md.
voice-model: binary
	bash scripts/make-voice-model.sh $(BIN) $(BUILD)/model-work

# libFuzzer targets (clang) for every parser of user input, tests/fuzz/; each runs FUZZ_SECONDS on its
# seed corpus after replaying tests/fuzz/regressions/. See docs/RELIABILITY.md.
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 30
FUZZ_TARGETS ?= lrc srt npy npz analysis-json llm checkpoint avatar
fuzz: setup
	cmake -S tests/fuzz -B $(FUZZ_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
	cmake --build $(FUZZ_BUILD) -j $(JOBS)
	bash scripts/fuzz.sh $(FUZZ_BUILD) $(FUZZ_SECONDS) $(FUZZ_TARGETS)

# ASan + UBSan build of the torch-free stages' unit tests (tests/sanitize/), run by ctest.
SANITIZE_BUILD ?= build-sanitize
test-sanitize: build
	cmake -S tests/sanitize -B $(SANITIZE_BUILD) -DCMAKE_BUILD_TYPE= -DT2S_BINARY=$(abspath $(BIN))
	cmake --build $(SANITIZE_BUILD) -j $(JOBS)
	cd $(SANITIZE_BUILD) && ctest --output-on-failure -j $(JOBS) $(CTEST_ARGS)

# Regenerates docs/RESULTS.md: the paper's tables for the default model on its held-out split.
results: binary
	bash scripts/make-results.sh $(BIN) $(BUILD)/model-work docs/RESULTS.md

clean:
	rm -rf $(BUILD)
