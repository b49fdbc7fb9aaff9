# prtlab — the two commands of the README (`make demo`, `make test`) and the rest.
# The README's two commands set everything up themselves: `make demo` and `make test` (and
# `make setup`) install the missing Debian packages (tools/bootstrap.sh, through sudo apt-get;
# test and setup also the dev tools) and the .venv. Every other target only checks them
# (--no-install: a missing package stops with its name and how to install it), then builds
# incrementally with CMake + Ninja into build/. `make build` builds the binaries (prtlab, and prtlab-ref where reference/
# exists), not the test executables: `make test` builds those (target prtlab_tests;
# `ctest --test-dir build` builds them too before it runs them).
.PHONY: all setup check-setup build build-asan build-tests demo test test-cpp test-asan \
        test-python assignments check-assignments grade report demos envmaps models fuzz clean \
        help gradescope-check release-check format lint \
        class-bench bench-scale

JOBS   ?= $(shell nproc)
PYTHON := .venv/bin/python
PREF   := $(if $(wildcard build/bin/prtlab-ref),build/bin/prtlab-ref,build/bin/prtlab)

all: build

help:
	@echo "make demo        set up, build, precompute + render the default scene into out/ (SCENE=name: any shipped scene)"
	@echo "                 and compare it with the reference (compare.html); LESSON=student: assignments/"
	@echo "make test        set up, build, run every C++ (ctest, also under ASan/UBSan) and Python test"
	@echo "make grade       self-check: the public rubric on your working tree (PART=light: one part)"
	@echo "make assignments regenerate assignments/ from reference/ (instructors)"
	@echo "make report      error-vs-time report; make demos: lecture figures; make envmaps / models: real HDRs / scans"
	@echo "make gradescope-check  the Gradescope zip end to end in a clean Debian 12 root (root, 30-60 min)"
	@echo "make release-check  a student release built and run end to end: its make demo and make test (~40 min)"
	@echo "make fuzz        thousands of malformed inputs against the ASan build (SEED=n, PER_CLASS=n)"
	@echo "make setup       install the missing Debian packages (sudo apt-get) and .venv (make demo and make test do it too)"
	@echo "make format      clang-format the C++ of framework/ and reference/, regenerate assignments/"
	@echo "make lint        clang-tidy (.clang-tidy) on the C++, ruff and mypy on autograder/"
	@echo "make bench-scale cost against size: 10k/100k/1M vertices -> out/bench_scale.json (~7 min idle, 2 cores)"
	@echo "make class-bench 50 synthetic submissions graded with --parallel P (P=2) (~1 h)"

setup:
	@tools/bootstrap.sh --dev

check-setup:
	@tools/bootstrap.sh --no-install

build/build.ninja: | check-setup
	@cmake --preset default

build: check-setup build/build.ninja
	@cmake --build build -j$(JOBS)

build-asan/build.ninja: | check-setup
	@cmake --preset asan

build-asan: check-setup build-asan/build.ninja
	@cmake --build build-asan -j$(JOBS)

demo:
	@tools/bootstrap.sh
	@$(MAKE) --no-print-directory build
	@LESSON=$(LESSON) tools/demo.sh $(SCENE)

build-tests: build build-asan
	@cmake --build build --target prtlab_tests -j$(JOBS)
	@cmake --build build-asan --target prtlab_tests -j$(JOBS)

test:
	@tools/bootstrap.sh --dev
	@$(MAKE) --no-print-directory build-tests
	@$(MAKE) --no-print-directory test-cpp test-asan test-python

test-cpp:
	@ctest --test-dir build --output-on-failure -j$(JOBS)

test-asan:
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --test-dir build-asan --output-on-failure -j$(JOBS)

# PRTLAB_ASAN_BUILD: the fuzz corpus (tools/fuzz/tests) runs against the ASan build, and fails
# rather than skips when it is missing.
test-python:
	@PRTLAB_BUILD=$(CURDIR)/build PRTLAB_ASAN_BUILD=$(CURDIR)/build-asan $(PYTHON) -m pytest -q

# The student release end to end (autograder/tests/test_release.py's opt-in tests): a release of
# HEAD, its selfcheck from the shipped data, then its own `make demo` and `make test` in a clean
# environment, as a student would run them. ~40 min on 2 cores; not part of make test.
release-check: build
	@PRTLAB_RELEASE_E2E=1 PRTLAB_BUILD=$(CURDIR)/build $(PYTHON) -m pytest -q --timeout=7200 \
	  autograder/tests/test_release.py -k "builds_and_selfchecks or make_demo_and_make_test"

# The fuzz soak (tools/fuzz/run_fuzz.py): PER_CLASS random cases of each input class (7
# classes) plus the named reproducers, against the ASan + UBSan build. For humans: ~15 min.
SEED      ?= 1
PER_CLASS ?= 500
fuzz: build-asan
	@$(PYTHON) tools/fuzz/run_fuzz.py --binary $(firstword $(wildcard build-asan/bin/prtlab-ref) build-asan/bin/prtlab) \
	  --seed $(SEED) --per-class $(PER_CLASS) --jobs $(JOBS)

assignments: check-setup
	@$(PYTHON) tools/make_assignments.py

check-assignments: check-setup
	@$(PYTHON) tools/make_assignments.py --check

# PART=light (or PART=light,shadowed): grade only those parts (prtgrade selfcheck --part).
grade: build
	@$(PYTHON) -m prtgrade selfcheck $(if $(PART),--part $(PART))

report: build envmaps models
	@$(PREF) report --out report

demos: build
	@$(PREF) demo all --out out/demos

gradescope-check: check-setup
	@$(PYTHON) tools/gradescope_check.py

# Opt-in benchmarks (not make test): docs/report.md "Cost against size", docs/instructor-guide.md
# "Sizing a grading machine". bench-scale takes ~7 min on an idle 2-core machine (an hour and more
# under load), class-bench ~1 h.
bench-scale: build
	@mkdir -p out
	@$(PREF) bench scale --json > out/bench_scale.json && echo "out/bench_scale.json"

class-bench: build
	@$(PYTHON) tools/class_bench.py --parallel $(or $(P),2) --out out/class-bench

envmaps: check-setup
	@tools/fetch_blender_envmaps.sh

models: check-setup
	@tools/fetch_models.sh

format: check-setup
	@tools/format.sh

lint: check-setup
	@tools/lint.sh

clean:
	rm -rf build build-asan out
