#!/bin/sh
# tools/scripts/lcm-users.sh - the Makefile's list of the sources that
# include lcm-gen's headers (zednik_*_t.h), directly or through our own
# headers (tools/lcm/lcm_conv.h, ...): only their objects wait for lcm-gen
# on a first build (afterwards the compiler's .d files name the headers).
# Prints the .c files of tools/ and tests/, one per line.
cd "$(dirname "$0")/../.." || exit 1
files=$(find tools tests -name '*.[ch]' | LC_ALL=C sort)
lcmgen='#include "zednik_[a-z0-9_]*\.h"'
pat=$lcmgen
prev=
while :; do
    users=$(grep -l -e "$pat" $files)
    [ "$users" = "$prev" ] && break
    prev=$users
    # a header of ours in the set: its includers join (as "folder/name.h"
    # under tools/, or its own name beside a test)
    hdrs=$(printf '%s\n' $users | sed -n 's|^tools/\(.*\.h\)$|\1|p; s|^tests/\(.*\.h\)$|\1|p')
    pat=$lcmgen
    for h in $hdrs; do pat="$pat\\|#include \"$(printf '%s' "$h" | sed 's/\./\\./g')\""; done
done
printf '%s\n' $users | grep '\.c$'
