#!/usr/bin/env bash
# tests/check_core_symbols.sh BUILD - the core library stays allocation-free,
# silent and stateless: no object of src/ may reference an allocator or a
# stdio function, nor define writable data (global or static mutable state).
# First proves on a deliberately bad object that the check can fail.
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
