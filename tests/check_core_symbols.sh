#!/usr/bin/env bash
# tests/check_core_symbols.sh BUILD - the core library stays allocation-free,
# silent and stateless: no object of src/ may reference an allocator or a
# stdio function, nor define writable data (global or static mutable state).
# First proves on a deliberately bad object that the check can fail.
# These are the user's library's objects (BUILD/obj/src, libzednik.a),
# built with -DNDEBUG: no object references __assert_fail, and the compile
# line has -DNDEBUG; the tests' library (BUILD/obj-check/src,
# libzednik-check.a) has no NDEBUG, so each source of src/ that calls
# assert() references __assert_fail there (none may yet: then only the
# compile lines say so).
set -u
B=${1:-build}
FORBID='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|valloc|strdup|strndup|.*printf.*|.*scanf.*|puts|fputs|fputc|putc|putchar|fopen|fdopen|freopen|fclose|fread|fwrite|fflush|fseek|ftell|rewind|perror|fgets|fgetc|getc|getchar|setvbuf|setbuf|tmpfile|open_memstream|fmemopen|stdin|stdout|stderr|__.*printf_chk|_IO_.*|exit|abort)$'

check() { # prints the offences of the objects given; exit 1 if any
    local bad=0 o
    for o in "$@"; do
        local und data
        und=$(nm -u "$o" | awk '{print $NF}' | sed 's/@.*//' | grep -E "$FORBID" | tr '\n' ' ')
        # writable data: D/d (data), B/b (bss), C (common), G/g, S/s (small data)
        data=$(nm "$o" | awk '$2 ~ /^[DdBbCGgSs]$/ {print $3}' | tr '\n' ' ')
        if [ -n "$und" ]; then echo "  $o references: $und"; bad=1; fi
        if [ -n "$data" ]; then echo "  $o has writable data: $data"; bad=1; fi
    done
    return $bad
}

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/bad.c" <<'C'
#include <stdio.h>
#include <stdlib.h>
int zk_bad_counter;
void *zk_bad(void) { printf("x"); zk_bad_counter++; return malloc(4); }
C
cc -c "$tmp/bad.c" -o "$tmp/bad.o"
if check "$tmp/bad.o" >/dev/null; then
    echo "FAIL: core-symbols self-check (a malloc/printf object was not flagged)"
    exit 1
fi
echo "PASS: core-symbols self-check"

objs=$(ls "$B"/obj/src/*.o 2>/dev/null)
if [ -z "$objs" ]; then echo "FAIL: core-symbols (no objects under $B/obj/src)"; exit 1; fi
if out=$(check $objs); then
    echo "PASS: core library: no allocation, no stdio, no mutable state ($(echo $objs | wc -w) objects)"
else
    echo "FAIL: core library symbols"; echo "$out"; exit 1
fi

# --- NDEBUG: the user's library has no live assert, the tests' has them
assert_refs() { nm -u "$1" | awk '{print $NF}' | sed 's/@.*//' | grep -E '^__assert' | head -1; }
cat > "$tmp/a.c" <<'C'
#include <assert.h>
int zk_a(int x) { assert(x > 0); return x; }
C
cc -c "$tmp/a.c" -o "$tmp/a.o" && cc -DNDEBUG -c "$tmp/a.c" -o "$tmp/a_ndebug.o"
if [ -n "$(assert_refs "$tmp/a.o")" ] && [ -z "$(assert_refs "$tmp/a_ndebug.o")" ]; then
    echo "PASS: assert self-check (a live assert references __assert_fail, -DNDEBUG's does not)"
else
    echo "FAIL: assert self-check: the __assert_fail reference does not tell NDEBUG"; exit 1
fi
# one nm for all: "FILE:" headers, then each object's undefined symbols
live=$(nm -u -A $objs | awk '$NF ~ /^__assert/ {sub(/:.*/, "", $1); print $1}' | sort -u | tr '\n' ' ')
if [ -z "$live" ]; then
    echo "PASS: the user's library references no __assert_fail (NDEBUG)"
else
    echo "FAIL: the user's library has live asserts (built without NDEBUG?): $live"; exit 1
fi
missing=
callers=0
for c in $(grep -lE '(^|[^_a-zA-Z0-9])assert[[:space:]]*\(' src/*.c); do
    callers=$((callers + 1))
    o=$B/obj-check/src/$(basename "$c" .c).o
    [ -e "$o" ] && [ -n "$(assert_refs "$o")" ] || missing="$missing $o"
done
if [ -n "$missing" ]; then
    echo "FAIL: the tests' library lost the asserts of:$missing"; exit 1
elif [ "$callers" -gt 0 ]; then
    echo "PASS: the tests' library keeps the asserts (sources of src/ that call assert(): $callers)"
else
    echo "PASS: no source of src/ calls assert() yet (the compile lines below show NDEBUG's place)"
fi
# the compile lines (make -n: nothing is built)
src=$(ls src/*.c | head -1)
n=$(basename "$src" .c)
user=$(env -u MAKEFLAGS -u MAKELEVEL make --no-print-directory -n -B B="$B" "$B/obj/src/$n.o" 2>&1 | grep -- "-c $src ")
check=$(env -u MAKEFLAGS -u MAKELEVEL make --no-print-directory -n -B B="$B" "$B/obj-check/src/$n.o" 2>&1 | grep -- "-c $src ")
case " $user " in *" -DNDEBUG "*) u=1 ;; *) u=0 ;; esac
case " $check " in *" -DNDEBUG "*) c=1 ;; *) c=0 ;; esac
if [ "$u" = 1 ] && [ "$c" = 0 ]; then
    echo "PASS: $src: -DNDEBUG on the user's compile line, not on the tests' library's"
else
    echo "FAIL: NDEBUG: user line '$user', tests' line '$check'"; exit 1
fi
