# dltcal: a hand-written Makefile. Outputs go to $(BUILD).
#
#   make            the core library, static and shared, and dltcal.pc
#   make check      the test suite (installs missing Debian packages first)
#   make check SANITIZE=1   the same under ASan + UBSan, in build/asan
#   make bench      the benchmark (and the firmware sizes)
#   make firmware   the core for cortex-m7, cortex-m4, riscv64; budgets checked
#   make demo       the rendered-rig demo; make fuzz: each parser fuzzed
#   make install    PREFIX (default /usr/local) and DESTDIR honoured
#   make clean

PREFIX  ?= /usr/local
DESTDIR ?=
LIBDIR  ?= $(PREFIX)/lib
INCDIR  ?= $(PREFIX)/include
MANDIR  ?= $(PREFIX)/share/man
CC      ?= cc
CFLAGS  ?= -O2 -g
LDFLAGS ?=

# 1: the homogeneous solve calls LAPACK's dgesvd; 0: the built-in solver.
WITH_LAPACK ?= 1
LAPACK_LIBS ?= -llapack

SANITIZE ?= 0
ifeq ($(SANITIZE),1)
BUILD   ?= build/asan
SAN_FLAGS = -fsanitize=address,undefined \
            -fsanitize=float-divide-by-zero,float-cast-overflow \
            -fno-sanitize-recover=all -fno-omit-frame-pointer
else
BUILD   ?= build
SAN_FLAGS =
endif

VERSION := $(shell sed -n 's/^\#define DLTCAL_VERSION_STRING "\(.*\)"/\1/p' include/dltcal.h)
MAJOR   := $(firstword $(subst ., ,$(VERSION)))

WARN      = -std=c99 -Wall -Wextra -pedantic -Wvla
LIB_CFLAGS = $(WARN) -Iinclude -DDLTCAL_BUILD -DDLTCAL_WITH_LAPACK=$(WITH_LAPACK) \
             -fvisibility=hidden -fPIC $(SAN_FLAGS) $(CFLAGS)
ifeq ($(WITH_LAPACK),1)
CORE_LIBS = $(LAPACK_LIBS)
else
CORE_LIBS =
endif

CORE_SRC = src/status.c src/linalg.c src/normalize.c src/moments.c \
           src/nullspace.c src/residuals.c src/estimate.c src/dlt_quality.c \
           src/decompose.c src/project.c src/bundle.c src/ransac.c src/calibrate.c src/calibrate_lens.c src/planar.c src/calibrate_planar.c src/lens.c
CORE_OBJ = $(CORE_SRC:src/%.c=$(BUILD)/obj/%.o)

LIB_A  = $(BUILD)/libdltcal.a
LIB_SO = $(BUILD)/libdltcal.so.$(VERSION)

# The workflow library: files, models, AprilTags. Its own library and
# header, on top of the core.
WF_SRC = src/wf_util.c src/wf_vnlog.c src/wf_model.c src/wf_projection.c \
         src/wf_points.c src/wf_imagesize.c src/wf_layout.c src/wf_detections.c \
         src/wf_detect.c src/wf_corners.c
WF_OBJ = $(WF_SRC:src/%.c=$(BUILD)/obj/%.o)
WF_LIBS = -lmrcal -lapriltag -lapriltag-utils -lm
WF_A  = $(BUILD)/libdltcal_workflow.a
WF_SO = $(BUILD)/libdltcal_workflow.so.$(VERSION)

# The command line.
CLI_SRC = tools/dltcal.c tools/cli.c tools/cmd_decompose.c tools/cmd_project.c \
          tools/cmd_calibrate.c tools/cmd_points.c tools/cmd_detect.c tools/cmd_corners.c
DLTCAL = $(BUILD)/dltcal

.PHONY: all deps check check-run bench install clean lint-man

all: $(LIB_A) $(LIB_SO) $(BUILD)/dltcal.pc $(WF_A) $(WF_SO) $(DLTCAL) \
     $(BUILD)/dltcal_workflow.pc $(BUILD)/dltcal-render

deps:
	@tools/deps.sh

$(BUILD)/obj/%.o: src/%.c $(wildcard include/*.h src/*.h) Makefile
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(LIB_A): $(CORE_OBJ)
	rm -f $@
	ar rcs $@ $^

$(LIB_SO): $(CORE_OBJ) src/libdltcal.map
	$(CC) -shared -Wl,-soname,libdltcal.so.$(MAJOR) \
	    -Wl,--version-script,src/libdltcal.map $(SAN_FLAGS) $(LDFLAGS) \
	    -o $@ $(CORE_OBJ) $(CORE_LIBS) -lm
	ln -sf libdltcal.so.$(VERSION) $(BUILD)/libdltcal.so.$(MAJOR)
	ln -sf libdltcal.so.$(MAJOR) $(BUILD)/libdltcal.so

# The .pc file records PREFIX: it is made again whenever PREFIX changes.
PC_SED = sed -e 's|@PREFIX@|$(PREFIX)|; s|@LIBDIR@|$(LIBDIR)|; s|@INCDIR@|$(INCDIR)|' \
             -e 's|@VERSION@|$(VERSION)|; s|@LIBS_PRIVATE@|$(CORE_LIBS) -lm|'

.PHONY: FORCE
# mrcal-image.h needs C11 (anonymous unions), so this one file is not C99.
$(BUILD)/obj/wf_detect.o: src/wf_detect.c $(wildcard include/*.h src/*.h) Makefile
	@mkdir -p $(@D)
	$(CC) $(subst -std=c99,-std=gnu11,$(subst -pedantic,,$(LIB_CFLAGS))) -c $< -o $@

$(WF_A): $(WF_OBJ)
	rm -f $@
	ar rcs $@ $^

$(WF_SO): $(WF_OBJ) $(LIB_SO) src/libdltcal.map
	$(CC) -shared -Wl,-soname,libdltcal_workflow.so.$(MAJOR) \
	    -Wl,--version-script,src/libdltcal.map $(SAN_FLAGS) $(LDFLAGS) \
	    -o $@ $(WF_OBJ) -L$(BUILD) -ldltcal $(WF_LIBS)
	ln -sf libdltcal_workflow.so.$(VERSION) $(BUILD)/libdltcal_workflow.so.$(MAJOR)
	ln -sf libdltcal_workflow.so.$(MAJOR) $(BUILD)/libdltcal_workflow.so

$(DLTCAL): $(CLI_SRC) tools/cli.h tools/session.h $(WF_A) $(LIB_A)
	$(CC) -std=c99 -Wall -Wextra -pedantic -Wvla -Iinclude $(SAN_FLAGS) $(CFLAGS) \
	    $(CLI_SRC) -o $@ $(WF_A) $(LIB_A) $(WF_LIBS) $(CORE_LIBS)

$(BUILD)/%.pc: %.pc.in FORCE
	@mkdir -p $(@D)
	@$(PC_SED) $< > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi

# ---------------------------------------------------------------------------
# Tests (check). Each tests/check_<module>.c is one suite; all link the
# static library, so that they can reach the internal solver too.

TEST_CFLAGS = $(WARN) -Iinclude -Isrc -Itests -DDLTCAL_WITH_LAPACK=$(WITH_LAPACK) \
              $(SAN_FLAGS) $(CFLAGS) -DDLTCAL_DATA='"$(DATA)"' \
              -DDLTCAL_TESTDATA='"tests/data"' -DDLTCAL_BIN='"$(DLTCAL)"' -Itools
TEST_LIBS   = $(WF_A) $(LIB_A) -lmrcal -lapriltag -lapriltag-utils $(LAPACK_LIBS) $(shell pkg-config --libs check 2>/dev/null || echo -lcheck) -lm
DATA       ?= ../shared/data
TESTS      = $(patsubst tests/%.c,$(BUILD)/tests/%,$(wildcard tests/check_*.c))
TEST_UTIL  = $(BUILD)/tests/testutil.o

$(BUILD)/tests/testutil.o: tests/testutil.c tests/testutil.h include/dltcal.h
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -c $< -o $@

$(BUILD)/tests/check_%: tests/check_%.c $(TEST_UTIL) $(LIB_A) $(WF_A) tests/testutil.h
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $< $(TEST_UTIL) -o $@ $(TEST_LIBS)

# The end-to-end suite draws its images with the renderer and runs dltcal.
$(BUILD)/tests/check_endtoend: tests/check_endtoend.c $(RENDER_SRC) $(TEST_UTIL) $(WF_A) \
        $(LIB_A) $(DLTCAL)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $< $(RENDER_SRC) $(TEST_UTIL) -o $@ $(TEST_LIBS)

# make check runs the suites twice: with LAPACK, and with the built-in
# solver that firmware uses (in $(BUILD)/nolapack).
check: deps
	@$(MAKE) --no-print-directory check-run
	@echo "== the same suites without LAPACK (the built-in 12x12 solver)"
	@$(MAKE) --no-print-directory check-run WITH_LAPACK=0 BUILD=$(BUILD)/nolapack
	@echo "== the fuzz targets' corpora, once each"
	@$(MAKE) --no-print-directory fuzz-replay

check-run: all $(TESTS) $(BUILD)/dltcal-demo $(BUILD)/dltcal-render
	@set -e; for t in $(TESTS); do echo "== $$t"; $$t; done
	@SAN_FLAGS="$(SAN_FLAGS)" LIBS="$(WF_A) $(LIB_A) $(WF_LIBS) $(LAPACK_LIBS)" \
	    tests/run_examples.sh $(BUILD)
	@tests/check_exports.sh $(BUILD)
	@tests/check_cli.sh $(BUILD)
	@/usr/bin/python3 tests/check_mrcal_seed.py $(BUILD)
	@if [ "$(WITH_LAPACK)" = 0 ] && nm -u $(LIB_A) | grep -q dgesvd_; then \
	    echo "FAIL $(LIB_A) built without LAPACK calls dgesvd_"; exit 1; fi
	@$(MAKE) --no-print-directory lint-man

lint-man:
	@for m in man/man*/*.[0-9]; do mandoc -Tlint -W warning $$m || exit 1; done
	@echo "man pages: mandoc -Tlint clean"

# ---------------------------------------------------------------------------
# Benchmark

bench:
	@tools/deps.sh bench
	@$(MAKE) --no-print-directory $(BUILD)/bench $(BUILD)/bench-lens
	$(BUILD)/bench
	@echo
	/usr/bin/python3 tools/bench_lens.py $(BUILD)
	@echo
	@$(MAKE) --no-print-directory firmware-sizes
	@tools/firmware_run.sh --count build/firmware $(FW_TARGETS)

$(BUILD)/bench-lens: tools/bench_lens.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(WARN) -D_POSIX_C_SOURCE=200809L -Iinclude $(SAN_FLAGS) $(CFLAGS) $< -o $@ \
	    $(LIB_A) $(LAPACK_LIBS) -lm

$(BUILD)/bench: tools/bench.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(WARN) -Iinclude -Isrc $(SAN_FLAGS) $(CFLAGS) $< -o $@ $(LIB_A) $(LAPACK_LIBS) -lm -lpthread

# ---------------------------------------------------------------------------

install: all
	install -d $(DESTDIR)$(INCDIR) $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(PREFIX)/bin \
	    $(DESTDIR)$(MANDIR)/man3 $(DESTDIR)$(MANDIR)/man1
	install -m 644 include/dltcal.h include/dltcal_workflow.h $(DESTDIR)$(INCDIR)/
	install -m 644 $(LIB_A) $(WF_A) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(LIB_SO) $(WF_SO) $(DESTDIR)$(LIBDIR)/
	ln -sf libdltcal.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libdltcal.so.$(MAJOR)
	ln -sf libdltcal.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libdltcal.so
	ln -sf libdltcal_workflow.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libdltcal_workflow.so.$(MAJOR)
	ln -sf libdltcal_workflow.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libdltcal_workflow.so
	install -m 644 $(BUILD)/dltcal.pc $(BUILD)/dltcal_workflow.pc $(DESTDIR)$(LIBDIR)/pkgconfig/
	install -m 755 $(DLTCAL) $(BUILD)/dltcal-render $(DESTDIR)$(PREFIX)/bin/
	install -m 644 man/man3/*.3 $(DESTDIR)$(MANDIR)/man3/
	install -m 644 man/man1/*.1 $(DESTDIR)$(MANDIR)/man1/

clean:
	rm -rf build

# ---------------------------------------------------------------------------
# The demo: the main job on built-in data.

.PHONY: demo
demo: deps
	@$(MAKE) --no-print-directory $(DLTCAL) $(BUILD)/dltcal-demo $(BUILD)/dltcal-render
	@rm -rf $(BUILD)/demo
	@$(BUILD)/dltcal-demo $(DLTCAL) $(BUILD)/demo

# The renderer and the demo share the drawing and the scene.
RENDER_SRC = tools/render_core.c tools/scene.c
$(BUILD)/dltcal-render: tools/render.c $(RENDER_SRC) tools/render.h tools/scene.h $(WF_A) $(LIB_A)
	$(CC) $(WARN) -Iinclude $(SAN_FLAGS) $(CFLAGS) tools/render.c $(RENDER_SRC) -o $@ \
	    $(WF_A) $(LIB_A) $(WF_LIBS) $(CORE_LIBS)

$(BUILD)/dltcal-demo: tools/demo.c $(RENDER_SRC) tools/render.h tools/scene.h $(WF_A) $(LIB_A)
	$(CC) $(WARN) -Iinclude $(SAN_FLAGS) $(CFLAGS) tools/demo.c $(RENDER_SRC) -o $@ \
	    $(WF_A) $(LIB_A) $(WF_LIBS) $(CORE_LIBS)


# ---------------------------------------------------------------------------
# Firmware: the core cross-compiled without LAPACK (the built-in solver),
# a library and a linked program per target, and the budgets checked.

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
# (src/freestanding.c) and sqrt is the fsqrt.d instruction.
FW_CC_riscv64     = riscv64-unknown-elf-gcc
FW_ARCH_riscv64   = -march=rv64gc -mabi=lp64d -mcmodel=medany -ffreestanding \
                    -DDLTCAL_FREESTANDING=1
FW_LIBS_riscv64   = -nostdlib -lgcc
FW_START_riscv64  = tools/firmware/start_riscv.c
FW_LD_riscv64     = tools/firmware/riscv64.ld

FW_CFLAGS = -std=c99 -Wall -Wextra -pedantic -Wvla -Werror -Os -g \
            -ffunction-sections -fdata-sections -fno-math-errno \
            -fno-tree-loop-distribute-patterns -DDLTCAL_WITH_LAPACK=0 \
            -Iinclude -fstack-usage -fcallgraph-info=su
FW_SRC = $(CORE_SRC) src/freestanding.c

define FW_RULES
build/firmware/$(1)/obj/%.o: src/%.c $(wildcard include/*.h src/*.h) Makefile
	@mkdir -p $$(@D)
	$(FW_CC_$(1)) $(FW_CFLAGS) $(FW_ARCH_$(1)) -c $$< -o $$@

build/firmware/$(1)/libdltcal.a: $(FW_SRC:src/%.c=build/firmware/$(1)/obj/%.o)
	rm -f $$@
	$(patsubst %gcc,%ar,$(FW_CC_$(1))) rcs $$@ $$^

build/firmware/$(1)/dltcal-app.elf: build/firmware/$(1)/libdltcal.a \
        tools/firmware/app.c tools/firmware/points.h $(FW_START_$(1)) $(FW_LD_$(1))
	$(FW_CC_$(1)) $(FW_CFLAGS) $(FW_ARCH_$(1)) -nostartfiles -T $(FW_LD_$(1)) \
	    -Wl,--gc-sections -Wl,--no-warn-rwx-segments -Wl,-Map=build/firmware/$(1)/dltcal-app.map \
	    tools/firmware/app.c $(FW_START_$(1)) build/firmware/$(1)/libdltcal.a \
	    -o $$@ $(FW_LIBS_$(1))

# The same program, reporting its result through semihosting, for QEMU.
build/firmware/$(1)/dltcal-app-qemu.elf: build/firmware/$(1)/dltcal-app.elf
	$(FW_CC_$(1)) $(FW_CFLAGS) $(FW_ARCH_$(1)) -DFW_SEMIHOSTING -nostartfiles \
	    -T $(FW_LD_$(1)) -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
	    tools/firmware/app.c $(FW_START_$(1)) build/firmware/$(1)/libdltcal.a \
	    -o $$@ $(FW_LIBS_$(1))
endef
$(foreach t,$(FW_TARGETS),$(eval $(call FW_RULES,$(t))))

.PHONY: firmware firmware-build firmware-sizes
firmware:
	@tools/deps.sh firmware
	@$(MAKE) --no-print-directory firmware-build

# The budgets, then each program run in QEMU; make bench runs them again
# traced, to count their instructions.
firmware-build: firmware-sizes
	@tools/firmware_run.sh build/firmware $(FW_TARGETS)

firmware-sizes: $(foreach t,$(FW_TARGETS),build/firmware/$(t)/dltcal-app.elf \
                     build/firmware/$(t)/dltcal-app-qemu.elf)
	@/usr/bin/python3 tools/firmware_budget.py build/firmware $(FW_TARGETS)

# ---------------------------------------------------------------------------
# Fuzzing (libFuzzer, Debian's clang): one target per parser, the library
# built with coverage and ASan + UBSan.

FUZZ_TARGETS = vnlog layout detections cameramodel projection corners
FUZZ_SECONDS ?= 60
FUZZ_CC    = clang
FUZZ_FLAGS = -g -O1 -fsanitize=address,undefined -fno-sanitize-recover=all \
             -DDLTCAL_NO_CLONES -DDLTCAL_WITH_LAPACK=1 -Iinclude
FUZZ_OBJ   = $(patsubst src/%.c,build/fuzz/obj/%.o,$(CORE_SRC) $(WF_SRC))
FUZZERS    = $(FUZZ_TARGETS:%=build/fuzz/fuzz_%)

build/fuzz/obj/%.o: src/%.c $(wildcard include/*.h src/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) -std=gnu11 $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -DDLTCAL_BUILD -c $< -o $@

build/fuzz/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz.h $(FUZZ_OBJ)
	$(FUZZ_CC) -std=gnu11 $(FUZZ_FLAGS) -fsanitize=fuzzer $< $(FUZZ_OBJ) -o $@ \
	    $(WF_LIBS) $(LAPACK_LIBS)

.PHONY: fuzz fuzz-replay
fuzz-replay: $(FUZZERS)
	@for t in $(FUZZ_TARGETS); do \
	    build/fuzz/fuzz_$$t -runs=0 tests/fuzz/corpus/$$t > build/fuzz/$$t.log 2>&1 || \
	        { cat build/fuzz/$$t.log; echo "FAIL fuzz corpus replay: $$t"; exit 1; }; \
	    echo "ok   fuzz corpus replay: $$t ($$(ls tests/fuzz/corpus/$$t | wc -l) inputs)"; \
	done

fuzz: $(FUZZERS)
	@for t in $(FUZZ_TARGETS); do \
	    rm -rf build/fuzz/work/$$t; mkdir -p build/fuzz/work/$$t; \
	    cp tests/fuzz/corpus/$$t/* build/fuzz/work/$$t/; \
	    build/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
	        -artifact_prefix=build/fuzz/$$t- build/fuzz/work/$$t > build/fuzz/$$t.log 2>&1 || \
	        { tail -40 build/fuzz/$$t.log; echo "FAIL fuzz: $$t"; exit 1; }; \
	    echo "ok   fuzz: $$t, $(FUZZ_SECONDS) s: $$(grep -o 'DONE.*' build/fuzz/$$t.log)"; \
	done
