# amaius: `make demo` and `make test` set everything up on a fresh Debian 12 machine.
BUILD      ?= build
JOBS       ?= 2
FUZZ_SECONDS_SHORT ?= 10
FUZZ_SECONDS_LONG  ?= 300

CMAKE_FLAGS = -G Ninja -DCMAKE_BUILD_TYPE=Release

.PHONY: all deps models build demo test test-live sanitize fuzz bench lint install clean

all: build

deps:
	scripts/install-deps

models:
	scripts/fetch-models

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

build: deps $(BUILD)/build.ninja
	ninja -C $(BUILD) -j$(JOBS)

# The main job on the built-in input: a live survey of a simulated flight streamed by the Tello
# emulator over loopback, its exports, and their evaluation against the flight's ground truth.
demo: build models
	scripts/demo $(BUILD) out/demo

test: build models
	cd $(BUILD) && ctest -j$(JOBS) --output-on-failure
	scripts/run-fuzzers $(FUZZ_SECONDS_SHORT)

# Each drone's emulator streaming the lab's and the corridor's minute-long flights to a live
# survey, scored against the mapping's SLAM + YOLO bounds (`make test` runs both drones' lab;
# the corridor's are skipped there, its four objects leaving no room for a miss).
test-live: build models
	cd $(BUILD) && AMAIUS_LIVE_ACCURACY=1 ctest -R AMinuteOfThe --output-on-failure

# Unit tests under AddressSanitizer and UndefinedBehaviorSanitizer.
sanitize: deps
	cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMAIUS_SANITIZE=ON
	ninja -C build-asan -j$(JOBS)
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 ctest -j$(JOBS) -L unit --output-on-failure

fuzz: build
	scripts/run-fuzzers $(FUZZ_SECONDS_LONG)

bench: build models
	$(BUILD)/bench/detector_bench
	$(BUILD)/bench/decoder_bench
	$(BUILD)/bench/render_bench
	$(BUILD)/bench/sim_detection_rates
	$(BUILD)/bench/link_bench
	$(BUILD)/bench/slam_bench
	$(BUILD)/bench/slam_accuracy_bench
	$(BUILD)/bench/mapping_bench
	$(BUILD)/bench/mapping_accuracy_bench
	$(BUILD)/bench/survey_bench

# The binaries, the amaiusd service unit, /etc/amaius/amaius.yaml and the docs (as root).
install: build models
	cmake --install $(BUILD)

# clang-tidy with the project's .clang-tidy over every source file of ours.
lint: build
	git ls-files '*.cc' | xargs -P$(JOBS) -n4 clang-tidy -p $(BUILD) --quiet

clean:
	rm -rf $(BUILD) build-asan build-fuzz
