# SPDX-License-Identifier: BSD-2-Clause
# Copyright (c) 2026 The dltcal authors
#
# dltcal: a hand-written Makefile. Every output goes under $(BUILD).
#
#   make            both libraries (libdltcal: the core; libdltcal_workflow:
#                   files, models, AprilTags), static and shared, their .pc
#                   files, the dltcal command and dltcal-render, and the
#                   Python module when python3-dev and python3-numpy are there
#   make python     the Python module dltcal (in $(BUILD)/python)
#   make check      the test suite (demo, check, firmware and bench install
#                   the Debian packages they miss first: tools/deps.sh GOAL;
#                   DLTCAL_NO_DEPS=1: not)
#   make check SANITIZE=1   the same under ASan + UBSan, in build/asan
#   make check SANITIZE=thread   under ThreadSanitizer, in build/tsan
#   make bench      the benchmark (and the firmware sizes)
#   make coverage   line and branch coverage of src/ by the suites (gcovr)
#   make firmware   the core for cortex-m7, cortex-m4, riscv64; budgets checked
#   make demo       the rendered-rig demo; make fuzz: every reader fuzzed
#   make install    PREFIX (default /usr/local), LIBDIR and DESTDIR honoured;
#                   also the CMake package files in $(LIBDIR)/cmake/dltcal
#                   and the Python module under PYTHONDIR
#   make clean
#
# CPPFLAGS, CFLAGS and LDFLAGS reach every compile and every link.

PREFIX  ?= /usr/local
DESTDIR ?=
LIBDIR  ?= $(PREFIX)/lib
INCDIR  ?= $(PREFIX)/include
MANDIR  ?= $(PREFIX)/share/man
DOCDIR  ?= $(PREFIX)/share/doc/dltcal
CC      ?= cc
CPPFLAGS ?=
CFLAGS  ?= -O2 -g
LDFLAGS ?=
PYTHON  ?= /usr/bin/python3
# Where make install puts the Python module: Debian's python3 looks in
# /usr/lib/python3/dist-packages and /usr/local/lib/python3.X/dist-packages.
ifeq ($(PREFIX),/usr)
PYTHONDIR ?= /usr/lib/python3/dist-packages
else
PYTHONDIR ?= $(PREFIX)/lib/python3.11/dist-packages
endif

# 1: the homogeneous solve calls LAPACK's dgesvd; 0: the built-in solver.
WITH_LAPACK ?= 1
LAPACK_LIBS ?= -llapack

# SANITIZE=1: ASan + UBSan; SANITIZE=thread: ThreadSanitizer (the
# passes over the points built for the baseline ISA only: TSan does not
# run the ifunc resolvers of the AVX clones).
SANITIZE ?= 0
ifeq ($(SANITIZE),1)
BUILD   ?= build/asan
SAN_FLAGS = -fsanitize=address,undefined \
            -fsanitize=float-divide-by-zero,float-cast-overflow \
            -fno-sanitize-recover=all -fno-omit-frame-pointer
else ifeq ($(SANITIZE),thread)
BUILD   ?= build/tsan
SAN_FLAGS = -fsanitize=thread -DDLTCAL_NO_CLONES -fno-omit-frame-pointer
else
BUILD   ?= build
SAN_FLAGS =
endif

VERSION := $(shell sed -n 's/^\#define DLTCAL_VERSION_STRING "\(.*\)"/\1/p' include/dltcal.h)
MAJOR   := $(firstword $(subst ., ,$(VERSION)))

WARN     = -std=c99 -Wall -Wextra -pedantic -Wvla
DEPFLAGS = -MMD -MP
ifeq ($(WITH_LAPACK),1)
CORE_LIBS = $(LAPACK_LIBS)
else
CORE_LIBS =
endif
WF_LIBS  = -lmrcal -lapriltag -lapriltag-utils -lyaml -lm -lpthread
CHECK_LIBS := $(shell pkg-config --libs check 2>/dev/null || echo -lcheck)

.PHONY: all deps check check-run bench coverage install clean lint-man demo FORCE \
        firmware firmware-build firmware-sizes fuzz fuzz-replay mutants mutants-fast \
        python abi-check

# ---------------------------------------------------------------------------
# The libraries. src/core/ is libdltcal (C99, no heap, no stdio: it builds
# for firmware); src/workflow/ is libdltcal_workflow, on top of it.

# The names and argument orders of 0.2.0 that 0.3.0 changed (compat.c of
# each library) are linked into the shared libraries only: they keep the
# programs linked against 0.2.0 running (the SONAME's promise), and a
# program built now uses the new names, statically or not.
CORE_SRC = $(filter-out src/core/freestanding.c src/core/compat.c,$(wildcard src/core/*.c))
WF_SRC   = $(filter-out src/workflow/compat/%,$(wildcard src/workflow/*/*.c))
CORE_OBJ = $(CORE_SRC:%.c=$(BUILD)/obj/%.o)
WF_OBJ   = $(WF_SRC:%.c=$(BUILD)/obj/%.o)
CORE_COMPAT = $(BUILD)/obj/src/core/compat.o
WF_COMPAT   = $(patsubst %.c,$(BUILD)/obj/%.o,$(wildcard src/workflow/compat/*.c))
LIB_CFLAGS = $(WARN) -Iinclude -DDLTCAL_BUILD -DDLTCAL_WITH_LAPACK=$(WITH_LAPACK) \
             -fvisibility=hidden -fPIC $(SAN_FLAGS)

LIB_A  = $(BUILD)/libdltcal.a
LIB_SO = $(BUILD)/libdltcal.so.$(VERSION)
WF_A   = $(BUILD)/libdltcal_workflow.a
WF_SO  = $(BUILD)/libdltcal_workflow.so.$(VERSION)
DLTCAL = $(BUILD)/dltcal

all: $(LIB_A) $(LIB_SO) $(BUILD)/dltcal.pc $(WF_A) $(WF_SO) $(DLTCAL) \
     $(BUILD)/dltcal_workflow.pc $(BUILD)/dltcal-render $(BUILD)/env.sh \
     $(BUILD)/dltcal-uninstalled.pc $(BUILD)/dltcal_workflow-uninstalled.pc

# tools/deps.sh GOAL installs what a goal needs (demo, check, firmware,
# bench: make deps-GOAL). DLTCAL_NO_DEPS=1 (make or environment): it is not
# run, for the Debian package build (no root, no network; its Build-Depends
# bring them) and for a machine set up by hand.
DLTCAL_NO_DEPS ?= 0
deps: deps-check
ifneq ($(DLTCAL_NO_DEPS),1)
deps-%:
	@tools/deps.sh $*
else
deps-%:
	@:
endif

# One compile rule for every host object; each group sets OBJ_CFLAGS.
$(BUILD)/obj/%.o: %.c Makefile
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(OBJ_CFLAGS) $(CFLAGS) $(DEPFLAGS) -c $< -o $@

# The workflow's files name each other's headers by sub-layer ("io/io.h").
WF_CFLAGS = $(LIB_CFLAGS) -Isrc/workflow
$(CORE_OBJ) $(CORE_COMPAT): OBJ_CFLAGS = $(LIB_CFLAGS)
$(WF_OBJ) $(WF_COMPAT): OBJ_CFLAGS = $(WF_CFLAGS)
# mrcal-image.h needs C11 (anonymous unions), so this one file is not C99.
$(BUILD)/obj/src/workflow/image/detect.o: OBJ_CFLAGS = \
    $(subst -std=c99,-std=gnu11,$(subst -pedantic,,$(WF_CFLAGS)))

$(LIB_A): $(CORE_OBJ)
	rm -f $@
	ar rcs $@ $^

$(LIB_SO): $(CORE_OBJ) $(CORE_COMPAT) src/core/libdltcal.map
	$(CC) -shared -Wl,-soname,libdltcal.so.$(MAJOR) \
	    -Wl,--version-script,src/core/libdltcal.map $(SAN_FLAGS) $(CFLAGS) $(LDFLAGS) \
	    -o $@ $(CORE_OBJ) $(CORE_COMPAT) $(CORE_LIBS) -lm
	ln -sf libdltcal.so.$(VERSION) $(BUILD)/libdltcal.so.$(MAJOR)
	ln -sf libdltcal.so.$(MAJOR) $(BUILD)/libdltcal.so

$(WF_A): $(WF_OBJ)
	rm -f $@
	ar rcs $@ $^

$(WF_SO): $(WF_OBJ) $(WF_COMPAT) $(LIB_SO) src/core/libdltcal.map
	$(CC) -shared -Wl,-soname,libdltcal_workflow.so.$(MAJOR) \
	    -Wl,--version-script,src/core/libdltcal.map $(SAN_FLAGS) $(CFLAGS) $(LDFLAGS) \
	    -o $@ $(WF_OBJ) $(WF_COMPAT) -L$(BUILD) -ldltcal $(WF_LIBS)
	ln -sf libdltcal_workflow.so.$(VERSION) $(BUILD)/libdltcal_workflow.so.$(MAJOR)
	ln -sf libdltcal_workflow.so.$(MAJOR) $(BUILD)/libdltcal_workflow.so

# The .pc files record PREFIX: they are made again whenever PREFIX changes.
# So do the CMake package files (cmake/*.cmake.in), which find the headers
# from their own place: INCDIR relative to LIBDIR, the libraries' link
# dependencies as CMake lists, the pointer size of CC's target.
PC_SED = sed -e 's|@PREFIX@|$(PREFIX)|; s|@LIBDIR@|$(LIBDIR)|; s|@INCDIR@|$(INCDIR)|' \
             -e 's|@VERSION@|$(VERSION)|; s|@LIBS_PRIVATE@|$(CORE_LIBS) -lm|' \
             -e 's|@MAJOR@|$(MAJOR)|; s|@VERSION_MAJOR@|$(MAJOR)|' \
             -e 's|@VERSION_MINOR@|$(word 2,$(subst ., ,$(VERSION)))|' \
             -e 's|@INCDIR_FROM_LIBDIR@|$(shell realpath -m --relative-to=$(LIBDIR) $(INCDIR))|' \
             -e 's|@CMAKE_CORE_LIBS@|"$(subst $(space),;,$(strip $(CORE_LIBS) -lm))"|' \
             -e 's|@CMAKE_WF_LIBS@|"$(subst $(space),;,$(strip $(WF_LIBS)))"|' \
             -e 's|@SIZEOF_VOID_P@|$(shell echo __SIZEOF_POINTER__ | $(CC) -E -P - | tail -n 1)|'
space := $(subst ,, )
CMAKE_FILES = $(BUILD)/cmake/dltcalConfig.cmake $(BUILD)/cmake/dltcalConfigVersion.cmake
$(BUILD)/%.pc: %.pc.in FORCE
	@mkdir -p $(@D)
	@$(PC_SED) $< > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
# The build tree used where it is (. build/env.sh): pkg-config prefers
# NAME-uninstalled.pc on PKG_CONFIG_PATH, which names the source tree's
# headers and the build's libraries, with an rpath to them.
$(BUILD)/%-uninstalled.pc: override PREFIX = $(CURDIR)
$(BUILD)/%-uninstalled.pc: override LIBDIR = $(abspath $(BUILD))
$(BUILD)/%-uninstalled.pc: override INCDIR = $(CURDIR)/include
$(BUILD)/%-uninstalled.pc: %.pc.in FORCE
	@mkdir -p $(@D)
	@$(PC_SED) $< | sed 's|^Libs: -L$${libdir}|& -Wl,-rpath,$${libdir}|' > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
# env.sh: sourced, it puts dltcal first on PATH, LD_LIBRARY_PATH,
# PYTHONPATH, MANPATH and PKG_CONFIG_PATH: the build tree's
# ($(BUILD)/env.sh) or an installed tree's ($(PREFIX)/share/dltcal/env.sh).
ENV_SED = sed -e 's|@BINDIR@|$(1)|; s|@LIBDIR@|$(2)|; s|@PYTHONDIR@|$(3)|' \
              -e 's|@MANDIR@|$(4)|; s|@PCDIR@|$(5)|; s|@WHERE@|$(6)|; s|@SELF@|$(7)|'
$(BUILD)/env.sh: env.sh.in Makefile
	@mkdir -p $(@D)
	@$(call ENV_SED,$(abspath $(BUILD)),$(abspath $(BUILD)),$(abspath $(BUILD))/python,$(CURDIR)/man,$(abspath $(BUILD)),from its build tree $(CURDIR),$(abspath $(BUILD))/env.sh) $< > $@
$(BUILD)/installed-env.sh: env.sh.in FORCE
	@$(call ENV_SED,$(PREFIX)/bin,$(LIBDIR),$(PYTHONDIR),$(MANDIR),$(LIBDIR)/pkgconfig,installed in $(PREFIX),$(PREFIX)/share/dltcal/env.sh) $< > $@
$(BUILD)/cmake/%.cmake: cmake/%.cmake.in FORCE
	@mkdir -p $(@D)
	@$(PC_SED) $< > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi

# ---------------------------------------------------------------------------
# The programs: a folder each under tools/.

TOOL_CFLAGS = $(WARN) -Iinclude $(SAN_FLAGS)
LINK = $(CC) $(SAN_FLAGS) $(CFLAGS) $(LDFLAGS)

CLI_OBJ    = $(patsubst %.c,$(BUILD)/obj/%.o,$(wildcard tools/dltcal/*.c))
RENDER_OBJ = $(BUILD)/obj/tools/render/render_core.o $(BUILD)/obj/tools/render/scene.o
$(CLI_OBJ) $(RENDER_OBJ) $(BUILD)/obj/tools/render/render.o \
    $(BUILD)/obj/tools/render/demo.o: OBJ_CFLAGS = $(TOOL_CFLAGS)
# The scene and the noise draw from the core's generator (src/core/random.h).
$(RENDER_OBJ): OBJ_CFLAGS = $(TOOL_CFLAGS) -Isrc/core

$(DLTCAL): $(CLI_OBJ) $(WF_A) $(LIB_A)
	$(LINK) $(CLI_OBJ) -o $@ $(WF_A) $(LIB_A) $(WF_LIBS) $(CORE_LIBS) -lpthread

# The renderer and the demo share the drawing and the scene.
$(BUILD)/dltcal-render: $(BUILD)/obj/tools/render/render.o $(RENDER_OBJ) $(WF_A) $(LIB_A)
	$(LINK) $(filter %.o,$^) -o $@ $(WF_A) $(LIB_A) $(WF_LIBS) $(CORE_LIBS)

$(BUILD)/dltcal-demo: $(BUILD)/obj/tools/render/demo.o $(RENDER_OBJ) $(WF_A) $(LIB_A)
	$(LINK) $(filter %.o,$^) -o $@ $(WF_A) $(LIB_A) $(WF_LIBS) $(CORE_LIBS)

# ---------------------------------------------------------------------------
# The Python module dltcal (python/): a CPython extension on numpy's C API,
# linked against the shared libraries, and its pure-Python part. make
# builds it when $(PYTHON) has its headers and numpy (python3-dev,
# python3-numpy), and not under the sanitizers (python3 itself is not
# instrumented); make python insists. It is put together in
# $(BUILD)/python, which is what the tests put on PYTHONPATH.

PY_CFG := $(shell $(PYTHON) -c 'import sysconfig, numpy; \
    print(sysconfig.get_paths()["include"], numpy.get_include(), \
          sysconfig.get_config_var("EXT_SUFFIX"))' 2>/dev/null)
PY_INCS = -I$(word 1,$(PY_CFG)) -I$(word 2,$(PY_CFG))
PY_MOD  = $(BUILD)/python/dltcal/_dltcal$(word 3,$(PY_CFG))
PY_PURE = $(patsubst python/%,$(BUILD)/python/%,$(wildcard python/dltcal/*.py))
PY_OBJ  = $(patsubst %.c,$(BUILD)/obj/%.o,$(wildcard python/*.c))
ifeq ($(SANITIZE)$(words $(PY_CFG))$(if $(wildcard $(word 1,$(PY_CFG))/Python.h),y,n),03y)
PY_ALL  = python
endif
# (here, not on the first all line: prerequisites are expanded as read)
all: $(PY_ALL)

python: $(PY_MOD) $(PY_PURE)
$(PY_OBJ): OBJ_CFLAGS = $(WARN) -Wno-pedantic -Iinclude $(PY_INCS) -fPIC
# In the build tree the module finds the libraries two folders up (an
# rpath: PYTHONPATH=$(BUILD)/python is enough); the copy make install puts
# in place has none (Debian refuses one) and finds them where ld.so looks.
$(PY_MOD): $(PY_OBJ) $(LIB_SO) $(WF_SO)
	@mkdir -p $(@D)
	$(CC) -shared $(CFLAGS) $(LDFLAGS) -o $@ $(PY_OBJ) -L$(BUILD) -ldltcal_workflow -ldltcal \
	    -Wl,-rpath,'$$ORIGIN/../..'
PY_MOD_DIST = $(BUILD)/obj/python/$(notdir $(PY_MOD))
$(PY_MOD_DIST): $(PY_OBJ) $(LIB_SO) $(WF_SO)
	$(CC) -shared $(CFLAGS) $(LDFLAGS) -o $@ $(PY_OBJ) -L$(BUILD) -ldltcal_workflow -ldltcal
$(BUILD)/python/dltcal/%.py: python/dltcal/%.py
	@mkdir -p $(@D)
	cp $< $@

# ---------------------------------------------------------------------------
# Tests (check). The tests mirror the sources: the suite of src/core/F.c is
# tests/core/check_F.c, of src/workflow/L/F.c tests/workflow/L/check_F.c,
# of the dltcal command's subcommands tests/dltcal/ (tests/README.md has
# the whole rule). Each check_*.c is one suite, built into the same place
# under $(BUILD)/tests; all link the static libraries, so that they can
# reach the internal solver too.

DATA ?= ../shared/data
TEST_CFLAGS = $(WARN) -Iinclude -Isrc/core -Isrc/workflow -Itests/lib -Itools/render \
              -DDLTCAL_WITH_LAPACK=$(WITH_LAPACK) $(SAN_FLAGS) \
              -DDLTCAL_DATA='"$(DATA)"' -DDLTCAL_TESTDATA='"tests/data"' \
              -DDLTCAL_BIN='"$(DLTCAL)"'
TEST_LIBS = $(WF_A) $(LIB_A) $(WF_LIBS) $(LAPACK_LIBS) $(CHECK_LIBS) -lm -lpthread
TEST_SRC  = $(wildcard tests/*/check_*.c tests/*/*/check_*.c)
TESTS     = $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))
TEST_UTIL = $(BUILD)/obj/tests/lib/testutil.o
$(TEST_UTIL) $(TESTS:$(BUILD)/tests/%=$(BUILD)/obj/tests/%.o): OBJ_CFLAGS = $(TEST_CFLAGS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(TEST_UTIL) $(WF_A) $(LIB_A)
	@mkdir -p $(@D)
	$(LINK) $< $(TEST_UTIL) -o $@ $(TEST_LIBS)

# check_summary runs dltcal (the pattern rule links only the first prerequisite).
$(BUILD)/tests/dltcal/check_summary: $(DLTCAL)

# The end-to-end suite draws its images with the renderer and runs dltcal.
$(BUILD)/tests/dltcal/check_endtoend: $(BUILD)/obj/tests/dltcal/check_endtoend.o $(RENDER_OBJ) \
        $(TEST_UTIL) $(WF_A) $(LIB_A) $(DLTCAL)
	@mkdir -p $(@D)
	$(LINK) $(filter %.o,$^) -o $@ $(TEST_LIBS)

# make check runs the suites twice: with LAPACK, and with the built-in
# solver that firmware uses (in $(BUILD)/nolapack). Every suite appends
# "run N skip M NAME" to CHECK_COUNTS (the C suites through tu_run and
# tu_need, the scripts through tests/lib/run_counted.sh), and check ends with
# their sum. DLTCAL_REQUIRE_DATA=1 in the environment makes a missing data
# directory (DATA) or tool a failure instead of a SKIP.
# Under the sanitizers the second pass runs only the C suites of the core
# (CHECK_SUITES=core: tests/core/), the built-in solver's callers, and no
# script (CHECK_SCRIPTS=0): the unsanitized make check runs every suite
# and script on both solvers, and the sanitized first pass every one on
# LAPACK. The checks of the tree itself (layout, deps.sh, the mutants'
# patterns, the ABI) run once, in the unsanitized LAPACK pass; the
# documentation's examples in the LAPACK passes (their printed answers are
# LAPACK's, to the digit).
CHECK_COUNTS ?=
CHECK_SCRIPTS ?= 1
CHECK_SUITES ?=
RUN_TESTS = $(if $(CHECK_SUITES),$(filter $(BUILD)/tests/$(CHECK_SUITES)/%,$(TESTS)),$(TESTS))
check: deps-check
	@mkdir -p $(BUILD)
	@rm -f $(abspath $(BUILD))/check-counts.txt
	@$(MAKE) --no-print-directory check-run CHECK_COUNTS=$(abspath $(BUILD))/check-counts.txt
	@echo "== the same suites without LAPACK (the built-in 12x12 solver)"
	@$(MAKE) --no-print-directory check-run WITH_LAPACK=0 BUILD=$(BUILD)/nolapack \
	    CHECK_COUNTS=$(abspath $(BUILD))/check-counts.txt \
	    CHECK_SCRIPTS=$(if $(filter 0,$(SANITIZE)),$(CHECK_SCRIPTS),0) \
	    CHECK_SUITES=$(if $(filter 0,$(SANITIZE)),$(CHECK_SUITES),core)
	@echo "== the fuzz targets' corpora, once each"
	@$(MAKE) --no-print-directory fuzz-replay
	@echo "run $(words $(FUZZ_TARGETS)) skip 0 fuzz-replay" >> $(BUILD)/check-counts.txt
	@awk '{ run += $$2; skip += $$4 } /\(Check.s count\)$$/ { c += $$2 } \
	    END { printf "make check: %d checks run, %d skipped (%d tests of the Check " \
	          "suites, as they count them; %d script checks and corpus replays)\n", \
	          run, skip, c, run - c }' $(BUILD)/check-counts.txt

# The environment of every suite: the data directory and the count file.
check-run: export DLTCAL_DATA = $(DATA)
check-run: export DLTCAL_CHECK_COUNTS = $(CHECK_COUNTS)
# Under the sanitizers the Monte Carlo suites run a quarter of their draws,
# their bands widened to match (tu_draws and tu_band, tests/lib/testutil.h).
check-run: export DLTCAL_TEST_LIGHT = $(if $(filter 0,$(SANITIZE)),0,1)
check-run: $(if $(filter 0,$(CHECK_SCRIPTS)),$(LIB_A),all $(BUILD)/dltcal-demo $(BUILD)/dltcal-render) \
           $(RUN_TESTS)
	@set -e; for t in $(RUN_TESTS); do echo "== $$t"; s=$$(date +%s); $$t; \
	    echo "== $$t: $$(( $$(date +%s) - s )) s"; done
	@[ "$(CHECK_SCRIPTS)$(WITH_LAPACK)" != 11 ] || SAN_FLAGS="$(SAN_FLAGS)" \
	    LIBS="$(WF_A) $(LIB_A) $(WF_LIBS) $(LAPACK_LIBS)" SANITIZE=$(SANITIZE) WITH_LAPACK=1 \
	    EXAMPLES_EXACT=$(if $(filter 0,$(SANITIZE)),1,0) \
	    tests/lib/run_counted.sh run_examples.sh tests/tree/run_examples.sh $(BUILD)
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_exports.sh tests/tree/check_exports.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_cli.sh tests/dltcal/check_cli.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)$(WITH_LAPACK)$(SANITIZE)" = 110 ]; then \
	    tests/lib/run_counted.sh check_layout.sh tests/tree/check_layout.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)$(WITH_LAPACK)$(SANITIZE)" = 110 ]; then \
	    tests/lib/run_counted.sh check_abi.sh tests/tree/check_abi.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)$(WITH_LAPACK)$(SANITIZE)" = 110 ]; then PYTHON=$(PYTHON) \
	    tests/lib/run_counted.sh mutants-apply tests/tree/mutants.sh --check; fi
	@if [ "$(CHECK_SCRIPTS)$(WITH_LAPACK)$(SANITIZE)" = 110 ]; then \
	    tests/lib/run_counted.sh check_deps.sh tests/tree/check_deps.sh; fi
	@if [ "$(CHECK_SCRIPTS)$(WITH_LAPACK)$(SANITIZE)" = 110 ]; then \
	    tests/lib/run_counted.sh check_manuals.sh tests/tree/check_manuals.sh; fi
	@[ "$(CHECK_SCRIPTS)" = 0 ] || tests/lib/run_counted.sh check_mrcal_seed.py $(PYTHON) tests/dltcal/check_mrcal_seed.py $(BUILD)
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_mrcal_inputs.py $(PYTHON) tests/dltcal/check_mrcal_inputs.py $(BUILD); fi
	@[ "$(CHECK_SCRIPTS)" = 0 ] || tests/lib/run_counted.sh check_rig.py $(PYTHON) tests/dltcal/check_rig.py $(BUILD)
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_calibrate_rig.py $(PYTHON) tests/dltcal/check_calibrate_rig.py $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_exports_formats.py $(PYTHON) tests/dltcal/check_exports_formats.py $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_hostile.sh tests/dltcal/check_hostile.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_plot.sh tests/dltcal/check_plot.sh $(BUILD); fi
	@[ "$(CHECK_SCRIPTS)" = 0 ] || tests/lib/run_counted.sh check_calibrate_outputs.sh tests/dltcal/check_calibrate_outputs.sh $(BUILD)
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_jobs.sh tests/dltcal/check_jobs.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_triangulate.sh tests/dltcal/check_triangulate.sh $(BUILD); fi
	@if [ "$(CHECK_SCRIPTS)" = 1 ]; then tests/lib/run_counted.sh check_outputs.sh tests/dltcal/check_outputs.sh $(BUILD); fi
	@[ "$(CHECK_SCRIPTS)" = 0 ] || tests/lib/run_counted.sh python tests/python/run.sh $(PYTHON) $(BUILD) "$(PY_ALL)" $(SANITIZE)
	@if [ "$(CHECK_SCRIPTS)$(WITH_LAPACK)" = 11 ]; then \
	    DLTCAL_SAN_FLAGS="$(SAN_FLAGS)" tests/lib/run_counted.sh check_cmake.sh tests/tree/check_cmake.sh $(BUILD); fi
	@if [ "$(WITH_LAPACK)" = 0 ] && nm -u $(LIB_A) | grep -q dgesvd_; then \
	    echo "FAIL $(LIB_A) built without LAPACK calls dgesvd_"; exit 1; fi
	@$(MAKE) --no-print-directory lint-man

# The shared libraries against the ABI of 0.2.0 (abi/*.abi, abidw of the
# release's build): abidiff must find nothing but additions
# (tests/tree/check_abi.sh, which first shows on planted faults that it
# can fail; abigail-tools). make check runs it too, on the LAPACK build.
abi-check: $(LIB_SO) $(WF_SO)
	@tests/tree/check_abi.sh $(BUILD)

# The .so stubs (a page per exported function) are checked by
# tests/tree/check_layout.sh: mandoc calls any .so "fragile" at its warning level.
lint-man:
	@for m in man/man*/*.[0-9]; do grep -q '^\.so ' $$m && continue; \
	    mandoc -Tlint -W warning $$m || exit 1; done
	@echo "man pages: mandoc -Tlint clean"

# ---------------------------------------------------------------------------
# Coverage: the suites of check-run (the LAPACK pass) on a build with
# --coverage in build/coverage, then gcovr's line and branch figures per
# file into build/coverage/coverage.txt and FIGURES.md
# (tests/tree/coverage.sh); it fails when a file of src/ is not reached.
# --coverage goes in as SAN_FLAGS, which reach every compile and link of
# the tree, the documentation's examples and the CMake example included.
# Atomic counters: the threaded suites (--jobs, check_threads) otherwise
# leave negative branch counts that gcov cannot parse.
# -O1: at -O0 the Monte Carlo suites run several times slower.

coverage: deps-coverage
	@rm -rf build/coverage
	@$(MAKE) --no-print-directory check-run BUILD=build/coverage \
	    CFLAGS="-O1 -g" SAN_FLAGS="--coverage -fprofile-update=atomic" LDFLAGS="--coverage" \
	    CHECK_COUNTS=$(abspath build)/coverage-counts.txt
	@tests/tree/coverage.sh build/coverage

# ---------------------------------------------------------------------------
# Benchmark

BENCH_OBJ = $(BUILD)/obj/tools/bench/bench.o $(BUILD)/obj/tools/bench/bench_lens.o \
            $(BUILD)/obj/tools/bench/bench_triangulate.o $(BUILD)/obj/tools/bench/bench_rig.o \
            $(BUILD)/obj/tools/bench/bench_parse.o $(BUILD)/obj/tools/bench/bench_write.o
$(BENCH_OBJ): OBJ_CFLAGS = $(TOOL_CFLAGS) -Isrc/core
$(BUILD)/obj/tools/bench/bench_lens.o: OBJ_CFLAGS = $(TOOL_CFLAGS) -D_POSIX_C_SOURCE=200809L

# BENCH_QUICK=1: the same programs on smaller jobs (CI runs it so that the
# benchmark keeps working; FIGURES.md's figures come from the full run),
# bench_jobs.sh at a tenth of its size too, where its speed-ups mean
# nothing (starting the process and its threads decides the ratio:
# FIGURES.md has the measurement). make bench writes its figures into
# FIGURES.md (its own section; tools/bench/figures.py), BENCH_QUICK=1
# into a copy in $(BUILD).
BENCH_QUICK ?= 0
BENCH_LOG = $(BUILD)/bench-log
BENCH_FIGURES = $(if $(filter 1,$(BENCH_QUICK)),$(BUILD)/FIGURES.md,FIGURES.md)
BENCH_RUN = tools/bench/run.sh $(BENCH_LOG)
bench: export DLTCAL_BENCH_QUICK = $(BENCH_QUICK)
bench: deps-bench
	@$(MAKE) --no-print-directory $(BUILD)/bench $(BUILD)/bench-lens $(BUILD)/bench-triangulate \
	    $(BUILD)/bench-parse $(DLTCAL) $(BUILD)/tests/workflow/io/check_numbers $(BUILD)/bench-write \
	    $(BUILD)/bench-rig
	@$(PYTHON) tools/bench/figures.py start $(BENCH_LOG)
	@if [ "$(BENCH_FIGURES)" != FIGURES.md ] && [ -f FIGURES.md ]; then cp FIGURES.md $(BENCH_FIGURES); fi
	$(BENCH_RUN) 10-dlt $(BUILD)/bench
	@echo
	$(BENCH_RUN) 20-lens $(PYTHON) tools/bench/bench_lens.py $(BUILD)
	@echo
	@if [ -n "$(PY_ALL)" ]; then LD_LIBRARY_PATH=$(BUILD) $(BENCH_RUN) 30-python $(PYTHON) tools/bench/bench_python.py $(BUILD); fi
	@echo
	$(BENCH_RUN) 40-triangulate $(PYTHON) tools/bench/bench_triangulate.py $(BUILD)
	@echo
	$(BENCH_RUN) 45-rig $(PYTHON) tools/bench/bench_rig.py $(BUILD) $(BENCH_FIGURES)
	@echo
	$(BENCH_RUN) 50-firmware sh -c '$(MAKE) -s --no-print-directory firmware-sizes && \
	    tools/firmware/run.sh --count $(FW_DIR) $(FW_TARGETS)'
	@echo
	$(BENCH_RUN) 60-parse sh -c '$(BUILD)/bench-parse $(DLTCAL) $(BUILD)/bench-points.vnlog 1000000 && \
	    DLTCAL_NUMBERS_N=10000000 $(BUILD)/tests/workflow/io/check_numbers'
	@echo
	$(BENCH_RUN) 70-write sh -c '$(BUILD)/bench-write $(BUILD)/bench-models 1000 && \
	    tools/bench/bench_jobs.sh $(DLTCAL) $(BUILD)/bench-jobs $(if $(filter 1,$(BENCH_QUICK)),400 2000)'
	@$(PYTHON) tools/bench/figures.py write $(BENCH_LOG) $(BENCH_FIGURES)

$(BUILD)/bench-write: $(BUILD)/obj/tools/bench/bench_write.o $(WF_A) $(LIB_A)
	$(LINK) $< -o $@ $(WF_A) $(LIB_A) $(WF_LIBS) $(LAPACK_LIBS) -lm -lpthread

$(BUILD)/bench-parse: $(BUILD)/obj/tools/bench/bench_parse.o
	$(LINK) $< -o $@

$(BUILD)/bench-rig: $(BUILD)/obj/tools/bench/bench_rig.o $(WF_A) $(LIB_A)
	$(LINK) $< -o $@ $(WF_A) $(LIB_A) $(WF_LIBS) $(LAPACK_LIBS) -lm -lpthread

$(BUILD)/bench-triangulate: $(BUILD)/obj/tools/bench/bench_triangulate.o $(LIB_A)
	$(LINK) $< -o $@ $(LIB_A) $(LAPACK_LIBS) -lm

$(BUILD)/bench-lens: $(BUILD)/obj/tools/bench/bench_lens.o $(LIB_A)
	$(LINK) $< -o $@ $(LIB_A) $(LAPACK_LIBS) -lm

$(BUILD)/bench: $(BUILD)/obj/tools/bench/bench.o $(LIB_A)
	$(LINK) $< -o $@ $(LIB_A) $(LAPACK_LIBS) -lm -lpthread

# ---------------------------------------------------------------------------

install: all $(CMAKE_FILES) $(BUILD)/installed-env.sh $(if $(PY_ALL),$(PY_MOD_DIST))
	install -d $(DESTDIR)$(INCDIR) $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(PREFIX)/bin \
	    $(DESTDIR)$(LIBDIR)/cmake/dltcal \
	    $(DESTDIR)$(MANDIR)/man3 $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(DOCDIR)
	install -m 644 include/dltcal.h include/dltcal_workflow.h $(DESTDIR)$(INCDIR)/
	install -m 644 $(LIB_A) $(WF_A) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(LIB_SO) $(WF_SO) $(DESTDIR)$(LIBDIR)/
	ln -sf libdltcal.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libdltcal.so.$(MAJOR)
	ln -sf libdltcal.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libdltcal.so
	ln -sf libdltcal_workflow.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libdltcal_workflow.so.$(MAJOR)
	ln -sf libdltcal_workflow.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libdltcal_workflow.so
	install -m 644 $(BUILD)/dltcal.pc $(BUILD)/dltcal_workflow.pc $(DESTDIR)$(LIBDIR)/pkgconfig/
	install -m 644 $(CMAKE_FILES) $(DESTDIR)$(LIBDIR)/cmake/dltcal/
	install -m 755 $(DLTCAL) $(BUILD)/dltcal-render $(DESTDIR)$(PREFIX)/bin/
	install -m 644 man/man3/*.3 $(DESTDIR)$(MANDIR)/man3/
	install -m 644 man/man1/*.1 $(DESTDIR)$(MANDIR)/man1/
	install -d $(DESTDIR)$(MANDIR)/man5 $(DESTDIR)$(MANDIR)/man7
	install -m 644 man/man5/*.5 $(DESTDIR)$(MANDIR)/man5/
	install -m 644 man/man7/*.7 $(DESTDIR)$(MANDIR)/man7/
	install -m 644 LICENSE README.md $(DESTDIR)$(DOCDIR)/
	@if [ -n "$(PY_ALL)" ]; then set -x; install -d $(DESTDIR)$(PYTHONDIR)/dltcal && \
	    install -m 644 $(PY_PURE) $(DESTDIR)$(PYTHONDIR)/dltcal/ && \
	    install -m 755 $(PY_MOD_DIST) $(DESTDIR)$(PYTHONDIR)/dltcal/; fi
	install -d $(DESTDIR)$(DOCDIR)/examples/rig
	install -m 644 examples/README.md $(DESTDIR)$(DOCDIR)/examples/
	install -m 644 examples/rig/* $(DESTDIR)$(DOCDIR)/examples/rig/
	@if [ "$(PREFIX)" != /usr ]; then set -x; install -d $(DESTDIR)$(PREFIX)/share/dltcal && \
	    install -m 644 $(BUILD)/installed-env.sh $(DESTDIR)$(PREFIX)/share/dltcal/env.sh; fi
	@# The convention where ld.so's cache holds LIBDIR (/usr/local/lib): the
	@# new libraries are found at once. Not into a DESTDIR, nor as a user,
	@# nor into a folder that ld.so does not search (a private PREFIX).
	@if [ -z "$(DESTDIR)" ] && [ "$$(id -u)" = 0 ] && command -v ldconfig > /dev/null && \
	    ldconfig -N -X -v 2> /dev/null | grep -q '^$(LIBDIR):'; then set -x; ldconfig; fi

clean:
	rm -rf build

# ---------------------------------------------------------------------------
# The demo: the main job on built-in data.

demo: deps-demo
	@$(MAKE) --no-print-directory $(DLTCAL) $(BUILD)/dltcal-demo $(BUILD)/dltcal-render
	@rm -rf $(BUILD)/demo
	@$(BUILD)/dltcal-demo $(DLTCAL) $(BUILD)/demo

# ---------------------------------------------------------------------------
# Firmware: the core cross-compiled without LAPACK (the built-in solver),
# a library and three linked programs per target (FW_PROGS), and the budgets
# checked on what each program links.

comma := ,
FW_DIR     = $(BUILD)/firmware
FW_TARGETS = cortex-m7 cortex-m4 riscv64
FW_CC_cortex-m7   = arm-none-eabi-gcc
FW_ARCH_cortex-m7 = -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb
FW_LIBS_cortex-m7 = -lm -lc -lgcc
FW_START_cortex-m7 = tools/firmware/start_cortexm.c
FW_LD_cortex-m7   = tools/firmware/cortex-m.ld
FW_CC_cortex-m4   = arm-none-eabi-gcc
FW_ARCH_cortex-m4 = -mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb
FW_LIBS_cortex-m4 = -lm -lc -lgcc
FW_START_cortex-m4 = tools/firmware/start_cortexm.c
FW_LD_cortex-m4   = tools/firmware/cortex-m.ld
# No libc and no libm at all: the core brings memcpy and friends
# (src/core/freestanding.c) and sqrt is the fsqrt.d instruction.
FW_CC_riscv64     = riscv64-unknown-elf-gcc
FW_ARCH_riscv64   = -march=rv64gc -mabi=lp64d -mcmodel=medany -ffreestanding \
                    -DDLTCAL_FREESTANDING=1
FW_LIBS_riscv64   = -nostdlib -lgcc
FW_START_riscv64  = tools/firmware/start_riscv.c
FW_LD_riscv64     = tools/firmware/riscv64.ld

# The archive holds fat LTO objects (-flto -ffat-lto-objects): a program
# linked with -flto, as FW_PROGS are, is optimized across the core and
# itself (what a call with constant arguments never reaches, such as a
# report nobody asks for, is not linked); a link without -flto takes the
# objects' ordinary code. GCC writes no .su/.ci for LTO objects, so the
# core's frames and call graph (budget.py) come from the same sources
# compiled without LTO into obj/, and each program's from its own link.
FW_CFLAGS = $(WARN) -Werror -Os -g \
            -ffunction-sections -fdata-sections -fno-math-errno \
            -fno-tree-loop-distribute-patterns -DDLTCAL_WITH_LAPACK=0 \
            -Iinclude
FW_LTO = -flto -flto-partition=one
FW_STACK = -fstack-usage -fcallgraph-info=su
FW_SRC = $(CORE_SRC) src/core/freestanding.c
# memcpy and friends stay ordinary code: calls to them that GCC makes up
# during the link-time optimization cannot bind to LTO bodies.
FW_NOLTO_freestanding = -fno-lto

FW_PROGS = pinhole lens rig
FW_DEFS_pinhole = -DFW_LENS=0
FW_DEFS_lens    = -DFW_LENS=1
FW_DEFS_rig     = -DFW_LENS=0 -DFW_RIG=1
FW_ELFS = $(foreach t,$(FW_TARGETS),$(foreach p,$(FW_PROGS), \
              $(FW_DIR)/$(t)/dltcal-$(p).elf $(FW_DIR)/$(t)/dltcal-$(p)-qemu.elf))

# FW_LINK target program extra-flags output
FW_LINK = $(FW_CC_$(1)) $(FW_CFLAGS) $(FW_ARCH_$(1)) $(FW_LTO) $(FW_STACK) \
    $(FW_DEFS_$(2)) $(3) -nostartfiles -T $(FW_LD_$(1)) -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
    tools/firmware/app.c $(FW_START_$(1)) $(FW_DIR)/$(1)/libdltcal.a \
    -o $(4) $(FW_LIBS_$(1))

define FW_PROG
$(FW_DIR)/$(1)/dltcal-$(2).elf $(FW_DIR)/$(1)/dltcal-$(2)-qemu.elf: \
        $(FW_DIR)/$(1)/libdltcal.a tools/firmware/app.c tools/firmware/points.h \
        $(FW_START_$(1)) $(FW_LD_$(1)) Makefile
$(FW_DIR)/$(1)/dltcal-$(2).elf:
	$$(call FW_LINK,$(1),$(2),-Wl$$(comma)-Map=$$(@:.elf=.map),$$@)
$(FW_DIR)/$(1)/dltcal-$(2)-qemu.elf:
	$$(call FW_LINK,$(1),$(2),-DFW_SEMIHOSTING,$$@)

endef

define FW_RULES
$(FW_DIR)/$(1)/obj/%.o: src/core/%.c Makefile
	@mkdir -p $$(@D)
	$(FW_CC_$(1)) $(FW_CFLAGS) $(FW_ARCH_$(1)) $(FW_STACK) $(DEPFLAGS) -c $$< -o $$@

$(FW_DIR)/$(1)/lto/%.o: src/core/%.c Makefile
	@mkdir -p $$(@D)
	$(FW_CC_$(1)) $(FW_CFLAGS) $(FW_ARCH_$(1)) $(FW_LTO) -ffat-lto-objects \
	    $$(FW_NOLTO_$$*) $(DEPFLAGS) -c $$< -o $$@

$(FW_DIR)/$(1)/libdltcal.a: $(FW_SRC:src/core/%.c=$(FW_DIR)/$(1)/lto/%.o) \
        $(FW_SRC:src/core/%.c=$(FW_DIR)/$(1)/obj/%.o)
	rm -f $$@
	$(patsubst %gcc,%ar,$(FW_CC_$(1))) rcs $$@ $(FW_SRC:src/core/%.c=$(FW_DIR)/$(1)/lto/%.o)

# A program per entry of FW_PROGS, each linked twice: for a board (with a
# map, whose .text budget.py measures) and, reporting its result through
# semihosting, for QEMU.
$(foreach p,$(FW_PROGS),$(call FW_PROG,$(1),$(p)))
endef
$(foreach t,$(FW_TARGETS),$(eval $(call FW_RULES,$(t))))

firmware: deps-firmware
	@$(MAKE) --no-print-directory firmware-build

# The budgets, then each program run in QEMU; make bench runs them again
# traced, to count their instructions.
firmware-build: firmware-sizes
	@tools/firmware/run.sh $(FW_DIR) $(FW_TARGETS)

firmware-sizes: $(FW_ELFS)
	@$(PYTHON) tools/firmware/budget.py $(FW_DIR) $(FW_TARGETS)

# ---------------------------------------------------------------------------
# Fuzzing (libFuzzer, Debian's clang): a target for every reader of the
# workflow library (tests/fuzz/README.md lists them), the library built
# with coverage and ASan + UBSan.

# One fuzz build for every BUILD (its flags are its own): make check and
# make check SANITIZE=1 replay the corpora on the same programs.
FUZZ_DIR     = build/fuzz
FUZZ_TARGETS = vnlog layout detections cameramodel projection corners opencv imagesize \
               profile caliscope tracks deeplabcut dlt points ros kalibr colmap anipose
FUZZ_SECONDS ?= 60
FUZZ_JOBS ?= 2
FUZZ_CC    = clang
FUZZ_FLAGS = -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=all \
             -DDLTCAL_NO_CLONES -DDLTCAL_WITH_LAPACK=1 -Iinclude -Isrc/workflow
FUZZ_OBJ   = $(patsubst %.c,$(FUZZ_DIR)/obj/%.o,$(CORE_SRC) $(WF_SRC))
FUZZERS    = $(FUZZ_TARGETS:%=$(FUZZ_DIR)/fuzz_%)

$(FUZZ_DIR)/obj/%.o: %.c Makefile
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=gnu11 $(CPPFLAGS) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -DDLTCAL_BUILD \
	    $(DEPFLAGS) -c $< -o $@

$(FUZZ_DIR)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz.h tests/fuzz/fuzz_cameras.h $(FUZZ_OBJ)
	$(FUZZ_CC) -std=gnu11 $(CPPFLAGS) $(FUZZ_FLAGS) -fsanitize=fuzzer $< $(FUZZ_OBJ) -o $@ \
	    $(LDFLAGS) $(WF_LIBS) $(LAPACK_LIBS)

fuzz-replay: $(FUZZERS)
	@for t in $(FUZZ_TARGETS); do \
	    $(FUZZ_DIR)/fuzz_$$t -runs=0 tests/fuzz/corpus/$$t > $(FUZZ_DIR)/$$t.log 2>&1 || \
	        { cat $(FUZZ_DIR)/$$t.log; echo "FAIL fuzz corpus replay: $$t"; exit 1; }; \
	    echo "ok   fuzz corpus replay: $$t ($$(ls tests/fuzz/corpus/$$t | wc -l) inputs)"; \
	done

fuzz: $(FUZZERS)
	@tests/fuzz/run.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_JOBS) $(FUZZ_TARGETS)

# Objects are kept, not removed as intermediates of the pattern rules.
.SECONDARY:

# ---------------------------------------------------------------------------
# Mutation testing: each deliberate bug of tests/tree/mutants.txt applied alone
# to a scratch copy of the tree, the suites it names run; killed or
# survived, and the score. mutants-fast: the mutants marked fast (CI).

mutants: all
	@PYTHON=$(PYTHON) MAKE="$(MAKE)" tests/tree/mutants.sh

mutants-fast: all
	@PYTHON=$(PYTHON) MAKE="$(MAKE)" tests/tree/mutants.sh --fast

# Header dependencies, as the compilers found them.
-include $(shell find $(BUILD) $(FUZZ_DIR) -name '*.d' 2>/dev/null)
