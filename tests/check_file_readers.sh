#!/usr/bin/env bash
# tests/check_file_readers.sh BUILD - the files the tools read (tools/common/
# io.c, SPEC 6): a path that is not a regular file (a FIFO) is refused at
# once, by zk and by zkd, while - (standard input) is read; every size limit
# reads a file of exactly the limit and refuses one byte more; every message
# names the path once (it was "zk job: F: F: larger than 64 MiB").
set -u
B=${1:-build}
ZK=$B/bin/zk
ZKD=$B/bin/zkd
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

# a FIFO blocks its reader until a writer comes: refused before that
mkfifo "$tmp/fifo"
fifo() { # NAME CMD...: exit 2 within 5 s, one line naming the FIFO
    local t0=$SECONDS
    expect_error "$1" 2 "cannot read $tmp/fifo: not a regular file (a FIFO)" timeout 5 "${@:2}"
    [ $((SECONDS - t0)) -lt 4 ] || no "$1: took $((SECONDS - t0)) s"
}
fifo "zk optimize --model FIFO" "$ZK" optimize tests/data/brick_cycle.json --model "$tmp/fifo"
fifo "zk optimize FIFO (the request)" "$ZK" optimize "$tmp/fifo"
fifo "zk job check FIFO" "$ZK" job check "$tmp/fifo"
fifo "zk genposes --setup FIFO" "$ZK" genposes --setup "$tmp/fifo"
fifo "zkd --model FIFO" "$ZKD" --model "$tmp/fifo"
# standard input is no regular file either, and stays readable: by zk and zkd
[ "$($ZK model | $ZK fk 0 0 0 0 0 0 0 --model -)" = "$($ZK fk 0 0 0 0 0 0 0)" ] &&
    ok "zk --model - reads a pipe" || no "zk --model - from a pipe"
printf 'format = zednik-model-1\nbogus = 1\n' > "$tmp/bogus.model"
expect_error "zkd --model - reads standard input" 2 "model -: line 2: unknown key 'bogus'" \
    timeout 5 "$ZKD" --model - < "$tmp/bogus.model"
# zkd warns at start of a model without the hash line (logged before the
# LCM URL is checked: a URL of no provider ends it there, exit 2)
$ZK model | sed '/^hash = /d' > "$tmp/nohash.model"
timeout 5 "$ZKD" --model "$tmp/nohash.model" --lcm-url 'zk-no-such-provider://' > /dev/null 2> "$tmp/zkd.err"
grep -qF "zkd warn: model $tmp/nohash.model: no hash line (" "$tmp/zkd.err" &&
    ok "zkd logs a model without the hash line at warn" || no "zkd start warning: $(head -c 300 "$tmp/zkd.err")"

# the path once: the job's reader and parser (zk job, zk wall --job)
expect_error "a missing job file, named once" 2 \
    "zk job: cannot open $tmp/none.json: No such file or directory" "$ZK" job check "$tmp/none.json"
[ "$(grep -o "$tmp/none.json" "$tmp/expect.err" | wc -l)" -eq 1 ] && ok "the missing job's path appears once" ||
    no "the missing job's path: $(cat "$tmp/expect.err")"
expect_error "zk wall --job missing, named once" 2 \
    "zk wall: cannot open $tmp/none.json: No such file or directory" "$ZK" wall --job "$tmp/none.json"
printf '{"format": "zednik-job-1", "walls": [{"opening": []}], "pallets": [{}, {}]}' > "$tmp/key.json"
expect_error "a job's bad key still names the file" 2 \
    "zk job: $tmp/key.json: walls[0]: unknown key 'opening'" "$ZK" job check "$tmp/key.json"

# 64 MiB: exactly that is read (it was refused), one byte more is not
pad() { # SRC DST BYTES: SRC and blanks up to BYTES (a sparse file of spaces is no JSON, so write them)
    cp "$1" "$2"
    python3 -c "import sys; n = $3 - $(stat -c %s "$1"); sys.stdout.write(' ' * (n - 1) + '\n')" >> "$2"
}
pad jobs/corner.json "$tmp/exact.json" $((64 << 20))
"$ZK" job check jobs/corner.json > "$tmp/small.out" 2>&1
"$ZK" job check "$tmp/exact.json" > "$tmp/exact.out" 2>&1
rc=$?
[ "$(stat -c %s "$tmp/exact.json")" -eq $((64 << 20)) ] && [ "$rc" -eq 0 ] &&
    [ "$(sed "s|$tmp/exact.json|F|" "$tmp/exact.out")" = "$(sed 's|jobs/corner.json|F|' "$tmp/small.out")" ] &&
    ok "a job of exactly 64 MiB is read" || no "64 MiB job: exit $rc, $(head -c 300 "$tmp/exact.out")"
printf ' ' >> "$tmp/exact.json"
expect_error "a job of 64 MiB + 1 byte: the path once" 2 "zk job: $tmp/exact.json: larger than 64 MiB" \
    "$ZK" job check "$tmp/exact.json"
grep -qx "zk job: $tmp/exact.json: larger than 64 MiB" "$tmp/expect.err" && ok "the whole line" ||
    no "64 MiB + 1: $(cat "$tmp/expect.err")"
pad tests/data/brick_cycle.json "$tmp/req.json" $(((64 << 20) + 1))
expect_error "a request of 64 MiB + 1 byte" 2 "zk optimize: $tmp/req.json: larger than 64 MiB" \
    "$ZK" optimize "$tmp/req.json"
rm -f "$tmp/exact.json" "$tmp/req.json"

echo "check_file_readers: $fails failed"
exit $((fails > 0))
