#!/usr/bin/env bash
# tests/check_options.sh BUILD - the one option layer of every program (zk
# and each subcommand, zkd, zk-bench): --help (usage on stdout, exit 0),
# --version (the project's one version), --opt=value, unknown options and
# bad numbers (exit 2, one line naming the option), negative numbers as
# positionals, "-" for standard input. No network: zkd and zk send stop
# before LCM (or at a provider LCM does not have).
set -u
B=${1:-build}
ZK=$B/bin/zk
ZKD=$B/bin/zkd
BENCH=$B/bin/zk-bench
SETUP=tests/data/calib_setup.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

VERSION=$(sed -n 's/^#define ZK_VERSION "\(.*\)"/\1/p' include/zednik/zednik.h)
cp tests/data/brick_cycle.json "$tmp/req.json"
q="0.3 0.4 0.2 -0.3 1.0 -0.7 0.5"

cmds="fk ik cond model intervals loss optimize send status wall job genposes simulate-measurements calibrate"

# ---- --help and --version everywhere ----------------------------------------
help_ok() { # NAME CMD...: exit 0, "usage: NAME" first on stdout, nothing on stderr
    local name=$1; shift
    "$@" > "$tmp/h.out" 2> "$tmp/h.err"
    local rc=$?
    if [ "$rc" -eq 0 ] && head -1 "$tmp/h.out" | grep -q "^usage: $name" && [ ! -s "$tmp/h.err" ] &&
       grep -q -- '--help' "$tmp/h.out" && grep -q -- '--version' "$tmp/h.out"; then
        ok "$name --help: usage on stdout, exit 0"
    else
        no "$name --help (exit $rc, $(head -c 200 "$tmp/h.err"))"
    fi
}
version_ok() { # NAME CMD...
    local name=$1; shift
    local out
    out=$("$@" 2>&1)
    [ $? -eq 0 ] && [ "$out" = "$name $VERSION" ] && ok "$name --version: '$out'" \
        || no "$name --version: '$out'"
}
# listed NAME USAGE CMD...: every option the usage lists is one the parser
# knows (the run stops at the positional "extra" before doing any work)
listed() {
    local name=$1 usage=$2 bad=""
    shift 2
    for o in $(grep -o '^  --[a-z-]*' "$usage"); do
        case $o in --help|--version) continue ;; esac
        (cd "$tmp" && timeout 20 "$@" "$o=1" extra) > /dev/null 2> "$tmp/l.err"
        grep -q 'unknown option' "$tmp/l.err" && bad="$bad $o"
    done
    [ -z "$bad" ] && ok "$name: every option of the usage is parsed" || no "$name: unknown:$bad"
}
ZK=$(realpath "$ZK"); ZKD=$(realpath "$ZKD"); BENCH=$(realpath "$BENCH")
help_ok "zk COMMAND" $ZK --help
version_ok zk $ZK --version
for c in $cmds; do
    help_ok "zk $c" $ZK $c --help
    version_ok "zk $c" $ZK $c --version
    listed "zk $c" "$tmp/h.out" $ZK $c
done
# a command's own subcommand with its own options: zk job draw (reference 11.6)
help_ok "zk job draw" $ZK job draw --help
version_ok "zk job draw" $ZK job draw --version
listed "zk job draw" "$tmp/h.out" $ZK job draw
$ZK job --help | grep -q 'zk job draw --help' && ok "zk job --help points at zk job draw --help" || no "zk job --help: no word of draw"
help_ok zkd $ZKD --help
listed zkd "$tmp/h.out" $ZKD
version_ok zkd $ZKD --version
help_ok zk-bench $BENCH --help
listed zk-bench "$tmp/h.out" $BENCH extra
version_ok zk-bench $BENCH --version
# --help wins over missing positionals and other options
help_ok "zk optimize" $ZK optimize --model /nonexistent --help
$ZK --help | grep -q '^  send ' && $ZK --help | grep -q '^  simulate-measurements ' \
    && ok "zk --help lists the commands" || no "zk --help command list"
# the usage lists every option of the table: --stats was missing from zk's help
$ZK send --help | grep -q -- '--stats' && ok "zk send --help lists --stats" || no "zk send --help lacks --stats"
$ZK wall --help | grep -q -- '--lcm-url URL' && ! $ZK wall --help | grep -q -- '^  --lcm ' \
    && ok "zk wall --help shows --lcm-url (the alias --lcm is not advertised)" || no "zk wall --help lcm"

# ---- unknown options ---------------------------------------------------------
unknown() { ZK_EXPECT_QUIET=1 expect_error "$1: unknown option" 2 "unknown option --bogus" "${@:2}"; }
for c in $cmds; do unknown "zk $c" $ZK $c --bogus; done
unknown "zk job draw" $ZK job draw --bogus
unknown zkd $ZKD --bogus
unknown zk-bench $BENCH --bogus
unknown "zk (--bogus=1)" $ZK fk $q --bogus=1
ZK_EXPECT_QUIET=1 expect_error "zk: an unknown top-level option" 2 "unknown option --bogus" $ZK --bogus
ZK_EXPECT_QUIET=1 expect_error "a single-dash option" 2 "unknown option -x" $ZK fk $q -x

# ---- bad numbers: exit 2, one line naming the option ------------------------
badnum() { ZK_EXPECT_QUIET=1 expect_error "bad number: $1" 2 "$2" "${@:3}"; } # name, fragment, cmd
badnum "wall --max-feval 5x" "--max-feval: '5x'" $ZK wall --max-feval 5x
badnum "wall --progress 5x" "--progress: '5x'" $ZK wall --progress 5x --out "$tmp/o"
badnum "wall --interp 1.5" "--interp: '1.5'" $ZK wall --interp 1.5
badnum "wall --interp ''" "--interp: ''" $ZK wall --interp ''
badnum "wall --step nan" "--step: 'nan'" $ZK wall --step nan
badnum "wall --max-feval 99999999999999999999" "--max-feval" $ZK wall --max-feval 99999999999999999999
badnum "wall --weights 1,1,1,1,x" "--weights: '1,1,1,1,x'" $ZK wall --weights 1,1,1,1,x
badnum "wall --weights with 7 values (5 or 6)" "--weights" $ZK wall --weights 1,1,1,1,1,1,1
badnum "wall --bounds -1," "--bounds: '-1,'" $ZK wall --bounds -1,
badnum "wall --sweep-time-weight -1" "--sweep-time-weight" $ZK wall --sweep-time-weight -1
badnum "wall --rows 1-3x" "--rows: '1-3x'" $ZK wall --rows 1-3x
badnum "wall --rows ' 1-3' (no blanks)" "--rows: ' 1-3'" $ZK wall --rows " 1-3"
badnum "wall --slice 37 0 2x" "--slice: '37,0,2x'" $ZK wall --slice 37 0 2x --out "$tmp/o"
badnum "wall --step ' 0.1' (no blanks)" "--step: ' 0.1'" $ZK wall --step " 0.1"
# issue 19: values the cycles' requests would refuse are refused as options,
# once, by the library's rule, before the job check and any cycle (main
# printed one "criteria_coefficients: all zero" line per cycle, then
# blamed reach)
opt_refused() { ZK_EXPECT_QUIET=1 expect_error "refused as an option: $1" 2 "zk wall: $2" "${@:3}"; }
# five weights: the sixth is 1 (the default), so the library says why
opt_refused "wall --weights 0,0,0,0,0" "--weights: all zero (the sixth counts only with obstacles)" \
    $ZK wall --weights 0,0,0,0,0 --rows 1-1
opt_refused "wall --weights 1e7,1,1,1,1" "--weights: w1: 10000000 outside [0, 1e+06]" $ZK wall --weights 1e7,1,1,1,1 --rows 1-1
# the sixth alone without obstacles: the message says why it is not enough
opt_refused "wall --weights 0,0,0,0,0,1 (no obstacles: the sixth weighs nothing)" \
    "--weights: all zero (the sixth counts only with obstacles)" $ZK wall --weights 0,0,0,0,0,1 --rows 1-1
opt_refused "wall --obstacles --weights 0,0,0,0,0,1 (run a has no obstacles)" \
    "--weights: all zero (the sixth counts only with obstacles) (run a, without obstacles)" \
    $ZK wall --obstacles --weights 0,0,0,0,0,1 --rows 1-1
# six zero weights: nothing to explain, the line is just "all zero"
$ZK wall --weights 0,0,0,0,0,0 --rows 1-1 > /dev/null 2> "$tmp/e"
[ $? -eq 2 ] && [ "$(cat "$tmp/e")" = "zk wall: --weights: all zero" ] &&
    ok "wall --weights 0,0,0,0,0,0: exactly 'all zero'" ||
    no "wall --weights 0,0,0,0,0,0: exactly 'all zero' (stderr: $(head -c 300 "$tmp/e"))"
opt_refused "wall --bounds 1,-1" "--bounds: [1, -1] is inverted" $ZK wall --bounds 1,-1 --rows 1-1
opt_refused "wall --bounds -5,5 (beyond the track limits)" "--bounds: [-5, 5] outside the track limits [" \
    $ZK wall --bounds -5,5 --rows 1-1
opt_refused "wall --sweep-time-weight 0 with --weights 0,0,0,0,0" "--sweep-time-weight: all zero" \
    $ZK wall --sweep-time-weight 1,0 --weights 0,0,0,0,0 --rows 1-1
opt_refused "wall --sweep-time-weight 2e6 (the library's maximum weight)" "--sweep-time-weight: '2e6'" \
    $ZK wall --sweep-time-weight 2e6 --rows 1-1
opt_refused "wall --pareto grid value 1e7" "--pareto: '1/0/0/1e7': clearance weights: 10000000 outside [0, 1e+06]" \
    $ZK wall --pareto 1/0/0/1e7 --rows 1-1
# the grid's vectors replace --weights: these are not refused
$ZK wall --pareto 1 --weights 0,0,0,0,0 --rows 1-1 > /dev/null 2> "$tmp/e" &&
    ok "wall --pareto 1 --weights 0,0,0,0,0 runs (the grid sets the weights)" ||
    no "wall --pareto 1 --weights 0,0,0,0,0: $(head -c 300 "$tmp/e")"
badnum "send --retries abc" "--retries: 'abc'" $ZK send "$tmp/req.json" --retries abc
badnum "send --id abc" "--id: 'abc'" $ZK send "$tmp/req.json" --id abc
badnum "send --id 12x" "--id: '12x'" $ZK send "$tmp/req.json" --id 12x
badnum "send --repeat 0" "--repeat: '0'" $ZK send "$tmp/req.json" --repeat 0
badnum "send --timeout inf" "--timeout: 'inf'" $ZK send "$tmp/req.json" --timeout inf
badnum "genposes --val-every 4x" "--val-every: '4x'" $ZK genposes --setup "$SETUP" --val-every 4x
badnum "simulate --seed 1.5" "--seed: '1.5'" $ZK simulate-measurements x.csv --setup "$SETUP" --seed 1.5
badnum "simulate --outliers nan" "--outliers: 'nan'" $ZK simulate-measurements x.csv --setup "$SETUP" --outliers nan
badnum "zkd --cache 5x" "--cache: '5x'" $ZKD --cache 5x
badnum "zkd --cache=-1" "--cache: '-1'" $ZKD --cache=-1
badnum "zk-bench --calls 5x" "--calls: '5x'" $BENCH --calls 5x
badnum "zk-bench --calls=abc" "--calls: 'abc'" $BENCH --calls=abc
badnum "zk-bench CALLS 5x" "CALLS: '5x'" $BENCH 5x

# ---- other malformed options -------------------------------------------------
badnum "a missing value" "--config needs a value" $ZK ik 1.6 0.3 1.2 0 1 0 0 0 --config
badnum "zkd: a missing value (was: every option 'needs a value')" "--model needs a value" $ZKD --model
badnum "a flag with a value" "--all takes no value" $ZK ik 1.6 0.3 1.2 0 1 0 0 0 --all=1
badnum "zkd: a positional" "takes no positional arguments" $ZKD extra

# ---- --opt=value, the same as --opt value ------------------------------------
a=$($ZK ik 1.6 0.3 1.2 0 1 0 0 0 --config D | head -1)
b=$($ZK ik 1.6 0.3 1.2 0 1 0 0 0 --config=D | head -1)
[ -n "$a" ] && [ "$a" = "$b" ] && ok "--config=D equals --config D" || no "--config=D: '$b' vs '$a'"
$ZK model > "$tmp/nominal.model"
a=$($ZK fk $q --model "$tmp/nominal.model"); b=$($ZK fk $q --model="$tmp/nominal.model")
[ -n "$a" ] && [ "$a" = "$b" ] && ok "--model=FILE equals --model FILE" || no "--model=FILE"
a=$($ZK cond $q --mode=wrist); b=$($ZK cond $q --mode wrist)
[ -n "$a" ] && [ "$a" = "$b" ] && ok "--mode=wrist equals --mode wrist" || no "--mode=wrist"
$ZK genposes --setup="$SETUP" --val-every=0 --out="$tmp/p.csv" 2> /dev/null && [ -s "$tmp/p.csv" ] \
    && ok "genposes --setup=, --val-every=, --out=" || no "genposes with ="
badnum "wall --max-feval=5x names the option" "--max-feval: '5x'" $ZK wall --max-feval=5x
badnum "zkd --model=FILE reaches the loader" "cannot open $tmp/nope.model" $ZKD --model="$tmp/nope.model"
badnum "zkd --log-level=loud" "--log-level: 'loud'" $ZKD --log-level=loud
# an LCM provider that does not exist: the URL reached the URL check (as
# zkd's, tools/lcm/lcm_url.c), no network
for form in "--lcm-url=bogus://x" "--lcm bogus://x" "--lcm=bogus://x"; do
    # shellcheck disable=SC2086
    $ZK wall --rows 1-1 $form > /dev/null 2> "$tmp/e"; rc=$?
    [ "$rc" -eq 2 ] && grep -q "zk wall: --lcm-url: LCM URL 'bogus://x': unknown provider 'bogus'" "$tmp/e" \
        && ok "zk wall $form reaches the URL check" || no "zk wall $form (exit $rc): $(cat "$tmp/e")"
done
$ZK send "$tmp/req.json" --lcm-url=bogus://y > /dev/null 2> "$tmp/e"; rc=$?
[ "$rc" -eq 2 ] && grep -q "zk send: --lcm-url: LCM URL 'bogus://y': unknown provider 'bogus'" "$tmp/e" \
    && ok "zk send --lcm-url=URL reaches the URL check" || no "zk send --lcm-url= (exit $rc)"
# the clients refuse what zkd refuses: a misspelt option would silently
# send at ttl 0 (LCM only warns), an empty URL would silently be the default
# (each in a network namespace of its own, no interface up: a check that
# let one through sends nothing anywhere)
expect_error "zk send: a misspelt LCM URL option is refused" 2 \
    "zk send: --lcm-url: LCM URL 'udpm://239.255.76.67:7667?tll=1': unknown option 'tll'" \
    unshare -n $ZK send "$tmp/req.json" --lcm-url 'udpm://239.255.76.67:7667?tll=1'
expect_error "zk status: an empty --lcm-url is refused" 2 "zk status: --lcm-url: empty" unshare -n $ZK status --lcm-url ''
expect_error "zk status: a malformed LCM_DEFAULT_URL is refused, naming it" 2 \
    "zk status: LCM_DEFAULT_URL: LCM URL 'udpm://1.2.3.4:7667': 1.2.3.4 is not a multicast address" \
    unshare -n env LCM_DEFAULT_URL='udpm://1.2.3.4:7667' $ZK status
expect_error "zkd: an empty --lcm-url is refused" 2 "zkd: --lcm-url: empty" unshare -n $ZKD --lcm-url ''
expect_error "zk wall: a malformed --lcm-url is refused before any cycle" 2 \
    "zk wall: --lcm-url: LCM URL 'udpm://239.255.76.67:0': port '0' is not 1-65535" \
    unshare -n $ZK wall --lcm-url 'udpm://239.255.76.67:0'

# ---- positionals -------------------------------------------------------------
a=$($ZK fk -0.5 0 0 0 0 0 0) && [ -n "$a" ] && ok "a negative positional (-0.5)" || no "fk -0.5"
b=$($ZK fk -- -0.5 0 0 0 0 0 0)
[ "$a" = "$b" ] && ok "-- ends the options" || no "fk -- -0.5: '$b'"
a=$($ZK loss "$tmp/req.json" -.1 0 .2) && [ -n "$a" ] && ok "zk loss with -.1 as a track value" || no "loss -.1"

# ---- "-" for standard input wherever a file is read --------------------------
[ "$($ZK optimize - < "$tmp/req.json" | sed "s/\"elapsed_s\":[^,]*//")" = \
  "$($ZK optimize "$tmp/req.json" | sed "s/\"elapsed_s\":[^,]*//")" ] \
    && ok "zk optimize - reads the request from stdin" || no "optimize -"
[ "$($ZK intervals - < "$tmp/req.json")" = "$($ZK intervals "$tmp/req.json")" ] \
    && ok "zk intervals -" || no "intervals -"
[ "$($ZK fk $q --model - < "$tmp/nominal.model")" = "$($ZK fk $q)" ] \
    && ok "--model - reads the model from stdin" || no "--model -"
$ZK genposes --setup - --val-every 0 < "$SETUP" 2> /dev/null | cmp -s - "$tmp/p.csv" \
    && ok "genposes --setup -" || no "genposes --setup -"
$ZK simulate-measurements - --setup "$SETUP" --out "$tmp/m.csv" < "$tmp/p.csv" && [ -s "$tmp/m.csv" ] \
    && ok "simulate-measurements reads POSES.csv from stdin" || no "simulate -"
$ZK calibrate - --setup "$SETUP" --out "$tmp/c.model" --quiet < "$tmp/m.csv" > /dev/null && [ -s "$tmp/c.model" ] \
    && ok "calibrate reads the measurements from stdin" || no "calibrate -"

# ---- a file that cannot be opened (defect: ZK_EINVAL without a reason) ------
ZK_EXPECT_QUIET=1 expect_error "a missing model file" 2 \
    "zk fk: cannot open $tmp/nope.model: No such file or directory" $ZK fk $q --model "$tmp/nope.model"
ZK_EXPECT_QUIET=1 expect_error "zkd: a missing model file" 2 \
    "zkd: cannot open $tmp/nope.model: No such file or directory" $ZKD --model "$tmp/nope.model"
ZK_EXPECT_QUIET=1 expect_error "a missing request file" 2 \
    "cannot open $tmp/nope.json: No such file or directory" $ZK optimize "$tmp/nope.json"
ZK_EXPECT_QUIET=1 expect_error "a missing setup file" 2 \
    "cannot open $tmp/nope.json: No such file or directory" $ZK genposes --setup "$tmp/nope.json"
ZK_EXPECT_QUIET=1 expect_error "a directory as the model" 2 \
    "cannot read $tmp: Is a directory" $ZK fk $q --model "$tmp"

# positional numbers are plain decimals: no leading blank, no hex float
ZK_EXPECT_QUIET=1 expect_error "a positional with a leading blank" 2 "q6: ' 1' is not" $ZK fk 0 0 0 0 0 0 ' 1'
ZK_EXPECT_QUIET=1 expect_error "a hexadecimal positional" 2 "q6: '0x10' is not" $ZK fk 0 0 0 0 0 0 0x10
# zk send refuses before it opens LCM: ids that would overflow, channels
# longer than LCM's 63 characters (zkd would answer on its default one)
ZK_EXPECT_QUIET=1 expect_error "zk send: --id + --repeat overflow" 2 "overflows" \
    $ZK send tests/data/brick_cycle.json --id 9223372036854775807 --repeat 2 --lcm-url memq://
ZK_EXPECT_QUIET=1 expect_error "zk send: a reply channel over 63 characters" 2 "--reply-channel: longer than" \
    $ZK send tests/data/brick_cycle.json --reply-channel "$(printf 'r%.0s' $(seq 64))" --lcm-url memq://

# ---- the one die (tools/README.md, Errors): each front's bytes, exit 2 -----------
die_is() { # NAME WANT CMD...: stderr is exactly WANT and a newline, exit 2
    local name=$1 want=$2; shift 2
    "$@" > /dev/null 2> "$tmp/die.err"
    local rc=$?
    [ "$rc" -eq 2 ] && [ "$(cat "$tmp/die.err")" = "$want" ] && [ "$(tail -c 1 "$tmp/die.err" | od -An -c | tr -d ' ')" = '\n' ] \
        && ok "$name" || no "$name (exit $rc, stderr: $(head -c 300 "$tmp/die.err"))"
}
die_is "die: zk CMD (zk_cli_die)" "zk fk: want 7 joint values q0 .. q6, got 1" $ZK fk 1
die_is "die: zkd (zk_opt_die)" "zkd: takes no positional arguments ('x'; see zkd --help)" $ZKD x
die_is "die: the option layer" "zk-bench: unknown option --x (see zk-bench --help)" $BENCH --x
[ -w /dev/full ] && die_is "die: a failed write" "zk fk: stdout: write error: No space left on device" \
    sh -c "exec $ZK fk $q > /dev/full"

echo "check_options: $fails failures"
exit $((fails > 0))
