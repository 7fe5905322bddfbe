# Hyojo front door: `make demo` and `make test` are all a user types on a fresh Debian 12.
PYTHON := /usr/bin/python3
BLENDER ?= blender
BUILD := build
DEMO_DIR := out/demo
SHARED := $(abspath ../shared)

.PHONY: all deps build addon install-addon test test-cpp test-python test-blender demo bench clean

all: build

deps:
	@bin/install-deps

build: deps
	mkdir -p $(BUILD) && cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=$(PYTHON) \
	  > $(BUILD)/configure.log 2>&1 || { cat $(BUILD)/configure.log; exit 1; }
	cmake --build $(BUILD) -j2

# The add-on as an installable zip (Preferences > Add-ons > Install), native module inside.
addon: build
	bin/package-addon

# Install and enable that zip in this machine's Blender (user add-ons), for development.
install-addon: addon
	$(BLENDER) -b --factory-startup --python-exit-code 1 --python-expr "import bpy, glob; \
	  bpy.ops.preferences.addon_install(filepath=sorted(glob.glob('build/hyojo-*.zip'))[-1], overwrite=True); \
	  bpy.ops.preferences.addon_enable(module='hyojo'); bpy.ops.wm.save_userpref()"

# Every test; the output ends with pytest's summary line. A failure anywhere fails the run.
test: build
	$(MAKE) --no-print-directory test-blender test-cpp test-python

test-cpp:
	ctest --test-dir $(BUILD) --output-on-failure

test-python:
	$(PYTHON) -m pytest -q blender_tests

test-blender:
	$(BLENDER) -b --factory-startup --python-exit-code 1 --python blender_tests/run_in_blender.py -- -q blender_tests

# Until the sample-face generator lands, the demo uses a database made from ../shared's ICT corpus.
demo: build
	@test -f $(SHARED)/tools/make_face_db.py || { echo "demo: needs ../shared/tools/make_face_db.py"; exit 1; }
	mkdir -p $(DEMO_DIR)
	$(PYTHON) $(SHARED)/tools/make_face_db.py --out $(DEMO_DIR)/db --subjects 12 --seed 1
	bin/hyojo build-model --db $(DEMO_DIR)/db --out $(DEMO_DIR)/model.hyojo
	for e in a i u e o smile_closed smile_open; do \
	  bin/hyojo generate --model $(DEMO_DIR)/model.hyojo --face $(DEMO_DIR)/db/template.obj \
	    --expression $$e --out $(DEMO_DIR)/template_$$e.obj || exit 1; \
	done
	@echo "demo: model $(DEMO_DIR)/model.hyojo; expressions of the generic face in $(DEMO_DIR)/template_*.obj"

bench: build
	$(PYTHON) bench/bench_model.py --write-docs
	$(BLENDER) -b --factory-startup --python-exit-code 1 --python bench/bench_blender.py -- --write-docs

clean:
	rm -rf $(BUILD) addon/hyojo/_native*.so
