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
TOOL_LIBS := -ljansson

LIB_SRC := $(wildcard src/*.c)
LIB_OBJ := $(LIB_SRC:src/%.c=$(B)/obj/src/%.o)
LIB := $(B)/lib/libzednik.a

TOOL_COMMON := $(B)/obj/tools/cli.o $(B)/obj/tools/fmt.o $(B)/obj/tools/model_io.o \
  $(B)/obj/tools/json_io.o
ZK_OBJ := $(B)/obj/tools/zk.o $(B)/obj/tools/zk_kin.o $(B)/obj/tools/zk_opt.o
BINS := $(B)/bin/zk $(B)/bin/zk-bench

TEST_SRC := $(wildcard tests/test_*.c)
TESTS := $(TEST_SRC:tests/%.c=$(B)/tests/%)
ORACLE := $(B)/tests/oracle_eigen

.PHONY: all lib tools tests test bench demo install clean deps fuzz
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

$(B)/obj/tools/%.o: tools/%.c | deps
	@mkdir -p $(@D)
	$(CC) $(CPPFLAGS) $(CFLAGS) -c $< -o $@

$(B)/obj/tests/%.o: tests/%.c | deps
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
  $(B)/obj/tools/bench_opt.o $(B)/obj/tools/wall_gen.o
$(B)/bin/zk-bench: $(BENCH_OBJ) $(LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ $(LDLIBS) -o $@

$(B)/tests/test_%: $(B)/obj/tests/test_%.o $(B)/obj/tests/testutil.o $(TOOL_COMMON) \
  $(B)/obj/tools/wall_gen.o $(LIB)
	@mkdir -p $(@D)
	$(CC) $(LDFLAGS) $^ -lcmocka $(TOOL_LIBS) $(LDLIBS) -o $@

$(ORACLE): $(B)/obj/tests/oracle_eigen.o $(B)/obj/tests/testutil.o $(LIB)
	@mkdir -p $(@D)
	$(CXX) $(LDFLAGS) $^ -lcmocka $(LDLIBS) -o $@

# The libFuzzer target: core and JSON sources rebuilt with clang's
# sanitizers (tests/fuzz_request.c says how to run it longer).
FUZZ := $(B)/fuzz/fuzz_request
FUZZ_SRC := tests/fuzz_request.c tools/json_io.c $(LIB_SRC)
fuzz: $(FUZZ)
$(FUZZ): $(FUZZ_SRC) $(wildcard include/zednik/*.h src/*.h tools/*.h) | deps
	@mkdir -p $(@D)
	clang -std=c11 -O1 -g -D_DEFAULT_SOURCE -Iinclude -Itools -Wall -Wextra -Werror \
	  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
	  $(FUZZ_SRC) -ljansson -lm -o $@

# Every cmocka executable under valgrind, the shell checks (the bounded fuzz
# run among them), the oracle; one closing line "N passed, N failed";
# non-zero exit on any failure.
test: all tests fuzz
	@tests/run-tests.sh $(B)

bench: $(B)/bin/zk-bench
	$(B)/bin/zk-bench

# The wall study demo arrives with issue 5; until then a kinematics tour.
demo: all
	@echo "zk fk 0 0 0 0 0 0 0    (tool0 at q = 0)"; $(B)/bin/zk fk 0 0 0 0 0 0 0
	@echo "zk ik 2.14 0 2.556 0 0.7071 0 0.7071 0  (q = 0 back from its pose)"; \
	  $(B)/bin/zk ik 2.14 0 2.556 0 0.7071 0 0.7071 0 | head -3
	@echo "zk cond 0 0 0.3 0.2 0.1 0.5 0.1"; $(B)/bin/zk cond 0 0 0.3 0.2 0.1 0.5 0.1

install: all
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/zednik \
	  $(DESTDIR)$(PREFIX)/bin
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	install -m 644 include/zednik/*.h $(DESTDIR)$(PREFIX)/include/zednik/
	install -m 755 $(B)/bin/zk $(DESTDIR)$(PREFIX)/bin/
	sed -e 's|@PREFIX@|$(PREFIX)|g' tools/zednik.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/zednik.pc

clean:
	rm -rf $(B)

-include $(shell find $(B)/obj -name '*.d' 2>/dev/null)
