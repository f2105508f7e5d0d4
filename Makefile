# zednik - one Makefile: the core library, the tools, the tests, the
# benchmarks, install. `make test` and `make demo` set a fresh machine up
# (tools/scripts/install-deps.sh) before building.

PREFIX ?= /usr/local
CC ?= cc
CXX ?= g++
# the build folder: `make B=DIR` builds elsewhere (a second compiler, a
# scratch build)
B := build
# `make` alone builds everything (rules defined by the component loops
# below come before `all:`)
.DEFAULT_GOAL := all

# Flags. The project's required ones are the ZK_* variables, on every
# line before the user's CPPFLAGS, CFLAGS, CXXFLAGS, LDFLAGS and LDLIBS
# (GNU's and Debian's convention: `make CFLAGS=-O0` or `make CPPFLAGS=-DX`
# adds to them, never replaces them). The user's CFLAGS and CXXFLAGS
# default to $(OPT) -g, OPT to -O2 (`make OPT=-O3` changes only that).
# Every build a user gets (make, make install, make deb, make bench) has
# -DNDEBUG: the library's assert()s are compiled out there; the tests link
# $(LIB_CHECK), the same sources without it (the fuzz and sanitizer builds
# have no NDEBUG either).
OPT ?= -O2
CFLAGS ?= $(OPT) -g
CXXFLAGS ?= $(OPT) -g
ZK_CPPFLAGS = -Iinclude -D_DEFAULT_SOURCE -I$(LCMGEN_C)
ZK_NDEBUG := -DNDEBUG
ZK_CFLAGS := -std=c11 -Wall -Wextra -Werror -MMD -MP
ZK_CXXFLAGS := -std=c++14 -Wall -Wextra -Werror -MMD -MP -isystem /usr/include/eigen3
ZK_LDLIBS := -lm
# a C object of ours: the required flags, then the user's (so `make
# CPPFLAGS=-UNDEBUG` is a user build with the asserts); the tests' objects
# and $(LIB_CHECK)'s have no NDEBUG
ZK_COMPILE = $(CC) $(ZK_CPPFLAGS) $(ZK_NDEBUG) $(CPPFLAGS) $(ZK_CFLAGS) $(CFLAGS)
ZK_COMPILE_CHECK = $(CC) $(ZK_CPPFLAGS) $(CPPFLAGS) $(ZK_CFLAGS) $(CFLAGS)

# LCM message types: C and Python generated at build time by Debian's
# lcm-gen (the one matching liblcm; PyPI's lcm wheel brings a newer one).
LCM_GEN := /usr/bin/lcm-gen
LCM_TYPES := $(wildcard lcmtypes/*.lcm)
LCMGEN_C := $(B)/lcmgen/c
LCMGEN_SRC := $(LCM_TYPES:lcmtypes/%.lcm=$(LCMGEN_C)/%.c)
LCMGEN_HDR := $(LCMGEN_SRC:.c=.h)
LCMGEN_OBJ := $(LCM_TYPES:lcmtypes/%.lcm=$(B)/obj/lcmgen/%.o)
# the sources that include lcm-gen's headers, directly or through ours:
# only their objects wait for lcm-gen (order-only; once built, their .d
# files name the headers, which the stamp rule below remakes)
LCM_USERS := $(shell tools/scripts/lcm-users.sh)

LIB_SRC := $(wildcard src/*.c)
LIB_OBJ := $(LIB_SRC:src/%.c=$(B)/obj/src/%.o)
LIB := $(B)/lib/libzednik.a
# the tests' library: the same sources without NDEBUG, so the asserts run
LIB_CHECK_OBJ := $(LIB_SRC:src/%.c=$(B)/obj-check/src/%.o)
LIB_CHECK := $(B)/lib/libzednik-check.a

# tools/ has one folder per component (each with a README). A component's
# code is a static archive, so a program pulls in only the objects it uses;
# files named zk_*.c are `zk` subcommands and go into the zk binary. Each
# program names the libraries of the components it links, no more (zkd has
# no SuiteSparse, LAPACK or libccd). The components are the folders with C
# code but the programs' own (zk, bench; zkd's archive is below); programs
# link their archives as one group (-Wl,--start-group), so no link order
# is kept by hand.
TOOLS_INC := -iquote tools
comp_src = $(filter-out tools/$(1)/zk_%.c,$(wildcard tools/$(1)/*.c))
comp_lib = $(B)/lib/libzk_$(1).a
PROGRAM_DIRS := zk bench zkd
COMPONENTS := $(filter-out $(PROGRAM_DIRS),$(patsubst tools/%/,%,$(sort $(dir $(wildcard tools/*/*.c)))))
$(foreach c,$(COMPONENTS),$(eval $(call comp_lib,$(c)): \
  $(patsubst tools/%.c,$(B)/obj/tools/%.o,$(call comp_src,$(c)))))
COMMON_A := $(call comp_lib,common)
LCM_A := $(call comp_lib,lcm) $(LCMGEN_OBJ)
CALIB_A := $(call comp_lib,calib)
# zkd's request handling (all of tools/zkd/ but main) is an archive too, so
# tests/test_zkd.c drives it in-process
ZKD_LIB_SRC := $(filter-out tools/zkd/zkd.c,$(wildcard tools/zkd/*.c))
ZKD_A := $(call comp_lib,zkd)
$(ZKD_A): $(patsubst tools/%.c,$(B)/obj/tools/%.o,$(ZKD_LIB_SRC))
WALL_A := $(call comp_lib,wall)
# the shipped section-8 job (jobs/section8.json) embedded in the jobs
# archive as a C string, so `zk wall` needs no file at run time
JOBS_A := $(call comp_lib,jobs)
JOB_EMBED := $(B)/gen/jobs_section8.c
$(JOBS_A): $(B)/obj/gen/jobs_section8.o
$(JOB_EMBED): jobs/section8.json
	@mkdir -p $(@D)
	{ echo '/* generated from jobs/section8.json by the Makefile */'; echo '#include "jobs/job.h"'; \
	  echo 'const char zk_job_section8_json[] ='; \
	  sed -e 's/\\/\\\\/g' -e 's/"/\\"/g' -e 's/^/"/' -e 's/$$/\\n"/' $<; echo ';'; } > $@
$(B)/obj/gen/%.o: $(B)/gen/%.c
	@mkdir -p $(@D)
	$(ZK_COMPILE) $(TOOLS_INC) -c $< -o $@
JSON_LIBS := -ljansson
LCM_LIBS := -llcm
CALIB_LIBS := -lspqr -lcholmod -lsuitesparseconfig -lccd
# systemd's sd_notify (readiness, watchdog): zkd.c only, not the archives
ZKD_LIBS := -lsystemd

ZK_OBJ := $(patsubst tools/%.c,$(B)/obj/tools/%.o,$(wildcard tools/zk/*.c tools/*/zk_*.c))
ZKD_OBJ := $(B)/obj/tools/zkd/zkd.o
BENCH_OBJ := $(patsubst tools/%.c,$(B)/obj/tools/%.o,$(wildcard tools/bench/*.c))
BINS := $(B)/bin/zk $(B)/bin/zkd $(B)/bin/zk-bench

TEST_SRC := $(wildcard tests/test_*.c)
TESTS := $(TEST_SRC:tests/%.c=$(B)/tests/%)
# the Eigen oracles (tests only, C++): FK, Jacobian and IK against the
# tests' own kinematics (tests/opw_ref.cpp)
ORACLE := $(B)/tests/oracle_eigen $(B)/tests/oracle_opw

.PHONY: all lib tools tests test test-deep bench demo install clean deps fuzz sanitize
# keep the objects the pattern rules chain through
.SECONDARY:
all: lib tools

deps:
	@tools/scripts/install-deps.sh

lib: $(LIB)
tools: $(BINS)
tests: $(TESTS) $(ORACLE)

$(B)/obj/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(ZK_COMPILE) -c $< -o $@
$(B)/obj-check/src/%.o: src/%.c
	@mkdir -p $(@D)
	$(ZK_COMPILE_CHECK) -c $< -o $@

$(LCMGEN_C)/.stamp: $(LCM_TYPES)
	@mkdir -p $(LCMGEN_C) $(B)/lcmgen/python
	@$(LCM_GEN) --version | grep -q '1\.3\.1' || { echo "need Debian's lcm-gen 1.3.1 at $(LCM_GEN)"; exit 1; }
	$(LCM_GEN) -c --c-cpath $(LCMGEN_C) --c-hpath $(LCMGEN_C) $(LCM_TYPES)
	$(LCM_GEN) -p --ppath $(B)/lcmgen/python $(LCM_TYPES)
	@touch $@
	@touch -r $@ $(LCMGEN_SRC) $(LCMGEN_HDR)
# the empty recipe makes make look at the regenerated files again (without
# it a changed .lcm left the old objects in place); the headers too, as the
# objects' .d files name them. The generated files take the stamp's time
# (touch -r above), so a finished build is up to date (make -q, make -n)
$(LCMGEN_SRC) $(LCMGEN_HDR): $(LCMGEN_C)/.stamp ;

# The LCM wire layout (issue 22, item 1): tools/lcm/gen/lcm_wire_gen.c reads
# lcmtypes/ and writes the layout tables the prechecks walk
# (tools/lcm/lcm_wire.c) beside lcm-gen's headers, as a prerequisite of
# lcm-gen's stamp: whatever waits for lcm-gen waits for it, and a changed
# .lcm or generator regenerates both.
LCM_WIRE_GEN := $(B)/gen/lcm_wire_gen
LCM_WIRE_H := $(LCMGEN_C)/lcm_wire_layout.h
# it runs on the build machine: BUILD_CC and BUILD_CFLAGS (a cross build
# sets them; by default the compiler and flags of everything else)
BUILD_CC ?= $(CC)
BUILD_CFLAGS ?= $(CFLAGS)
$(LCM_WIRE_GEN): tools/lcm/gen/lcm_wire_gen.c
	@mkdir -p $(@D)
	$(BUILD_CC) -std=c11 -Wall -Wextra -Werror $(BUILD_CFLAGS) $< -o $@
$(LCM_WIRE_H): $(LCM_WIRE_GEN) $(LCM_TYPES)
	@mkdir -p $(@D)
	$(LCM_WIRE_GEN) $(LCM_TYPES) > $@.tmp && mv $@.tmp $@
$(LCMGEN_C)/.stamp: $(LCM_WIRE_H)

# lcm-gen's C is not ours: no warnings (-w, so no -Werror either), the
# user's CFLAGS (default -O2 -g)
$(B)/obj/lcmgen/%.o: $(LCMGEN_C)/%.c
	@mkdir -p $(@D)
	$(CC) $(ZK_CPPFLAGS) $(ZK_NDEBUG) $(CPPFLAGS) -std=c11 $(CFLAGS) -w -c $< -o $@

$(B)/obj/tools/%.o: tools/%.c
	@mkdir -p $(@D)
	$(ZK_COMPILE) $(TOOLS_INC) -c $< -o $@

# the tests' own objects: no NDEBUG (test builds)
$(B)/obj/tests/%.o: tests/%.c
	@mkdir -p $(@D)
	$(ZK_COMPILE_CHECK) $(TOOLS_INC) -c $< -o $@

$(B)/obj/tests/%.o: tests/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(ZK_CPPFLAGS) $(CPPFLAGS) $(ZK_CXXFLAGS) $(CXXFLAGS) -c $< -o $@

# only the objects of sources that include lcm-gen's headers wait for it
$(patsubst %.c,$(B)/obj/%.o,$(LCM_USERS)): | $(LCMGEN_C)/.stamp

$(LIB): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^
$(LIB_CHECK): $(LIB_CHECK_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

$(B)/lib/libzk_%.a:
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

ALL_A := $(foreach c,$(COMPONENTS),$(call comp_lib,$(c))) $(LCMGEN_OBJ) $(ZKD_A) $(LIB)
ALL_LIBS := $(JSON_LIBS) $(LCM_LIBS) $(CALIB_LIBS)
# a link: the objects, then the archives as one group (any order)
ZK_LINK = $(CC) $(LDFLAGS) $(filter %.o,$^) -Wl,--start-group $(filter %.a,$^) -Wl,--end-group
$(B)/bin/zk: $(ZK_OBJ) $(ALL_A)
	@mkdir -p $(@D)
	$(ZK_LINK) $(ALL_LIBS) $(LDLIBS) $(ZK_LDLIBS) -o $@

$(B)/bin/zkd: $(ZKD_OBJ) $(ZKD_A) $(LCM_A) $(COMMON_A) $(LIB)
	@mkdir -p $(@D)
	$(ZK_LINK) $(LCM_LIBS) $(ZKD_LIBS) $(LDLIBS) $(ZK_LDLIBS) -o $@

$(B)/bin/zk-bench: $(BENCH_OBJ) $(ALL_A)
	@mkdir -p $(@D)
	$(ZK_LINK) $(ALL_LIBS) $(LDLIBS) $(ZK_LDLIBS) -o $@

# Library tests link the library alone (and cmocka); tests of tool code
# link the components (all archives: the linker takes what each test uses)
# and their system libraries. A library test is one that includes no
# header of tools/ ("common/...", "jobs/...": the tree says which). Every
# test links $(LIB_CHECK), the library with its asserts.
TOOL_DIRS := $(patsubst tools/%/,%,$(wildcard tools/*/))
zk__empty :=
zk__alternatives = $(subst $(zk__empty) $(zk__empty),|,$(strip $(1)))
LIB_TESTS := $(patsubst tests/test_%.c,%,$(shell grep -L -E \
  '^[[:space:]]*\#[[:space:]]*include[[:space:]]*"($(call zk__alternatives,$(TOOL_DIRS)))/' $(TEST_SRC)))
TEST_A := $(filter-out $(LIB),$(ALL_A)) $(LIB_CHECK)
TEST_LIBS := $(ALL_LIBS)
$(foreach t,$(LIB_TESTS),$(eval $(B)/tests/test_$(t): $(B)/obj/tests/test_$(t).o $(B)/obj/tests/testutil.o $(LIB_CHECK)))
$(foreach t,$(LIB_TESTS),$(eval $(B)/tests/test_$(t): TEST_LIBS :=))
$(foreach t,$(filter-out $(LIB_TESTS),$(TEST_SRC:tests/test_%.c=%)),$(eval \
  $(B)/tests/test_$(t): $(B)/obj/tests/test_$(t).o $(B)/obj/tests/testutil.o $(TEST_A)))
$(B)/tests/test_%:
	@mkdir -p $(@D)
	$(ZK_LINK) -lcmocka $(TEST_LIBS) $(LDLIBS) $(ZK_LDLIBS) -o $@

$(B)/tests/oracle_%: $(B)/obj/tests/oracle_%.o $(B)/obj/tests/opw_ref.o $(B)/obj/tests/testutil.o $(LIB_CHECK)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS) $^ -lcmocka $(LDLIBS) $(ZK_LDLIBS) -o $@

# The libFuzzer target: core and JSON sources rebuilt with clang's
# sanitizers (tests/fuzz_request.c says how to run it longer); no NDEBUG,
# so the library's asserts run.
FUZZ := $(B)/fuzz/fuzz_request $(B)/fuzz/fuzz_lcm $(B)/fuzz/fuzz_calib
FUZZ_CC = clang -std=c11 -O1 -g -D_DEFAULT_SOURCE -Iinclude -iquote tools -I$(LCMGEN_C) \
  -Wall -Wextra -Werror -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_OBJ_CC = clang -std=c11 -O1 -g -I$(LCMGEN_C) -w -fsanitize=fuzzer-no-link,address,undefined \
  -fno-sanitize-recover=all
# the fuzz builds' flags in a file that changes only with them: a flag
# change (the sanitizers' recovery, say) rebuilds every fuzz object
FUZZ_FLAGS := $(B)/fuzz/.flags
$(FUZZ_FLAGS): FORCE
	@mkdir -p $(@D)
	@echo '$(FUZZ_CC) | $(FUZZ_OBJ_CC)' | cmp -s - $@ || echo '$(FUZZ_CC) | $(FUZZ_OBJ_CC)' > $@
.PHONY: FORCE
FORCE:
FUZZ_DEPS := $(LIB_SRC) $(wildcard include/zednik/*.h src/*.h tools/*/*.h) $(LCMGEN_C)/.stamp $(FUZZ_FLAGS)
fuzz: $(FUZZ)
# the fuzz targets build the components they exercise from source with the
# sanitizers (the same object groups as the programs)
FUZZ_COMMON_SRC := $(call comp_src,common) $(LIB_SRC)
$(B)/fuzz/fuzz_request: tests/fuzz_request.c $(FUZZ_COMMON_SRC) $(FUZZ_DEPS)
	@mkdir -p $(@D)
	$(FUZZ_CC) tests/fuzz_request.c $(FUZZ_COMMON_SRC) $(JSON_LIBS) -lm -o $@
FUZZ_CALIB_SRC := $(call comp_src,calib) $(FUZZ_COMMON_SRC)
$(B)/fuzz/fuzz_calib: tests/fuzz_calib.c $(FUZZ_CALIB_SRC) $(FUZZ_DEPS)
	@mkdir -p $(@D)
	$(FUZZ_CC) tests/fuzz_calib.c $(FUZZ_CALIB_SRC) $(JSON_LIBS) $(CALIB_LIBS) -lm -o $@
# lcm-gen's C is not ours: built with the sanitizers but without -Werror;
# no sanitizer report is recoverable (check_fuzz.sh also halts on the
# first), so a report in the generated decoder fails the run
FUZZ_LCMGEN_OBJ := $(LCM_TYPES:lcmtypes/%.lcm=$(B)/fuzz/obj/%.o)
$(B)/fuzz/obj/%.o: $(LCMGEN_C)/%.c $(FUZZ_FLAGS)
	@mkdir -p $(@D)
	$(FUZZ_OBJ_CC) -c $< -o $@
FUZZ_LCM_SRC := $(call comp_src,lcm) $(FUZZ_COMMON_SRC)
$(B)/fuzz/fuzz_lcm: tests/fuzz_lcm.c $(FUZZ_LCM_SRC) $(FUZZ_DEPS) $(FUZZ_LCMGEN_OBJ)
	@mkdir -p $(@D)
	$(FUZZ_CC) tests/fuzz_lcm.c $(FUZZ_LCM_SRC) $(FUZZ_LCMGEN_OBJ) $(JSON_LIBS) $(LCM_LIBS) -lm -o $@

# The unit tests again under clang's ASan and UBSan (CI runs it after make
# test): every source compiled once with clang (-Werror, so clang's
# warnings count too; no NDEBUG), one archive, a link per test. Its closing line is
# "sanitize: ...", not the "N passed, N failed" of make test.
SAN_CC = clang -std=c11 -O1 -g -D_DEFAULT_SOURCE -Iinclude -iquote tools -I$(LCMGEN_C) \
  -fsanitize=address,undefined -fno-sanitize-recover=undefined
SAN_TESTS := $(TEST_SRC:tests/%.c=$(B)/san/%)
SAN_SRC := tests/testutil.c $(foreach c,$(COMPONENTS),$(call comp_src,$(c))) $(JOB_EMBED) $(ZKD_LIB_SRC) $(LIB_SRC)
SAN_A := $(B)/san/libzk_san.a
$(B)/san/obj/%.o: %.c
	@mkdir -p $(@D)
	$(SAN_CC) -Wall -Wextra -Werror -MMD -MP -c $< -o $@
$(patsubst %.c,$(B)/san/obj/%.o,$(LCM_USERS)): | $(LCMGEN_C)/.stamp
# lcm-gen's C is not ours: no -Werror
$(B)/san/obj/lcmgen/%.o: $(LCMGEN_C)/%.c
	@mkdir -p $(@D)
	$(SAN_CC) -w -c $< -o $@
$(SAN_A): $(SAN_SRC:%.c=$(B)/san/obj/%.o) $(LCM_TYPES:lcmtypes/%.lcm=$(B)/san/obj/lcmgen/%.o)
	rm -f $@
	ar rcs $@ $^
$(B)/san/test_%: $(B)/san/obj/tests/test_%.o $(SAN_A)
	$(SAN_CC) $^ -lcmocka $(ALL_LIBS) -lm -o $@
sanitize: $(SAN_TESTS)
	@fail=0; for t in $(SAN_TESTS); do \
	  if $$t > $$t.log 2>&1; then :; else \
	    echo "FAIL: $$t (exit $$?; $$t.log):"; tail -30 $$t.log | sed 's/^/    /'; fail=$$((fail + 1)); fi; \
	  done; \
	  echo "sanitize: $(words $(SAN_TESTS)) test executables under clang ASan + UBSan, $$fail failed"; \
	  [ $$fail -eq 0 ]

# make test: every suite once (each cmocka executable and the oracle under
# valgrind and natively, the shell checks, the CLI checks' zk commands
# under valgrind, the bounded fuzz run), one suite per CPU at a time; make
# test-deep: the heavy reruns (tests/run-tests.sh says which). Each closes
# with "N passed, N failed" and exits non-zero on any failure.
# The set-up step runs for test, test-deep, demo and deps only, before a
# recursive make builds (a fresh machine has no compiler or libraries yet);
# plain builds (all, lib, bench, ...) never call apt or pip. One build for
# every pass (make deb's pages and model too, so no check builds them while
# another runs), one job per CPU unless the caller gave -j.
TEST_BUILD = $(MAKE) --no-print-directory $(if $(filter -j%,$(MAKEFLAGS)),,-j$(shell nproc)) \
  all tests fuzz $(NOMINAL_MODEL) $(MANPAGES)
test: deps
	@$(TEST_BUILD)
	@tests/run-tests.sh $(B)
test-deep: deps
	@$(TEST_BUILD)
	@tests/run-tests.sh $(B) deep

bench: $(B)/bin/zk-bench $(B)/bin/zk $(B)/bin/zkd
	$(B)/bin/zk-bench
	@tools/bench/bench-lcm.sh $(B)

# The wall study end to end: zkd in a private network namespace, zk wall
# over LCM, the summary, the plots in build/demo/.
demo: deps
	@$(MAKE) --no-print-directory all
	@tools/scripts/demo.sh $(B)

# Install, uninstall, the Debian package (tools/deb/README.md: the layout
# and how it maps to the package). DESTDIR is prepended to every path
# (staged installs, packaging); the directories are GNU-style variables.
# With PREFIX=/usr they are Debian's: /etc, the multiarch libdir,
# /lib/systemd/system, python3's dist-packages.
zk__usr = $(filter /usr,$(PREFIX))
BINDIR ?= $(PREFIX)/bin
LIBDIR ?= $(if $(zk__usr),/usr/lib/$(shell $(CC) -print-multiarch),$(PREFIX)/lib)
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
DATADIR ?= $(PREFIX)/share/zednik
DOCDIR ?= $(PREFIX)/share/doc/zednik
MANDIR ?= $(PREFIX)/share/man
SYSCONFDIR ?= $(if $(zk__usr),/etc,$(PREFIX)/etc)
UNITDIR ?= $(if $(zk__usr),/lib/systemd/system,$(PREFIX)/lib/systemd/system)
PYTHONDIR ?= $(PREFIX)/lib/python3/dist-packages
ZK_VERSION = $(shell sed -n 's/^#define ZK_VERSION "\(.*\)"/\1/p' include/zednik/zednik.h)
# lcm-gen's outputs: C as zednik_<type>.c/.h, Python as zednik/<type>.py
LCMGEN_PY := $(addprefix $(B)/lcmgen/python/zednik/,$(LCM_TYPES:lcmtypes/zednik_%.lcm=%.py) __init__.py)
JOBS := $(wildcard jobs/*.json)
# the shipped models (SPEC 12.6), found by name (--model gp225) in DATADIR/models
MODELS := $(wildcard models/*.model) models/README.md
NOMINAL_MODEL := $(B)/share/nominal.model
MANPAGES := $(B)/share/zk.1.gz $(B)/share/zkd.1.gz
# docs: the tree's name -> the installed name
INSTALL_DOCS := README.md:README.md docs/reference.md:reference.md \
  tools/deb/README.md:deployment.md tools/python/README.md:python-client.md
# Every file install copies, one entry MODE:FILE:INSTALLED-PATH each
# ($(call zk__to,MODE,FILES,DIR) makes them; the recipe iterates the list,
# uninstall removes INSTALLED), then the two files install writes with the
# paths in them; the cell's model in SYSCONFDIR is apart (installed when
# absent, removed while nominal).
zk__to = $(foreach f,$(2),$(1):$(f):$(3)/$(notdir $(f)))
INSTALL_FILES = $(call zk__to,755,$(B)/bin/zk $(B)/bin/zkd,$(BINDIR)) \
  $(call zk__to,644,$(MANPAGES),$(MANDIR)/man1) \
  $(call zk__to,644,$(LIB),$(LIBDIR)) \
  $(call zk__to,644,$(wildcard include/zednik/*.h),$(INCLUDEDIR)/zednik) \
  $(call zk__to,644,$(LCM_TYPES),$(DATADIR)/lcmtypes) \
  $(call zk__to,644,$(LCMGEN_SRC) $(LCMGEN_HDR),$(DATADIR)/c) \
  $(call zk__to,644,$(LCMGEN_PY),$(DATADIR)/python/zednik) \
  $(call zk__to,644,$(LCMGEN_PY),$(PYTHONDIR)/zednik) \
  $(call zk__to,644,tools/python/zednik_client.py,$(PYTHONDIR)) \
  $(call zk__to,644,$(NOMINAL_MODEL),$(DATADIR)) \
  $(call zk__to,644,tests/data/brick_cycle.json tests/data/calib_setup.json,$(DATADIR)/examples) \
  $(call zk__to,755,tools/wall/wall-plots.sh,$(DATADIR)/scripts) \
  $(call zk__to,644,$(JOBS),$(DATADIR)/jobs) \
  $(call zk__to,644,$(MODELS),$(DATADIR)/models) \
  $(foreach d,$(INSTALL_DOCS),644:$(firstword $(subst :, ,$(d))):$(DOCDIR)/$(lastword $(subst :, ,$(d))))
INSTALL_WRITTEN = $(PKGCONFIGDIR)/zednik.pc $(UNITDIR)/zkd.service
INSTALLED = $(foreach e,$(INSTALL_FILES),$(lastword $(subst :, ,$(e)))) $(INSTALL_WRITTEN)
INSTALL_DIRS = $(sort $(patsubst %/,%,$(dir $(INSTALLED))) $(SYSCONFDIR)/zednik)
# zednik's own directories: these and every directory between them and an
# installed file (uninstall removes them when empty, innermost first)
ZK_OWN_DIRS = $(INCLUDEDIR)/zednik $(DATADIR) $(PYTHONDIR)/zednik $(DOCDIR) $(SYSCONFDIR)/zednik
zk__up = $(if $(filter $(ZK_OWN_DIRS),$(1)),$(1),$(1) $(call zk__up,$(patsubst %/,%,$(dir $(1)))))
INSTALLED_DIRS = $(sort $(foreach d,$(filter $(ZK_OWN_DIRS) $(addsuffix /%,$(ZK_OWN_DIRS)),$(INSTALL_DIRS)),$(call zk__up,$(d))))

# the nominal model as `zk model` writes it
$(NOMINAL_MODEL): $(B)/bin/zk
	@mkdir -p $(@D)
	$(B)/bin/zk model > $@.tmp && mv $@.tmp $@

# manual pages, one per program, from --help and every zk COMMAND --help
# (tools/deb/manpage.sh: help2man; compressed as Debian wants them)
$(B)/share/%.1.gz: $(B)/bin/% tools/deb/manpage.sh tools/deb/man.h2m
	@mkdir -p $(@D)
	tools/deb/manpage.sh $< "$(MAN_NAME_$*)" > $@.roff && gzip -9n < $@.roff > $@.tmp && rm $@.roff && mv $@.tmp $@
MAN_NAME_zk := the zednik command line: kinematics, optimize, calibration, zk send
MAN_NAME_zkd := the zednik daemon: optimize requests over LCM

.PHONY: uninstall deb
install: all $(NOMINAL_MODEL) $(MANPAGES)
	install -d $(addprefix $(DESTDIR),$(INSTALL_DIRS))
	@for e in $(INSTALL_FILES); do m=$${e%%:*}; e=$${e#*:}; f=$${e%%:*}; to=$(DESTDIR)$${e#*:}; \
	  echo "install -m $$m $$f $$to"; install -m $$m "$$f" "$$to" || exit 1; done
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@LIBDIR@|$(LIBDIR)|g' -e 's|@INCLUDEDIR@|$(INCLUDEDIR)|g' \
	  -e 's|@VERSION@|$(ZK_VERSION)|g' tools/scripts/zednik.pc.in > $(DESTDIR)$(PKGCONFIGDIR)/zednik.pc
	chmod 644 $(DESTDIR)$(PKGCONFIGDIR)/zednik.pc
	sed -e 's|^ExecStart=[^ ]*/zkd |ExecStart=$(BINDIR)/zkd |' -e 's|/etc/zednik/|$(SYSCONFDIR)/zednik/|g' \
	  tools/zkd/zkd.service > $(DESTDIR)$(UNITDIR)/zkd.service
	chmod 644 $(DESTDIR)$(UNITDIR)/zkd.service
	@# the cell's model: installed when absent, never overwritten (it may
	@# be the calibrated one)
	@m=$(DESTDIR)$(SYSCONFDIR)/zednik/cell.model; \
	  if [ -e "$$m" ]; then echo "install: keeping $$m (the cell's model)"; \
	  else echo "install -m 644 $(NOMINAL_MODEL) $$m"; install -m 644 $(NOMINAL_MODEL) "$$m"; fi

uninstall:
	@# the cell's model goes only when it is still the nominal one
	@m=$(DESTDIR)$(SYSCONFDIR)/zednik/cell.model; \
	  if [ -e "$$m" ] && ! cmp -s "$$m" $(DESTDIR)$(DATADIR)/nominal.model; then \
	    echo "uninstall: keeping $$m (not the nominal model)"; else rm -f "$$m"; fi
	rm -f $(addprefix $(DESTDIR),$(INSTALLED))
	@# and what Python compiled from them (py3compile or an import as root)
	rm -rf $(DESTDIR)$(PYTHONDIR)/__pycache__/zednik_client.*.pyc $(DESTDIR)$(PYTHONDIR)/zednik/__pycache__ \
	  $(DESTDIR)$(DATADIR)/python/zednik/__pycache__
	@for d in $(addprefix $(DESTDIR),$(INSTALLED_DIRS)); do echo "$${#d} $$d"; done | sort -k1,1nr | \
	  while read -r n d; do \
	  if [ -d "$$d" ]; then rmdir "$$d" 2>/dev/null || echo "uninstall: keeping $$d (not empty)"; fi; done

# The Debian binary package, from make install PREFIX=/usr (no network)
deb: all $(NOMINAL_MODEL) $(MANPAGES)
	tools/deb/build-deb.sh $(B)

clean:
	rm -rf $(B)

-include $(shell find $(B)/obj $(B)/obj-check $(B)/san -name '*.d' 2>/dev/null)
