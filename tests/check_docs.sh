#!/usr/bin/env bash
# tests/check_docs.sh BUILD - the project documents its own contract:
#  - no file of the tree (build/ and .git aside) points outside the clone to
#    the sibling folder of the original contract or its SPEC.md;
#  - every folder of tools/ has a README.md;
#  - docs/reference.md has the sections 1 .. 11, and every "SPEC n" or
#    "SPEC n.m" a file cites (code comments cite the reference that way) is
#    a section heading there;
#  - README.md shows how to run zkd by hand (the private namespace with its
#    multicast route, the cell's route and unit) and how to run the Python
#    client (PYTHONPATH from a checkout, Debian's /usr/bin/python3).
# First proves on a deliberately bad tree that each check can fail.
# BUILD is accepted for the run-tests.sh convention and not used.
set -u
cd "$(dirname "$0")/.." || exit 1
. tests/checklib.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# The two forbidden strings, assembled so this file does not contain them.
DOTS='\.\.'/shared
SPECF=shared/'SPEC'

# outside_refs ROOT: files under ROOT naming the forbidden paths (this
# check itself excluded), one per line.
outside_refs() {
    grep -rIlE --exclude-dir=build --exclude-dir=.git -e "$DOTS" -e "$SPECF" "$1" 2>/dev/null |
        grep -v '/tests/check_docs\.sh$'
}

# missing_readmes ROOT: folders of ROOT/tools without a README.md.
missing_readmes() {
    local d
    for d in "$1"/tools/*/; do
        [ -f "$d/README.md" ] || echo "${d%/}"
    done
}

# reference_sections FILE: the section numbers of its headings ("1", "1.1").
reference_sections() {
    sed -nE 's/^#+ ([0-9]+(\.[0-9]+)*)\.? .*/\1/p' "$1"
}

# unresolved_citations ROOT: "SPEC n[.m]" citations under ROOT with no
# heading of that number in ROOT/docs/reference.md.
unresolved_citations() {
    local secs cite
    secs=$(reference_sections "$1/docs/reference.md" 2>/dev/null)
    grep -rhoE --exclude-dir=build --exclude-dir=.git 'SPEC [0-9]+(\.[0-9]+)*' "$1" 2>/dev/null |
        sort -u | while read -r _ cite; do
            printf '%s\n' "$secs" | grep -qxF "$cite" || echo "SPEC $cite"
        done
}

# readme_lacks FILE: the commands a newcomer needs that FILE does not show
# (fixed strings, one per line).
readme_lacks() {
    local s
    for s in 'ip netns add zk' 'ip netns exec zk ip link set lo up' 'ip netns exec zk ip link set lo multicast on' \
             'ip netns exec zk ip route add 224.0.0.0/4 dev lo' 'ip netns exec zk build/bin/zkd --lcm-url' \
             'ip route add 224.0.0.0/4 dev eth1' 'systemctl enable --now zkd' \
             'PYTHONPATH=tools/python:build/lcmgen/python' '/usr/bin/python3'; do
        grep -qF -- "$s" "$1" 2>/dev/null || echo "$s"
    done
}

# --- the checks can fail: a bad tree
bad=$tmp/bad
mkdir -p "$bad/tools/good" "$bad/tools/bare" "$bad/src" "$bad/docs"
echo "# good" > "$bad/tools/good/README.md"
printf '/* see ../%s.md section 4 */\n' "sha""red/SP""EC" > "$bad/src/a.c"
printf '/* SPEC %d and SPEC %d */\n' 4 12 > "$bad/src/b.c"
printf '# Reference\n## 4. Where\n' > "$bad/docs/reference.md"
[ -n "$(outside_refs "$bad")" ] && ok "the outside-reference check finds a planted mention" ||
    no "the outside-reference check misses a planted mention"
[ "$(missing_readmes "$bad")" = "$bad/tools/bare" ] && ok "the README check finds a bare tools folder" ||
    no "the README check misses a bare tools folder"
[ "$(unresolved_citations "$bad")" = "SPEC $((6 * 2))" ] && ok "the citation check finds a missing section" ||
    no "the citation check misses a missing section (got: $(unresolved_citations "$bad" | tr '\n' ' '))"

printf '# zednik\nsudo ip netns add zk\nsystemctl enable --now zkd\n' > "$bad/README.md"
[ "$(readme_lacks "$bad/README.md" | wc -l)" -eq 7 ] && ok "the README check finds missing commands" ||
    no "the README check misses missing commands (got: $(readme_lacks "$bad/README.md" | tr '\n' '|'))"

# --- the tree
refs=$(outside_refs .)
[ -z "$refs" ] && ok "no file points outside the clone to the original contract" ||
    no "files point outside the clone to the original contract: $(echo $refs)"

miss=$(missing_readmes .)
[ -z "$miss" ] && ok "every folder of tools/ has a README.md" ||
    no "tools folders without README.md: $(echo $miss)"

if [ -f docs/reference.md ]; then
    secs=$(reference_sections docs/reference.md)
    lack=""
    for n in 1 2 3 4 5 6 7 8 9 10 11; do
        printf '%s\n' "$secs" | grep -qxF "$n" || lack="$lack $n"
    done
    [ -z "$lack" ] && ok "docs/reference.md has the sections 1 .. 11" ||
        no "docs/reference.md lacks the sections:$lack"
    un=$(unresolved_citations .)
    [ -z "$un" ] && ok "every SPEC citation names a section of docs/reference.md" ||
        no "citations without a section in docs/reference.md: $(echo $un)"
else
    no "docs/reference.md is missing"
fi

lack=$(readme_lacks README.md)
[ -z "$lack" ] && ok "README.md shows zkd by hand (namespace, route, unit) and the Python client's PYTHONPATH and /usr/bin/python3" ||
    no "README.md does not show: $(echo "$lack" | tr '\n' '|')"

for f in README.md docs/reference.md; do
    [ -s "$f" ] && ok "$f exists" || no "$f is missing or empty"
done
[ "$fails" -eq 0 ]
