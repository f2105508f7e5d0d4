# zednik - one Makefile: the core library, the tools, the tests, the
# benchmarks, install. `make test` and `make demo` set a fresh machine up
# (tools/install-deps.sh) before building.

PREFIX ?= /usr/local
CC ?= cc
CXX ?= g++
OPT ?= -O2
B := build

CPPFLAGS += -Iinclude -D_DEFAULT_SOURCE
CFLAGS ?= $(OPT) -g
CFLAGS += -std=c11 -Wall -Wextra -Werror -MMD -MP
CXXFLAGS ?= $(OPT) -g
CXXFLAGS += -std=c++14 -Wall -Wextra -Werror -MMD -MP -isystem /usr/include/eigen3
LDLIBS += -lm
TOOL_LIBS := -ljansson -llcm -lspqr -lcholmod -lsuitesparseconfig -lccd

# LCM message types: C and Python generated at build time by Debian's
# lcm-gen (the one matching liblcm; PyPI's lcm wheel brings a newer one).
LCM_GEN := /usr/bin/lcm-gen
LCM_TYPES := $(wildcard lcmtypes/*.lcm)
LCMGEN_C := $(B)/lcmgen/c
LCMGEN_SRC := $(LCM_TYPES:lcmtypes/%.lcm=$(LCMGEN_C)/%.c)
LCMGEN_OBJ := $(LCM_TYPES:lcmtypes/%.lcm=$(B)/obj/lcmgen/%.o)
CPPFLAGS += -I$(LCMGEN_C)

LIB_SRC := $(wildcard src/*.c)
LIB_OBJ := $(LIB_SRC:src/%.c=$(B)/obj/src/%.o)
LIB := $(B)/lib/libzednik.a

# the calibration (SPEC 9): tools/, may allocate; SPQR and libccd
CALIB_OBJ := $(patsubst tools/%.c,$(B)/obj/tools/%.o,$(wildcard tools/calib_*.c) \
  tools/collide.c tools/poses_gen.c)
TOOL_COMMON := $(B)/obj/tools/cli.o $(B)/obj/tools/fmt.o $(B)/obj/tools/model_io.o \
  $(B)/obj/tools/json_io.o $(B)/obj/tools/lcm_conv.o $(B)/obj/tools/lcm_client.o \
  $(B)/obj/tools/json_util.o $(CALIB_OBJ) $(LCMGEN_OBJ)
ZK_OBJ := $(B)/obj/tools/zk.o $(B)/obj/tools/zk_kin.o $(B)/obj/tools/zk_opt.o \
  $(B)/obj/tools/zk_send.o $(B)/obj/tools/zk_wall.o $(B)/obj/tools/wall_gen.o \
  $(B)/obj/tools/zk_calib.o $(B)/obj/tools/zk_genposes.o
BINS := $(B)/bin/zk $(B)/bin/zkd $(B)/bin/zk-bench

TEST_SRC := $(wildcard tests/test_*.c)
TESTS := $(TEST_SRC:tests/%.c=$(B)/tests/%)
ORACLE := $(B)/tests/oracle_eigen

.PHONY: all lib tools tests test bench demo install clean deps fuzz sanitize
# keep the objects the pattern rules chain through
.SECONDARY:
all: lib tools

deps:
	@tools/install-deps.sh

lib: $(LIB)
tools: $(BINS)
tests: $(TESTS) $(ORACLE)

$(B)/obj/src/%.o: src/%.c | deps
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(LCMGEN_C)/.stamp: $(LCM_TYPES) | deps
	@mkdir -p $(LCMGEN_C) $(B)/lcmgen/python
	@$(LCM_GEN) --version | grep -q '1\.3\.1' || { echo "need Debian's lcm-gen 1.3.1 at $(LCM_GEN)"; exit 1; }
	$(LCM_GEN) -c --c-cpath $(LCMGEN_C) --c-hpath $(LCMGEN_C) $(LCM_TYPES)
	$(LCM_GEN) -p --ppath $(B)/lcmgen/python $(LCM_TYPES)
	@touch $@
$(LCMGEN_SRC): $(LCMGEN_C)/.stamp
$(B)/obj/lcmgen/%.o: $(LCMGEN_C)/%.c
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -std=c11 -O2 -g -w -c $< -o $@

$(B)/obj/tools/%.o: tools/%.c $(LCMGEN_C)/.stamp | deps
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(B)/obj/tests/%.o: tests/%.c $(LCMGEN_C)/.stamp | deps
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) -Itools $(CFLAGS) -c $< -o $@

$(B)/obj/tests/%.o: tests/%.cpp | deps
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

$(B)/bin/zk: $(ZK_OBJ) $(TOOL_COMMON) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(TOOL_LIBS) $(LDLIBS) -o $@

BENCH_OBJ := $(B)/obj/tools/zk-bench.o $(B)/obj/tools/bench.o $(B)/obj/tools/bench_kin.o \
  $(B)/obj/tools/bench_opt.o $(B)/obj/tools/bench_calib.o $(B)/obj/tools/wall_gen.o
$(B)/bin/zkd: $(B)/obj/tools/zkd.o $(TOOL_COMMON) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(TOOL_LIBS) $(LDLIBS) -o $@

$(B)/bin/zk-bench: $(BENCH_OBJ) $(TOOL_COMMON) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(TOOL_LIBS) $(LDLIBS) -o $@

$(B)/tests/test_%: $(B)/obj/tests/test_%.o $(B)/obj/tests/testutil.o $(TOOL_COMMON) \
  $(B)/obj/tools/wall_gen.o $(LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ -lcmocka $(TOOL_LIBS) $(LDLIBS) -o $@

$(ORACLE): $(B)/obj/tests/oracle_eigen.o $(B)/obj/tests/testutil.o $(LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS) $^ -lcmocka $(LDLIBS) -o $@

# The libFuzzer target: core and JSON sources rebuilt with clang's
# sanitizers (tests/fuzz_request.c says how to run it longer).
FUZZ := $(B)/fuzz/fuzz_request $(B)/fuzz/fuzz_lcm $(B)/fuzz/fuzz_calib
FUZZ_CC = clang -std=c11 -O1 -g -D_DEFAULT_SOURCE -Iinclude -Itools -I$(LCMGEN_C) \
  -Wall -Wextra -Werror -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
FUZZ_DEPS := $(LIB_SRC) $(wildcard include/zednik/*.h src/*.h tools/*.h) $(LCMGEN_C)/.stamp
fuzz: $(FUZZ)
$(B)/fuzz/fuzz_request: tests/fuzz_request.c tools/json_io.c $(FUZZ_DEPS) | deps
	@mkdir -p $(@D)
	$(FUZZ_CC) tests/fuzz_request.c tools/json_io.c $(LIB_SRC) -ljansson -lm -o $@
# lcm-gen's C is not ours: built with the sanitizers but without -Werror
FUZZ_CALIB_SRC := tools/calib_csv.c tools/calib_filter.c tools/calib_setup.c tools/json_util.c \
  tools/fmt.c tools/poses_gen.c tools/collide.c
$(B)/fuzz/fuzz_calib: tests/fuzz_calib.c $(FUZZ_CALIB_SRC) $(FUZZ_DEPS) | deps
	@mkdir -p $(@D)
	$(FUZZ_CC) tests/fuzz_calib.c $(FUZZ_CALIB_SRC) $(LIB_SRC) -ljansson -lccd -lm -o $@
FUZZ_LCMGEN_OBJ := $(LCM_TYPES:lcmtypes/%.lcm=$(B)/fuzz/obj/%.o)
$(B)/fuzz/obj/%.o: $(LCMGEN_C)/%.c
	@mkdir -p $(@D)
	clang -std=c11 -O1 -g -I$(LCMGEN_C) -w -fsanitize=fuzzer-no-link,address,undefined -c $< -o $@
$(B)/fuzz/fuzz_lcm: tests/fuzz_lcm.c tools/lcm_conv.c tools/json_io.c $(FUZZ_DEPS) $(FUZZ_LCMGEN_OBJ) | deps
	@mkdir -p $(@D)
	$(FUZZ_CC) tests/fuzz_lcm.c tools/lcm_conv.c tools/json_io.c $(FUZZ_LCMGEN_OBJ) $(LIB_SRC) \
	  -ljansson -llcm -lm -o $@

# The unit tests again under clang's ASan and UBSan (by hand; make test
# already runs them under valgrind).
SAN_TESTS := $(TEST_SRC:tests/%.c=$(B)/san/%)
SAN_SRC := tests/testutil.c tools/cli.c tools/fmt.c tools/model_io.c tools/json_io.c tools/wall_gen.c \
  tools/lcm_conv.c tools/json_util.c $(CALIB_OBJ:$(B)/obj/tools/%.o=tools/%.c) $(LIB_SRC)
$(B)/san/test_%: tests/test_%.c $(SAN_SRC) $(LCMGEN_C)/.stamp | deps
	@mkdir -p $(@D)
	clang -std=c11 -O1 -g -D_DEFAULT_SOURCE -Iinclude -Itools -I$(LCMGEN_C) \
	  -fsanitize=address,undefined -fno-sanitize-recover=undefined $< $(SAN_SRC) $(LCMGEN_SRC) \
	  -lcmocka $(TOOL_LIBS) -lm -o $@
sanitize: $(SAN_TESTS)
	@fail=0; for t in $(SAN_TESTS); do $$t > $$t.log 2>&1 || { echo "FAIL: $$t (see $$t.log)"; fail=1; }; done; \
	  [ $$fail -eq 0 ] && echo "sanitize: $(words $(SAN_TESTS)) test executables clean under ASan + UBSan"

# Every cmocka executable under valgrind, the shell checks (the bounded fuzz
# run among them), the oracle; one closing line "N passed, N failed";
# non-zero exit on any failure.
test: all tests fuzz
	@tests/run-tests.sh $(B)

bench: $(B)/bin/zk-bench $(B)/bin/zk $(B)/bin/zkd
	$(B)/bin/zk-bench
	@tools/bench-lcm.sh $(B)

# The wall study end to end: zkd in a private network namespace, zk wall
# over LCM, the summary, the plots in build/demo/.
demo: all
	@tools/demo.sh $(B)

install: all
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/zednik \
	  $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/zednik/*.h $(DESTDIR)$(PREFIX)/include/zednik/
	install -m 755 $(B)/bin/zk $(B)/bin/zkd $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|g' tools/zednik.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/zednik.pc

clean:
	rm -rf $(B)

-include $(shell find $(B)/obj -name '*.d' 2>/dev/null)
