#!/usr/bin/env bash
# tests/check_model_cli.sh BUILD - model files through --model: the size
# limit (a file of exactly 1 MiB is read, one byte more is refused), the
# plausibility box and the format-first rule, each a one-line error naming
# the line (exit 2).
set -u
B=${1:-build}
ZK=$B/bin/zk
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

$ZK model > "$tmp/nominal.model"
want=$($ZK fk 0 0 0 0 0 0 0)
pad() { # FILE BYTES: the nominal model padded with comment lines to BYTES
    cp "$tmp/nominal.model" "$1"
    local have
    have=$(stat -c %s "$1")
    python3 -c "import sys; n = $2 - $have; sys.stdout.write(('#' * 99 + '\n') * (n // 100) + '#' * (n % 100 - 1) + '\n' if n % 100 else ('#' * 99 + '\n') * (n // 100))" >> "$1"
}
pad "$tmp/exact.model" 1048576
[ "$(stat -c %s "$tmp/exact.model")" -eq 1048576 ] && [ "$($ZK fk 0 0 0 0 0 0 0 --model "$tmp/exact.model")" = "$want" ] \
    && ok "a model file of exactly 1 MiB is read" || no "1 MiB model: $(stat -c %s "$tmp/exact.model") bytes"
pad "$tmp/big.model" 1048577
bad() { expect_error "$1" 2 "$2" "${@:3}"; } # name, fragment, command...
bad "a model file of 1 MiB + 1 byte" "file larger than 1 MiB" $ZK fk 0 0 0 0 0 0 0 --model "$tmp/big.model"

sub() { sed "$1" "$tmp/nominal.model" > "$tmp/$2.model"; }
line() { grep -n -m1 "$1" "$tmp/nominal.model" | cut -d: -f1; }
sub 's/^carriage_height = .*/carriage_height = 1e300/' height
bad "carriage_height 1e300" "line $(line '^carriage_height'): carriage_height: 1e+300 outside [0, 5] m" \
    $ZK fk 0 0 0 0 0 0 0 --model "$tmp/height.model"
sub '0,/^vmax = .*/s//vmax = 1.7976931348623157e308/' vmax
bad "vmax DBL_MAX" "line $(line '^vmax'): joint 0 vmax: 1.79769e+308 outside (0, 100] m/s" \
    $ZK fk 0 0 0 0 0 0 0 --model "$tmp/vmax.model"
sub 's/^world_base = [^ ]*/world_base = 1e300/' base
bad "world_base 1e300" "line $(line '^world_base'): world_base: 1e+300 outside [-10, 10] m" \
    $ZK fk 0 0 0 0 0 0 0 --model "$tmp/base.model"
sub 's/^cable_limit = .*/cable_limit = 1e300/' cable
bad "cable_limit 1e300" "line $(line '^cable_limit'): cable_limit: 1e+300 outside (0, 4 pi] rad" \
    $ZK optimize tests/data/brick_cycle.json --model "$tmp/cable.model"
# format is the first key: a key before it names that line
sed '/^format = /d; /^name = /a format = zednik-model-1' "$tmp/nominal.model" > "$tmp/late.model"
bad "format after name" "line $(line '^format'): the first key must be format = zednik-model-1" \
    $ZK fk 0 0 0 0 0 0 0 --model "$tmp/late.model"
