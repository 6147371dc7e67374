# dltcal: a hand-written Makefile. Outputs go to $(BUILD).
#
#   make            the core library, static and shared, and dltcal.pc
#   make check      the test suite (installs missing Debian packages first)
#   make check SANITIZE=1   the same under ASan + UBSan, in build/asan
#   make bench      the benchmark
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
           src/decompose.c src/project.c src/refine.c src/calibrate.c
CORE_OBJ = $(CORE_SRC:src/%.c=$(BUILD)/obj/%.o)

LIB_A  = $(BUILD)/libdltcal.a
LIB_SO = $(BUILD)/libdltcal.so.$(VERSION)

.PHONY: all deps check check-run bench install clean lint-man

all: $(LIB_A) $(LIB_SO) $(BUILD)/dltcal.pc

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
$(BUILD)/dltcal.pc: dltcal.pc.in FORCE
	@mkdir -p $(@D)
	@$(PC_SED) $< > $@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi

# ---------------------------------------------------------------------------
# Tests (check). Each tests/check_<module>.c is one suite; all link the
# static library, so that they can reach the internal solver too.

TEST_CFLAGS = $(WARN) -Iinclude -Isrc -Itests -DDLTCAL_WITH_LAPACK=$(WITH_LAPACK) \
              $(SAN_FLAGS) $(CFLAGS) -DDLTCAL_DATA='"$(DATA)"' \
              -DDLTCAL_TESTDATA='"tests/data"'
TEST_LIBS   = $(LIB_A) -lmrcal $(CORE_LIBS) $(shell pkg-config --libs check 2>/dev/null || echo -lcheck) -lm
DATA       ?= ../shared/data
TESTS      = $(patsubst tests/%.c,$(BUILD)/tests/%,$(wildcard tests/check_*.c))
TEST_UTIL  = $(BUILD)/tests/testutil.o

$(BUILD)/tests/testutil.o: tests/testutil.c tests/testutil.h include/dltcal.h
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -c $< -o $@

$(BUILD)/tests/check_%: tests/check_%.c $(TEST_UTIL) $(LIB_A) tests/testutil.h
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $< $(TEST_UTIL) -o $@ $(TEST_LIBS)

check: deps
	@$(MAKE) --no-print-directory check-run

check-run: all $(TESTS) $(BUILD)/demo_core
	@set -e; for t in $(TESTS); do echo "== $$t"; $$t; done
	@SAN_FLAGS="$(SAN_FLAGS)" tests/run_examples.sh $(BUILD)
	@tests/check_exports.sh $(BUILD)
	@$(MAKE) --no-print-directory lint-man

lint-man:
	@for m in man/man*/*.[0-9]; do mandoc -Tlint -W warning $$m || exit 1; done
	@echo "man pages: mandoc -Tlint clean"

# ---------------------------------------------------------------------------
# Benchmark

bench: deps
	@$(MAKE) --no-print-directory $(BUILD)/bench
	$(BUILD)/bench

$(BUILD)/bench: tools/bench.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(WARN) -Iinclude -Isrc $(SAN_FLAGS) $(CFLAGS) $< -o $@ $(LIB_A) $(LAPACK_LIBS) -lm -lpthread

# ---------------------------------------------------------------------------

install: all
	install -d $(DESTDIR)$(INCDIR) $(DESTDIR)$(LIBDIR)/pkgconfig \
	    $(DESTDIR)$(MANDIR)/man3 $(DESTDIR)$(MANDIR)/man1
	install -m 644 include/dltcal.h $(DESTDIR)$(INCDIR)/
	install -m 644 $(LIB_A) $(DESTDIR)$(LIBDIR)/
	install -m 755 $(LIB_SO) $(DESTDIR)$(LIBDIR)/
	ln -sf libdltcal.so.$(VERSION) $(DESTDIR)$(LIBDIR)/libdltcal.so.$(MAJOR)
	ln -sf libdltcal.so.$(MAJOR) $(DESTDIR)$(LIBDIR)/libdltcal.so
	install -m 644 $(BUILD)/dltcal.pc $(DESTDIR)$(LIBDIR)/pkgconfig/
	install -m 644 man/man3/*.3 $(DESTDIR)$(MANDIR)/man3/

clean:
	rm -rf build

# ---------------------------------------------------------------------------
# The demo: the main job on built-in data.

.PHONY: demo
demo: deps
	@$(MAKE) --no-print-directory $(BUILD)/demo_core
	@$(BUILD)/demo_core

$(BUILD)/demo_core: tools/demo_core.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(WARN) -Iinclude $(SAN_FLAGS) $(CFLAGS) $< -o $@ $(LIB_A) $(CORE_LIBS) -lm
