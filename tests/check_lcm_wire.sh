#!/usr/bin/env bash
# tests/check_lcm_wire.sh BUILD - the prechecks' wire layout follows the
# schema (issue 22, item 1): a scratch copy of lcmtypes/ gets two more
# request fields (an int32 after request_id, an int16 array of n_groups
# after clearance_margin), lcm-gen and tools/lcm/gen/lcm_wire_gen.c run on
# it, and tests/lcm_wire_scratch.c, built against it with
# tools/lcm/lcm_wire.c, prechecks a whole scratch message (OK) and every
# cut of it (refused). A few seconds; no network.
set -u
B=${1:-build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh
GEN=$B/gen/lcm_wire_gen
LCM_GEN=${LCM_GEN:-/usr/bin/lcm-gen}

# the shipped layout: what the hand-kept walk had (199 fixed bytes between
# configuration and the obstacles, reply_channel at 32, 21388 at most)
grep -q '{ZK_WIRE_FIXED, 0, 199}' "$B/lcmgen/c/lcm_wire_layout.h" &&
    grep -q 'optimize_request_t_OFF_reply_channel 32$' "$B/lcmgen/c/lcm_wire_layout.h" &&
    ok "the generated request layout is the shipped wire's" || no "generated request layout: $B/lcmgen/c/lcm_wire_layout.h"

mkdir -p "$tmp/types" "$tmp/c"
cp lcmtypes/*.lcm "$tmp/types/"
req=$tmp/types/zednik_optimize_request_t.lcm
sed -i -e 's/^\( *int64_t request_id;\)/\1\n    int32_t scratch_extra;/' \
    -e 's/^\( *double clearance_margin;.*\)/\1\n    int16_t scratch_marks[n_groups];/' "$req"
[ "$(grep -c 'scratch_' "$req")" -eq 2 ] && ok "scratch schema: two fields added" || no "scratch schema: sed did not add both"

if "$LCM_GEN" -c --c-cpath "$tmp/c" --c-hpath "$tmp/c" "$tmp"/types/*.lcm > "$tmp/lcmgen.log" 2>&1 &&
   "$GEN" "$tmp"/types/*.lcm > "$tmp/c/lcm_wire_layout.h" 2> "$tmp/gen.err"; then
    grep -q 'optimize_request_t_OFF_n_poses 20$' "$tmp/c/lcm_wire_layout.h" &&
        grep -q 'optimize_request_t_PER_n_groups 7$' "$tmp/c/lcm_wire_layout.h" &&
        ok "scratch layout: the counts 4 bytes on, 7 bytes per group" || no "scratch layout: $(grep -E 'OFF_n_poses|PER_n_groups' "$tmp/c/lcm_wire_layout.h")"
else
    no "lcm-gen or lcm_wire_gen on the scratch schema: $(cat "$tmp/lcmgen.log" "$tmp/gen.err" | head -3)"
fi

# lcm-gen's C is not ours: built without warnings, as the Makefile does
built=1
for c in "$tmp"/c/zednik_*.c; do ${CC:-cc} -std=c11 -O1 -w -I"$tmp/c" -c "$c" -o "${c%.c}.o" 2>> "$tmp/cc.err" || built=0; done
if [ "$built" = 1 ] && ${CC:-cc} -std=c11 -Wall -Wextra -Werror -O1 -D_DEFAULT_SOURCE -Iinclude -iquote tools -I"$tmp/c" \
     tests/lcm_wire_scratch.c tools/lcm/lcm_wire.c "$tmp"/c/*.o -llcm -o "$tmp/scratch" 2>> "$tmp/cc.err"; then
    if "$tmp/scratch" > "$tmp/run.out" 2> "$tmp/run.err"; then
        ok "scratch schema: a whole message prechecks OK, every cut is refused ($(cat "$tmp/run.out"))"
    else
        no "scratch schema precheck: $(head -5 "$tmp/run.err")"
    fi
else
    no "building the precheck against the scratch schema: $(head -5 "$tmp/cc.err")"
fi

# a schema the generator cannot lay out is refused naming the line
printf 'package p;\nstruct s\n{\n    int32_t n;\n    double a[n][n];\n}\n' > "$tmp/bad.lcm"
err=$("$GEN" "$tmp/bad.lcm" 2>&1 >/dev/null); rc=$?
[ "$rc" -eq 1 ] && [ "$err" = "lcm_wire_gen: $tmp/bad.lcm:5: a: two variable dimensions" ] &&
    ok "lcm_wire_gen refuses two variable dimensions, naming file and line" || no "lcm_wire_gen on bad.lcm: rc $rc, '$err'"
exit $((fails > 0))
