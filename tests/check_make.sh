#!/usr/bin/env bash
# tests/check_make.sh BUILD - the Makefile's flags (README, "Building"):
# the user's CFLAGS, CPPFLAGS, CXXFLAGS, LDFLAGS and LDLIBS add to the
# project's required ones (ZK_CFLAGS, ZK_CPPFLAGS, ...), never replace
# them. `make CFLAGS=-O0` and `make CPPFLAGS=-DX` each build one library
# object and one tool object in a scratch build folder (make B=DIR), and
# their compile lines keep -std=c11 -Wall -Wextra -Werror -MMD -MP
# -Iinclude and -DNDEBUG beside the user's flag; the C++ and link lines
# likewise (make -n). The scratch builds also show that an object whose
# source includes none of lcm-gen's headers does not wait for lcm-gen,
# while one that does runs it first, and (in BUILD, if built) that a
# changed .lcm recompiles only the objects that include its headers. A few
# seconds.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh
# the caller's make and flags stay out (make test runs this from a recipe)
unset MAKEFLAGS MFLAGS MAKELEVEL CFLAGS CPPFLAGS CXXFLAGS LDFLAGS LDLIBS OPT
mk() { make --no-print-directory "$@"; }

# has LINE WORD...: every WORD is a word of LINE
has() {
    local line=" $1 " w
    shift
    for w in "$@"; do case $line in *" $w "*) ;; *) return 1 ;; esac; done
}
# line LOG FILE: the compile line of FILE in LOG (make's echo)
line() { grep -E "^(cc|g\+\+|c\+\+|clang)[^ ]* .* -c $2 " "$1" | head -1; }
REQ_C="-std=c11 -Wall -Wextra -Werror -MMD -MP -Iinclude -D_DEFAULT_SOURCE"

# the check can fail: the required flags dropped (as `make CFLAGS=-O0`
# did before they had variables of their own) are seen
mk -n -B B="$tmp/self" ZK_CFLAGS= CFLAGS=-O0 "$tmp/self/obj/src/fk.o" > "$tmp/self.log" 2>&1
l=$(line "$tmp/self.log" src/fk.c)
if [ -n "$l" ] && ! has "$l" $REQ_C; then ok "self-check: a compile line without the required flags is flagged"
else no "self-check: the compile line without ZK_CFLAGS passed or was not found: $l"; fi

# case NAME VAR=VALUE FLAG DEFAULT-CFLAGS...: the two objects built with
# VAR=VALUE; both lines have the required flags, FLAG and the rest
case_build() {
    local name=$1 var=$2 flag=$3 b=$tmp/$1
    shift 3
    mk B="$b" "$var" "$b/obj/src/fk.o" "$b/obj/tools/zk/zk_kin.o" > "$b.log" 2>&1
    local rc=$? f l
    if [ "$rc" -ne 0 ] || [ ! -s "$b/obj/src/fk.o" ] || [ ! -s "$b/obj/tools/zk/zk_kin.o" ]; then
        no "make $var: the library and tool objects did not build (exit $rc): $(tail -3 "$b.log")"
        return
    fi
    for f in src/fk.c tools/zk/zk_kin.c; do
        l=$(line "$b.log" "$f")
        if has "$l" $REQ_C -DNDEBUG "$flag" "$@"; then
            ok "make $var: $f built with $flag and the required flags ($REQ_C -DNDEBUG)"
        else
            no "make $var: $f's compile line lacks a required flag or $flag: $l"
        fi
    done
    has "$(line "$b.log" tools/zk/zk_kin.c)" -iquote tools ||
        no "make $var: the tool object's line lost -iquote tools"
    # zk fk's object includes no lcm-gen header: lcm-gen did not run
    if grep -q 'lcm-gen' "$b.log" || [ -e "$b/lcmgen" ]; then
        no "make $var: building zk_kin.o (zk fk) ran lcm-gen"
    else
        ok "make $var: zk fk's object (zk_kin.o) did not wait for lcm-gen"
    fi
}
case_build o0 CFLAGS=-O0 -O0
grep -qE -- ' -O2( |$)' "$tmp/o0.log" && no "make CFLAGS=-O0: -O2 is still on a line: $(grep -m1 -- -O2 "$tmp/o0.log")"
case_build dx CPPFLAGS=-DX -DX -O2 -g

# an object whose source includes lcm-gen's headers (through lcm_conv.h)
# waits for it: make -n in a scratch folder runs lcm-gen first
mk -n B="$tmp/lcm" "$tmp/lcm/obj/tools/lcm/lcm_conv.o" > "$tmp/lcm.log" 2>&1
first=$(grep -nE 'lcm-gen .*-c ' "$tmp/lcm.log" | head -1 | cut -d: -f1)
cc_at=$(grep -nE -- '-c tools/lcm/lcm_conv.c ' "$tmp/lcm.log" | head -1 | cut -d: -f1)
if [ -n "$first" ] && [ -n "$cc_at" ] && [ "$first" -lt "$cc_at" ]; then
    ok "lcm_conv.o (includes lcm-gen's headers) runs lcm-gen before its compile"
else
    no "lcm_conv.o's build: lcm-gen at line ${first:-none}, the compile at ${cc_at:-none}"
fi

# in BUILD (built: the objects' .d files name the headers they include),
# a changed .lcm recompiles lcm_conv.o and not zk_kin.o (make -n -W)
B=${1:-build}
if [ -e "$B/obj/tools/lcm/lcm_conv.d" ] && [ -e "$B/obj/tools/zk/zk_kin.d" ]; then
    mk -n -W lcmtypes/zednik_status_t.lcm B="$B" "$B/obj/tools/lcm/lcm_conv.o" "$B/obj/tools/zk/zk_kin.o" \
        > "$tmp/w.log" 2>&1
    if grep -q -- '-c tools/lcm/lcm_conv.c ' "$tmp/w.log" && ! grep -q -- '-c tools/zk/zk_kin.c ' "$tmp/w.log"; then
        ok "a changed .lcm rebuilds lcm_conv.o, not zk_kin.o ($B's .d files)"
    else
        no "a changed .lcm: $(grep -c -- ' -c ' "$tmp/w.log") compiles: $(grep -o -- '-c [^ ]*' "$tmp/w.log" | tr '\n' ' ')"
    fi
    # and with nothing changed, nothing: the generated files are not newer
    # than lcm-gen's stamp (else the line above would pass on any build)
    mk -n B="$B" "$B/obj/tools/lcm/lcm_conv.o" "$B/obj/tools/zk/zk_kin.o" > "$tmp/w0.log" 2>&1
    if ! grep -q -- ' -c ' "$tmp/w0.log"; then
        ok "a built tree with no .lcm changed recompiles nothing (lcm-gen's files not newer than its stamp)"
    else
        no "nothing changed, yet: $(grep -o -- '-c [^ ]*' "$tmp/w0.log" | tr '\n' ' ')"
    fi
else
    no "$B is not built (no .d files of lcm_conv.o and zk_kin.o): run make first"
fi

# C++, the link, and the tests' builds (make -n: nothing runs)
mk -n -B B="$tmp/n" CXXFLAGS=-O0 "$tmp/n/obj/tests/opw_ref.o" > "$tmp/cxx.log" 2>&1
has "$(line "$tmp/cxx.log" tests/opw_ref.cpp)" -std=c++14 -Wall -Wextra -Werror -MMD -MP -Iinclude -O0 &&
    ok "make CXXFLAGS=-O0: the oracle's C++ keeps -std=c++14 -Werror -Iinclude" ||
    no "make CXXFLAGS=-O0: $(line "$tmp/cxx.log" tests/opw_ref.cpp)"
mk -n -B B="$tmp/n" LDFLAGS=-Wl,-O1 LDLIBS=-lrt "$tmp/n/bin/zkd" > "$tmp/ld.log" 2>&1
l=$(grep -E -- "-o $tmp/n/bin/zkd\$" "$tmp/ld.log")
has "$l" -Wl,-O1 -lrt -lm -llcm &&
    ok "make LDFLAGS=-Wl,-O1 LDLIBS=-lrt: zkd's link keeps -lm and -llcm" || no "zkd's link line: $l"
mk -n -B B="$tmp/n" "$tmp/n/obj-check/src/fk.o" "$tmp/n/obj/tests/test_fk.o" > "$tmp/t.log" 2>&1
lc=$(line "$tmp/t.log" src/fk.c)
lt=$(line "$tmp/t.log" tests/test_fk.c)
if has "$lc" $REQ_C && has "$lt" $REQ_C && ! has "$lc" -DNDEBUG && ! has "$lt" -DNDEBUG; then
    ok "the tests' library (obj-check) and test objects: the required flags, no NDEBUG"
else
    no "the tests' builds: library '$lc', test '$lt'"
fi
[ "$fails" -eq 0 ]
