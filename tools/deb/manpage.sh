#!/bin/sh
# tools/deb/manpage.sh PROGRAM NAME - the manual page of zk or zkd (roff, on
# stdout): help2man of `PROGRAM --help` with NAME as the page's one-line
# name, tools/deb/man.h2m (what "SPEC n" means, SEE ALSO) and, for a
# program with commands (zk: `zk --help` lists them), a COMMANDS section
# with every command's `zk COMMAND --help` (its usage, text and every
# option), so that one page per program has every option.
set -eu
prog=$1
name=$2
here=$(dirname "$0")
die() { echo "manpage.sh: $*" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# `zk --help`'s "commands:" block: one command a line, its name first
cmds=$("$prog" --help | awk '/^commands:$/ { f = 1; next } /^$/ { f = 0 } f { print $1 }')

# one command's --help as roff: its usage line a subsection, the text
# paragraphs, each option a .TP (the option bold, its argument italic);
# continuation lines (indented past the option column) join their option
help_roff='
function esc(s) {
    gsub(/\\/, "\\e", s)
    gsub(/-/, "\\-", s)
    if (s ~ /^[.'"'"']/) s = "\\&" s
    return s
}
NR == 1 { sub(/^usage: /, ""); print ".SS \"" esc($0) "\""; next }
/^options:$/ { opts = 1; print ".PP"; print "Options:"; next }
/^$/ { if (!opts) print ".PP"; next }
!opts { sub(/^ +/, ""); print esc($0); next }
/^  -/ {
    line = $0
    sub(/^  /, "", line)
    text = ""
    if (match(line, /   +/)) { text = substr(line, RSTART + RLENGTH); line = substr(line, 1, RSTART - 1) }
    opt = line; arg = ""
    if (match(line, / /)) { opt = substr(line, 1, RSTART - 1); arg = substr(line, RSTART + 1) }
    print ".TP"
    print "\\fB" esc(opt) "\\fR" (arg == "" ? "" : " \\fI" esc(arg) "\\fR")
    if (text != "") print esc(text)
    next
}
{ sub(/^ +/, ""); print esc($0) }
'
set -- -i "$here/man.h2m"
if [ -n "$cmds" ]; then
    set -- "$@" -i "$tmp/commands.h2m"
    {
        echo "[COMMANDS]"
        echo "Each command's arguments and options, as"
        echo ".B ${prog##*/} COMMAND \\-\\-help"
        echo "prints them."
        for c in $cmds; do
            "$prog" "$c" --help > "$tmp/help" || die "$prog $c --help failed"
            head -1 "$tmp/help" | grep -q "^usage: ${prog##*/} $c" || die "$prog $c --help: no usage line"
            awk "$help_roff" "$tmp/help"
            # a subcommand with options of its own, named in the command's
            # help as "zk COMMAND SUB --help" (zk job draw)
            for s in $(grep -o "${prog##*/} $c [a-z]* --help" "$tmp/help" | awk '{print $3}' | sort -u); do
                "$prog" "$c" "$s" --help > "$tmp/help_sub" || die "$prog $c $s --help failed"
                awk "$help_roff" "$tmp/help_sub"
            done
        done
    } > "$tmp/commands.h2m"
fi
help2man -N "$@" -n "$name" "$prog"
