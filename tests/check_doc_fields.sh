#!/usr/bin/env bash
# tests/check_doc_fields.sh BUILD - every field a parser accepts or a
# writer emits is documented: each must appear in docs/reference.md as
# `name` (backticks). The fields come from the code, never from a list kept
# here, so a new field is checked the day it is added:
#  - request (JSON, SPEC 6.2): every identifier-like string literal of
#    tools/common/json_io.c that the built decoder accepts as a top-level
#    field (`{"NAME": null}` to zk optimize is not "request: unknown key 'NAME'");
#  - response (JSON, 6.2): the keys of real zk optimize answers (a budget,
#    an infeasible and an error answer) and every key that
#    zk_json_response() sets (json_object_set_new(o, "NAME", ...));
#  - model file (6.6): the parser's own key tables in src/model_text.c
#    (zk__top_keys, zk__joint_keys);
#  - setup file (6.7): every table that tools/calib/calib_setup.c and
#    tools/calib/poses_gen.c pass to zk_jknown() (the parsers' known keys at
#    each level) and the set kinds (strcmp(kind, "NAME"));
#  - LCM (6.1): the fields of every struct in lcmtypes/*.lcm;
#  - job file (11.1): every key table of tools/jobs/job_parse.c
#    (zk__*_keys, one per level of the file);
#  - criteria (3): every name of the criteria table, src/criteria.c (the
#    names the tables, CSV columns, JSON keys and messages use).
# First proves on planted copies that a missing field fails and that a key
# added to a parser's table is picked up.
set -u
B=${1:-build}
ZK=$B/bin/zk
cd "$(dirname "$0")/.." || exit 1
. tests/checklib.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# literals FILE: the identifier-like string literals of a C file.
literals() { grep -o '"[a-z][a-z0-9_]*"' "$1" | tr -d '"' | sort -u; }

# table ROOT FILE NAME: the literals of the initializer of array NAME.
table() {
    awk -v n="$3" '$0 ~ n "[[]" && /=/ {on = 1} on {print} on && /};/ {exit}' "$1/$2" |
        grep -o '"[^"]*"' | tr -d '"'
}

# jknown_tables ROOT FILE: the literals of every table FILE passes to
# zk_jknown(obj, where, TABLE, ...) or zk_jobject(v, name, TABLE, ...).
jknown_tables() {
    local t
    for t in $(grep -oE 'zk_j(known|object)\([^;]*' "$1/$2" | awk -F, '{gsub(/ /, "", $3); print $3}' | sort -u); do
        table "$1" "$2" "$t"
    done
}

model_keys() { # ROOT
    { table "$1" src/model_text.c zk__top_keys; table "$1" src/model_text.c zk__joint_keys; } | sort -u
}

setup_keys() { # ROOT
    { jknown_tables "$1" tools/calib/calib_setup.c; jknown_tables "$1" tools/calib/poses_gen.c
      grep -o 'strcmp(kind, "[a-z_]*")' "$1/tools/calib/poses_gen.c" | grep -o '"[a-z_]*"' | tr -d '"'
    } | sort -u
}

job_keys() { # ROOT
    local t
    for t in $(grep -o 'zk__[a-z]*_keys\[\] =' "$1/tools/jobs/job_parse.c" | sed 's/\[\] =//' | sort -u); do
        table "$1" tools/jobs/job_parse.c "$t"
    done | grep -vx NULL | sort -u
}

lcm_fields() { # ROOT: "type.field" per line
    local f s
    for f in "$1"/lcmtypes/*.lcm; do
        s=$(sed -n 's/^struct \([a-z_0-9]*\).*/\1/p' "$f")
        # the declarations between the struct's braces (not `package`)
        sed 's://.*::' "$f" | awk '/{/ {on = 1; next} /}/ {on = 0} on' |
            sed -nE 's/^[[:space:]]*[a-z][a-z0-9_.]*[[:space:]]+([a-z_][a-z0-9_]*)[[:space:]]*(\[[^;]*)?;.*/\1/p' |
            sed "s/^/$s./"
    done
}

criteria_names() { # ROOT: the .name of every row of zk_crit_table
    awk '/zk_crit_table\[ZK_NCRIT\] = \{/ {on = 1} on {print} on && /^};/ {exit}' "$1/src/criteria.c" |
        grep -o '\.name = "[^"]*"' | grep -o '"[^"]*"' | tr -d '"'
}

# request_keys ROOT: the literals of json_io.c the built decoder accepts.
request_keys() {
    local k
    for k in $(literals "$1/tools/common/json_io.c"); do
        printf '{"%s": null}' "$k" | "$ZK" optimize - 2>&1 >/dev/null | grep -qF "request: unknown key '$k'" || echo "$k"
    done
}

# response_keys ROOT: the keys zk_json_response() sets and those of real answers.
response_keys() {
    {
        awk '/^char \*zk_json_response\(/ {on = 1} on {print} on && /^}/ {exit}' "$1/tools/common/json_io.c" |
            grep -o 'json_object_set_new(o, "[a-z_0-9]*"' | grep -o '"[^"]*"' | tr -d '"'
        sed 's/\[-1.75, 1.65, 0.3, 0, [^]]*\]/[1.6, 0, 1.2, 0, 0, 1, 0]/' tests/data/brick_cycle.json > "$tmp/infeasible.json"
        for r in tests/data/brick_cycle.json "$tmp/infeasible.json"; do "$ZK" optimize "$r" 2>/dev/null; done
        echo '{}' | "$ZK" optimize - 2>/dev/null
    } | python3 -c '
import json, sys
for line in sys.stdin:
    line = line.strip()
    if line.startswith("{"):
        for k in json.loads(line): print(k)
    elif line: print(line)' | sort -u
}

# undocumented DOC: the names on stdin that DOC lacks as `name`.
undocumented() {
    local k
    while read -r k; do
        [ -n "$k" ] && ! grep -qF "\`$k\`" "$1" && echo "$k"
    done
}

# --- the check can fail: planted copies
bad=$tmp/bad
mkdir -p "$bad/src" "$bad/tools/calib" "$bad/docs" "$bad/lcmtypes"
cp src/model_text.c "$bad/src/"
cp tools/calib/calib_setup.c tools/calib/poses_gen.c "$bad/tools/calib/"
cp lcmtypes/*.lcm "$bad/lcmtypes/"
# a key added to the joint table, a set key, an LCM field; `vmax` dropped from the docs
sed -i 's/"beta", "amax"}/"beta", "amax", "planted_joint_key"}/' "$bad/src/model_text.c"
sed -i 's/"y", "z", NULL}/"y", "z", "planted_set_key", NULL}/' "$bad/tools/calib/poses_gen.c"
sed -i 's/^    boolean exact_intervals;/&\n    int32_t planted_lcm_field[n_groups];  \/\/ a comment; with brackets/' \
    "$bad/lcmtypes/zednik_optimize_request_t.lcm"
sed 's/`vmax`/vmax/g' docs/reference.md > "$bad/docs/reference.md"
got=$(model_keys "$bad" | undocumented "$bad/docs/reference.md" | tr '\n' ' ')
[ "$got" = "planted_joint_key vmax " ] && ok "planted: a new model key and one dropped from the docs are found" ||
    no "planted model keys: got '$got'"
got=$(setup_keys "$bad" | undocumented "$bad/docs/reference.md" | tr '\n' ' ')
[ "$got" = "planted_set_key " ] && ok "planted: a new setup key is found" || no "planted setup keys: got '$got'"
cp src/criteria.c "$bad/src/"
sed -i 's/^};/    [ZK_NCRIT] = {.name = "planted_criterion"},\n&/' "$bad/src/criteria.c"
got=$(criteria_names "$bad" | undocumented "$bad/docs/reference.md" | tr '\n' ' ')
[ "$got" = "planted_criterion " ] && ok "planted: a new criterion's name is found" || no "planted criteria: got '$got'"
got=$(lcm_fields "$bad" | sed 's/.*\.//' | undocumented "$bad/docs/reference.md" | tr '\n' ' ')
[ "$got" = "planted_lcm_field " ] && ok "planted: a new LCM field is found" || no "planted LCM fields: got '$got'"

# --- the extraction sees what the parsers are known to take (a changed
# marker must not make the check pass on nothing)
req=$(request_keys .)
resp=$(response_keys .)
model=$(model_keys .)
setup=$(setup_keys .)
lcm=$(lcm_fields .)
job=$(job_keys .)
crit=$(criteria_names .)
has() { printf '%s\n' "$1" | grep -qxF "$2"; }
sane=1
for k in poses group_sizes joint_state_seed exact_intervals cond_mode; do has "$req" "$k" || sane=0; done
for k in rows wrist minimization_status; do has "$req" "$k" && sane=0; done
[ "$sane" -eq 1 ] && ok "request fields from the decoder ($(echo $req | wc -w)), values and response keys left out" ||
    no "request fields: $(echo $req)"
sane=1
for k in minimization_status status status_message solutions loss criteria joint_path; do has "$resp" "$k" || sane=0; done
[ "$sane" -eq 1 ] && ok "response fields from the writer and real answers ($(echo $resp | wc -w))" || no "response fields: $(echo $resp)"
sane=1
for k in format carriage_height world_base tool type theta vmax beta; do has "$model" "$k" || sane=0; done
[ "$sane" -eq 1 ] && ok "model file keys from the parser's tables ($(echo $model | wc -w))" || no "model keys: $(echo $model)"
sane=1
for k in reflectors_nominal_tool0 sets cage link_radii lower_arm q1_deg offset_toward_tracker grid tool_down plane; do
    has "$setup" "$k" || sane=0
done
[ "$sane" -eq 1 ] && ok "setup keys and set kinds from the parsers' tables ($(echo $setup | wc -w))" || no "setup keys: $(echo $setup)"
sane=1
for k in optimize_request_t.request_id optimize_request_t.exact_intervals optimize_response_t.joint_path \
    pose_t.orientation status_t.model_hash; do has "$lcm" "$k" || sane=0; done
[ "$sane" -eq 1 ] && ok "LCM fields from lcmtypes/*.lcm ($(echo $lcm | wc -w))" || no "LCM fields: $(echo $lcm)"
sane=1
for k in format walls openings pallets depart_dx pass_half criteria_coefficients follow_offset; do has "$job" "$k" || sane=0; done
[ "$sane" -eq 1 ] && ok "job file keys from the reader's tables ($(echo $job | wc -w))" || no "job keys: $(echo $job)"

[ "$(echo $crit)" = "time cond_t cond_r limits track clearance" ] && ok "criteria names from the table ($(echo $crit | wc -w))" ||
    no "criteria names: $(echo $crit)"

# --- the tree: every field documented in its section of the reference
doc=docs/reference.md
# section N FILE: the text of section N (its heading to the next heading
# of the same or a higher level; "# " lines inside ``` blocks are text)
section() {
    awk -v n="$1" '
        /^```/ { fence = !fence }
        !fence && /^#+ / { if (on && length($1) <= lvl) exit
                 if ($2 == n || $2 == n ".") { on = 1; lvl = length($1) } }
        on' "$2"
}
# missing_in SECTION DOC NAMES: the names section SECTION of DOC lacks
missing_in() {
    section "$1" "$2" > "$tmp/sec"
    printf '%s\n' "$3" | undocumented "$tmp/sec" | tr '\n' ' '
}
# a field named in another section only is missing from its own
sed '/^### 6.2/,/^### 6.3/s/`exact_intervals`/exact_intervals/g' "$doc" > "$tmp/moved.md"
got=$(missing_in 6.2 "$tmp/moved.md" "$req")
[ "$got" = "exact_intervals " ] && grep -qF '`exact_intervals`' "$tmp/moved.md" &&
    ok "planted: a request field documented only outside 6.2 is found" || no "planted section scope: got '$got'"
report() { # WHAT SECTION NAMES
    local miss
    section "$2" "$doc" > "$tmp/sec"
    if [ ! -s "$tmp/sec" ]; then no "$doc has no section $2 (for the $1)"; return; fi
    miss=$(missing_in "$2" "$doc" "$3")
    [ -z "$miss" ] && ok "every $1 is in section $2 of $doc" || no "$1 not in section $2 of $doc as \`name\`: $miss"
}
report "request field (JSON)" 6.2 "$req"
report "response field (JSON)" 6.2 "$resp"
report "model file key" 6.6 "$model"
report "setup key and set kind" 6.7 "$setup"
report "job file key" 11.1 "$job"
report "criterion name" 3 "$crit"
section 6.1 "$doc" > "$tmp/sec61"
miss=$(printf '%s\n' "$lcm" | while read -r tf; do
    grep -qF "\`${tf#*.}\`" "$tmp/sec61" || echo "$tf"; done | tr '\n' ' ')
[ -s "$tmp/sec61" ] && [ -z "$miss" ] && ok "every LCM field is in section 6.1 of $doc" ||
    no "LCM fields not in section 6.1 of $doc as \`name\`: $miss"
[ "$fails" -eq 0 ]
