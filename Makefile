# Hyojo front door: `make demo` and `make test` are all a user types on a fresh Debian 12.
PYTHON := /usr/bin/python3
BLENDER ?= blender
BUILD := build
DEMO_DIR := out/demo
SHARED := $(abspath ../shared)

.PHONY: all deps build addon install-addon test test-cpp test-pytest test-blender demo evaluate bench bench-scan-model bench-registration-accuracy bench-reading bench-align bench-point-clouds bench-scan-memory clean
.PHONY: bench-auto-landmarks
.PHONY: bench-scale
.PHONY: fuzz test-sanitize test-tsan

all: build

deps:
	@bin/install-deps
	@bin/install-gltf-validator

build: deps
	mkdir -p $(BUILD) && cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=$(PYTHON) \
	  > $(BUILD)/configure.log 2>&1 || { cat $(BUILD)/configure.log; exit 1; }
	cmake --build $(BUILD) -j2

# The add-on's packages (docs/addon.md): build/hyojo-VERSION.zip (Blender 3.4-4.1) and the 4.2+
# extension build/hyojo-VERSION-linux_x64.zip, with a native module that needs only glibc: linked
# statically (OpenMesh's core and libsvm from Debian's source) beside the development one, then ELF-checked.
addon: build
	bin/build-static-libraries $(BUILD)/portable/static
	cmake -S . -B $(BUILD) -DHYOJO_PORTABLE_STATIC_DIR=$(abspath $(BUILD))/portable/static \
	  > $(BUILD)/configure.log 2>&1 || { cat $(BUILD)/configure.log; exit 1; }
	cmake --build $(BUILD) --target hyojo_native_portable -j2
	bin/package-addon

# Install and enable that zip in this machine's Blender (user add-ons), for development.
install-addon: addon
	$(BLENDER) -b --factory-startup --python-exit-code 1 --python-expr "import bpy, glob; \
	  bpy.ops.preferences.addon_install(filepath=sorted(glob.glob('build/hyojo-*.zip'))[-1], overwrite=True); \
	  bpy.ops.preferences.addon_enable(module='hyojo'); bpy.ops.wm.save_userpref()"

# Every test; the output ends with pytest's summary line. A failure anywhere fails the run.
test: build addon
	$(MAKE) --no-print-directory test-blender test-cpp test-pytest

test-cpp:
	ctest --test-dir $(BUILD) --output-on-failure

test-pytest:
	$(PYTHON) -m pytest -q blender_tests

test-blender:
	$(BLENDER) -b --factory-startup --python-exit-code 1 -P blender_tests/run_in_blender.py -- -q blender_tests

# The built-in sample database -> model -> a face not in it says the paper's ten words and smiles.
demo: build
	mkdir -p out
	bin/hyojo sample-db --out out/demo/db --subjects 8 --new-faces 1
	bin/hyojo build-model --db out/demo/db --out out/demo/model.hyojo
	bin/hyojo animate --model out/demo/model.hyojo --face out/demo/db/new_faces/s008.obj \
	  --script docs/examples/paper_words.txt --voice espeak --resolution 640x480 --samples 2 --captions \
	  --out out/demo.blend --contact-sheet out/demo_contact_sheet.png --render out/demo.mp4
	@echo "demo: wrote out/demo.mp4, out/demo_contact_sheet.png and out/demo.blend"

# The committed evaluation (docs/evaluation.md): 40 ICT-derived subjects, seed 0, all methods, with
# the reading measured on JSUT; ALIGNMENT=FILE.json adds the alignment benchmark's results.
evaluate: build
	@test -f $(SHARED)/tools/make_face_db.py || { echo "evaluate: needs ../shared/tools/make_face_db.py"; exit 1; }
	$(PYTHON) $(SHARED)/tools/make_face_db.py --out out/eval/db --subjects 40 --seed 0
	bin/hyojo evaluate --db out/eval/db --out-dir out/eval $(if $(ALIGNMENT),--alignment $(ALIGNMENT))
	mkdir -p docs/images/evaluation && cp out/eval/*.png docs/images/evaluation/
	@echo "evaluate: out/eval/summary.md; plots copied to docs/images/evaluation/"

bench: build
	$(PYTHON) bench/bench_model.py --write-docs
	$(BLENDER) -b --factory-startup --python-exit-code 1 -P bench/bench_blender.py -- --write-docs
	$(PYTHON) bench/bench_registration.py --write-docs

# End to end from 320 raw scans (about 12 minutes on 2 cores), kept out of `make bench`.
bench-scan-model: build
	$(PYTHON) bench/bench_scan_model.py --write-docs

# Reading as said on the 4000 JSUT basic5000 sentences of the test data (about a minute);
# the tests score the first 100.
# READING_HELDOUT=FILE scores held-out sentences too (bench/make_heldout_reading_corpus.py writes them)
bench-reading: deps
	$(PYTHON) bench/bench_reading.py --write-docs $(if $(READING_HELDOUT),--heldout $(READING_HELDOUT))

# Registration against the ground truth and the models it gives (12 subjects, about 45 minutes),
# then how much a shape prior has to span (6 neutrals, 4 minutes).
# Lip sync to a recording on test signals whose truth is known, and its speed per minute of
# audio (1, 2 and 5 minutes; about 2 minutes in all).
bench-align: build
	$(PYTHON) bench/bench_align.py --write-docs

# Point clouds against the same scans as meshes (2 subjects, about 3 minutes on 2 cores).
bench-point-clouds: build
	$(PYTHON) bench/bench_point_clouds.py --write-docs

# Peak memory of registering one scan at ~75k, ~290k and ~1.15M points, each in a fresh process.
bench-scan-memory: build
	$(PYTHON) bench/bench_scan_memory.py --write-docs

# Mesh databases of 10, 40, 100 and 400 subjects to a model: time and peak memory (a few minutes,
# most of it writing the 3,200-mesh sample database to a temporary folder); kept out of `make bench`.
bench-scale: build
	$(PYTHON) bench/bench_scale.py --write-docs

bench-registration-accuracy: build
	$(PYTHON) bench/bench_registration_accuracy.py --write-docs
	$(PYTHON) bench/bench_prior_span.py --write-docs

# Automatic landmarks on 40 heads in random poses and sizes (half from ../shared's corpus when it
# exists), some decimated and subdivided, and the keys they give (about 15 minutes on 2 cores).
bench-auto-landmarks: build
	cd bench && $(PYTHON) bench_auto_landmarks.py --write-docs

# ---- hardening: fuzzing and sanitizer builds (docs/bad-input.md) ----
# libFuzzer (clang, ASan+UBSan) on the model, mesh and landmark readers, FUZZ_SECONDS each.
FUZZ_SECONDS ?= 60
# The harnesses link the core itself (HYOJO_FUZZ, a Debug build at -O1: Eigen's asserts on); a
# build-fuzz configured from fuzz/ alone, as it once was, is configured anew (its corpus is kept).
fuzz: deps
	mkdir -p build-fuzz
	grep -qs '^CMAKE_HOME_DIRECTORY:INTERNAL=$(CURDIR)$$' build-fuzz/CMakeCache.txt || rm -rf build-fuzz/CMakeCache.txt build-fuzz/CMakeFiles
	cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" -DCMAKE_CXX_COMPILER=clang++ \
	  -DHYOJO_FUZZ=ON -DHYOJO_BUILD_PYTHON=OFF -DBUILD_TESTING=OFF \
	  > build-fuzz/configure.log 2>&1 || { cat build-fuzz/configure.log; exit 1; }
	cmake --build build-fuzz -j2
	fuzz/run $(FUZZ_SECONDS) build-fuzz

# The core, the module and the C++ tests built with ASan+UBSan and Eigen's asserts (Debug), then
# ctest and the pytest tree against that module (in build-sanitize/tree, a copy of the sources).
test-sanitize: deps
	bin/test-sanitize

# The core's C++ tests of registration and face fit (OpenMP) under clang's ThreadSanitizer.
test-tsan: deps
	bin/test-tsan

clean:
	rm -rf $(BUILD) build-fuzz build-sanitize build-tsan addon/hyojo/_native*.so
