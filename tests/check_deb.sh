#!/usr/bin/env bash
# tests/check_deb.sh BUILD - `make deb` and `make install`/`uninstall`
# (tools/deb/README.md): the package builds from the tree; lintian reports
# no error; its control fields (Depends = the packages of the libraries zk
# and zkd link, from dpkg-shlibdeps; the version; the conffile; no unit
# enabled); what its maintainer scripts do with zkd.service (with stubs
# that record the calls, systemd running or not); its files extracted run (zk fk, zkd --help, the model, the
# library through its pkg-config file, the generated C types, the Python
# client); the manual pages (every zk command's options, what "SPEC n"
# means); systemd-analyze verify accepts the unit in the extracted tree;
# its file list and contents are make install PREFIX=/usr's plus the
# Debian-only files; make uninstall removes exactly what make install put
# there and keeps a model that is no longer the nominal one.
set -u
B=${1:-build}
ZK=$(realpath "$B/bin/zk")
PY=$(cd "$B" && pwd)/venv/bin/python # not realpath: the venv is its symlink
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
. tests/checklib.sh

for t in dpkg-deb dpkg-shlibdeps lintian systemd-analyze help2man; do
    command -v "$t" > /dev/null || { no "$t is missing (tools/scripts/install-deps.sh)"; exit 1; }
done
ma=$(cc -print-multiarch)
upstream=$(sed -n 's/^#define ZK_VERSION "\(.*\)"/\1/p' include/zednik/zednik.h)

# --- the package
deb=$(tools/deb/build-deb.sh "$B" 2> "$tmp/build.err" | tail -1)
if [ -f "$deb" ]; then
    ok "make deb's script built $deb ($(stat -c %s "$deb") bytes)"
else
    no "the package did not build: $(tail -5 "$tmp/build.err")"
    exit 1
fi
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = zednik ] && [ "$(field Version)" = "$upstream-1" ] &&
    [ "$(field Architecture)" = "$(dpkg-architecture -qDEB_HOST_ARCH)" ] &&
    ok "zednik $(field Version) $(field Architecture): the version is ZK_VERSION $upstream" ||
    no "control: $(field Package) $(field Version) $(field Architecture), ZK_VERSION $upstream"

lintian --no-tag-display-limit "$deb" > "$tmp/lintian" 2>&1
errs=$(grep -c '^E: ' "$tmp/lintian")
warns=$(grep -c '^W: ' "$tmp/lintian")
[ "$errs" -eq 0 ] && ok "lintian: no errors ($warns warnings)" ||
    no "lintian: $errs errors: $(grep '^E: ' "$tmp/lintian" | head -5 | tr '\n' ' ')"
grep '^[WE]: ' "$tmp/lintian" | sed 's/^/    lintian: /'

# Depends: exactly the packages of the libraries zk and zkd need, and python3
x=$tmp/x
mkdir -p "$x"
dpkg-deb -x "$deb" "$x"
need=$(for b in "$x/usr/bin/zk" "$x/usr/bin/zkd"; do
    for lib in $(readelf -d "$b" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
        path=$(ldd "$b" | awk -v l="$lib" '$1 == l {print $3}')
        # dpkg knows a library by the path it shipped (/lib on merged /usr)
        { dpkg-query -S "$path" 2>/dev/null || dpkg-query -S "$(realpath "$path")"; } | head -1 | sed 's/[:,].*//'
    done
done | sort -u | tr '\n' ' ')
deps=$(field Depends | tr ',' '\n' | sed 's/^ *//; s/ .*//' | grep -vx python3 | sort -u | tr '\n' ' ')
[ -n "$need" ] && [ "$need" = "$deps" ] && field Depends | grep -q 'python3' &&
    ok "Depends: the packages of the linked libraries ($deps) and python3" ||
    no "Depends '$(field Depends)'; the libraries are in: $need"
grep -q 'libccd\|libspqr\|libjansson' <<< "$(ldd "$x/usr/bin/zkd")" &&
    no "the packaged zkd links the calibrator's or JSON libraries" ||
    ok "the packaged zkd links no SuiteSparse, libccd or jansson"

dpkg-deb -c "$deb" | awk '$2 != "root/root" {bad++} END {exit bad > 0}' &&
    ok "every file of the package is root/root (dpkg-deb --root-owner-group)" ||
    no "files not owned by root: $(dpkg-deb -c "$deb" | awk '$2 != "root/root"' | head -3)"
dpkg-deb -e "$deb" "$tmp/ctl"
[ "$(cat "$tmp/ctl/conffiles" 2>/dev/null)" = /etc/zednik/cell.model ] &&
    ok "conffiles: /etc/zednik/cell.model" || no "conffiles: $(cat "$tmp/ctl/conffiles" 2>/dev/null)"
modes=$(dpkg-deb --ctrl-tarfile "$deb" | tar -tvf - | awk '$6 ~ /post|pre/ {print $1, $6}' | sort | tr '\n' ' ')
[ "$modes" = "-rwxr-xr-x ./postinst -rwxr-xr-x ./postrm -rwxr-xr-x ./prerm " ] &&
    ok "the maintainer scripts postinst, prerm, postrm, mode 755" || no "maintainer scripts: $modes"
[ -e "$x/etc/systemd" ] && no "the package ships an enable link of zkd.service" ||
    ok "the package ships no enable link (zkd.service is not enabled)"

# --- the maintainer scripts' behaviour: dh_installsystemd --no-enable
# --no-start's (tools/deb/README.md). Each script runs with sh in a private
# mount namespace: a tmpfs on /run, with /run/systemd/system (systemd is
# running) or without (a chroot); stubs of the tools it may call first on
# PATH and bound over /usr/bin's, or (HELPERS=no) a file that is not
# executable bound there (`[ -x /usr/bin/deb-systemd-helper ]` is false);
# each stub appends its command line to $tmp/calls. deb-systemd-helper's
# `debian-installed` and `was-enabled` answer $ZK_STUB_INSTALLED and
# $ZK_STUB_ENABLED (0 yes, 1 no).
mkdir -p "$tmp/stubs"
MAINT_TOOLS="systemctl deb-systemd-helper deb-systemd-invoke py3compile py3clean"
for t in $MAINT_TOOLS; do
    cat > "$tmp/stubs/$t" <<'EOF'
#!/bin/sh
echo "${0##*/} $*" >> "$ZK_STUB_LOG"
case "${0##*/} $*" in
"deb-systemd-helper debian-installed "*) exit "${ZK_STUB_INSTALLED:-1}" ;;
"deb-systemd-helper --quiet was-enabled "*) exit "${ZK_STUB_ENABLED:-1}" ;;
esac
exit 0
EOF
    chmod 755 "$tmp/stubs/$t"
done
echo "not installed" > "$tmp/absent"
# maint SYSTEMD HELPERS SCRIPT ARGS..: its exit status, its calls in $tmp/calls
maint() {
    : > "$tmp/calls"
    ZK_STUB_LOG=$tmp/calls unshare -rm sh -c '
        sysd=$1 helpers=$2 stubs=$3 absent=$4; shift 4
        mount -t tmpfs tmpfs /run || exit 99
        if [ "$sysd" = yes ]; then mkdir -p /run/systemd/system; fi
        for t in '"$MAINT_TOOLS"'; do
            [ -e "/usr/bin/$t" ] || continue
            if [ "$helpers" = yes ]; then src=$stubs/$t; else src=$absent; fi
            mount --bind "$src" "/usr/bin/$t" || exit 99
        done
        PATH=$stubs:/usr/bin:/bin exec env -u DPKG_ROOT sh "$@"' \
        sh "$1" "$2" "$tmp/stubs" "$tmp/absent" "$tmp/ctl/$3" "${@:4}" > "$tmp/maint.out" 2>&1
}
called() { grep -qxF "$1" "$tmp/calls"; }
calls() { tr '\n' ';' < "$tmp/calls"; }
sd_calls() { grep -c 'systemctl\|deb-systemd' "$tmp/calls"; }
[ -x /usr/bin/deb-systemd-helper ] && [ -x /usr/bin/deb-systemd-invoke ] ||
    no "init-system-helpers' deb-systemd-helper, deb-systemd-invoke are missing (the guards below prove less)"
maint yes yes postinst configure
rc=$?
[ "$rc" -eq 0 ] && called "systemctl --system daemon-reload" && called "deb-systemd-helper update-state zkd.service" &&
    ! grep -q 'deb-systemd-invoke\|systemctl .*start\|helper enable' "$tmp/calls" &&
    ok "postinst configure (fresh install): daemon-reload, the unit's state recorded, zkd neither enabled nor started" ||
    no "postinst configure (fresh install): exit $rc, calls: $(calls) $(head -2 "$tmp/maint.out")"
ZK_STUB_INSTALLED=0 maint yes yes postinst configure "$upstream-1"
rc=$?
[ "$rc" -eq 0 ] && [ "$(grep -xF -e 'systemctl --system daemon-reload' -e 'deb-systemd-invoke try-restart zkd.service' "$tmp/calls" |
    tr '\n' ';')" = "systemctl --system daemon-reload;deb-systemd-invoke try-restart zkd.service;" ] &&
    ! called "deb-systemd-helper enable zkd.service" && ! grep -q 'invoke start\|invoke restart' "$tmp/calls" &&
    ok "postinst configure $upstream-1 (upgrade): daemon-reload, then try-restart (a running zkd restarts, a stopped one stays stopped)" ||
    no "postinst configure on upgrade: exit $rc, calls: $(calls) $(head -2 "$tmp/maint.out")"
ZK_STUB_INSTALLED=0 ZK_STUB_ENABLED=0 maint yes yes postinst configure "$upstream-1"
rc=$?
[ "$rc" -eq 0 ] && called "deb-systemd-helper enable zkd.service" && called "deb-systemd-invoke try-restart zkd.service" &&
    ok "postinst on upgrade of an enabled zkd: its enable links refreshed (deb-systemd-helper enable), try-restart" ||
    no "postinst on upgrade of an enabled zkd: exit $rc, calls: $(calls)"
maint yes yes prerm remove
rc=$?
[ "$rc" -eq 0 ] && called "deb-systemd-invoke stop zkd.service" && called "py3clean -p zednik" &&
    ok "prerm remove: stops zkd (deb-systemd-invoke stop), cleans the byte-code" ||
    no "prerm remove: exit $rc, calls: $(calls) $(head -2 "$tmp/maint.out")"
maint yes yes prerm upgrade "$upstream-1"
rc=$?
[ "$rc" -eq 0 ] && [ "$(sd_calls)" -eq 0 ] && ok "prerm upgrade: zkd keeps running until postinst restarts it" ||
    no "prerm upgrade: exit $rc, calls: $(calls)"
maint yes yes postrm remove
rc=$?
[ "$rc" -eq 0 ] && called "systemctl --system daemon-reload" && ! grep -q 'helper purge' "$tmp/calls" &&
    ok "postrm remove: daemon-reload (systemd forgets the deleted unit), the enable state kept" ||
    no "postrm remove: exit $rc, calls: $(calls) $(head -2 "$tmp/maint.out")"
maint yes yes postrm purge
rc=$?
[ "$rc" -eq 0 ] && called "deb-systemd-helper purge zkd.service" &&
    ok "postrm purge: the enable links and their state go (deb-systemd-helper purge)" ||
    no "postrm purge: exit $rc, calls: $(calls) $(head -2 "$tmp/maint.out")"
# without a running systemd (a chroot, an image build): no systemctl, no
# deb-systemd-invoke; without init-system-helpers either: no call at all
bad=""
for h in yes no; do
    for a in "postinst configure" "postinst configure $upstream-1" "prerm remove" "prerm upgrade $upstream-1" \
             "postrm remove" "postrm purge"; do
        ZK_STUB_INSTALLED=0 ZK_STUB_ENABLED=0 maint no "$h" $a
        rc=$?
        if [ "$h" = yes ]; then n=$(grep -c 'systemctl\|deb-systemd-invoke' "$tmp/calls"); else n=$(sd_calls); fi
        [ "$rc" -eq 0 ] && [ "$n" -eq 0 ] || bad="$bad [helpers $h: $a: exit $rc, $(calls)]"
    done
done
[ -z "$bad" ] &&
    ok "without /run/systemd/system every script exits 0 and calls neither systemctl nor deb-systemd-invoke; without deb-systemd-helper too, no call at all" ||
    no "without systemd:$bad"

# --- the extracted files run
[ "$("$x/usr/bin/zk" fk 0 0 0 0 0 0 0)" = "$("$ZK" fk 0 0 0 0 0 0 0)" ] &&
    ok "the packaged zk fk 0 0 0 0 0 0 0: $("$x/usr/bin/zk" fk 0 0 0 0 0 0 0)" || no "the packaged zk fk"
"$x/usr/bin/zkd" --help > "$tmp/zkd.help" 2>&1 && head -1 "$tmp/zkd.help" | grep -q '^usage: zkd' &&
    ok "the packaged zkd --help" || no "the packaged zkd --help: $(head -2 "$tmp/zkd.help")"
"$x/usr/bin/zk" model > "$tmp/nominal" &&
    cmp -s "$tmp/nominal" "$x/etc/zednik/cell.model" && cmp -s "$tmp/nominal" "$x/usr/share/zednik/nominal.model" &&
    "$x/usr/bin/zk" fk --model "$x/etc/zednik/cell.model" 0 0 0 0 0 0 0 > /dev/null &&
    ok "/etc/zednik/cell.model is the nominal model as zk model writes it, and reads back" ||
    no "the packaged model"
strip_t() { sed 's/"elapsed_s":[^,]*,//'; }
ex=$x/usr/share/zednik/examples/brick_cycle.json
[ -n "$("$ZK" optimize tests/data/brick_cycle.json | strip_t)" ] &&
    [ "$("$x/usr/bin/zk" optimize --model "$x/etc/zednik/cell.model" "$ex" | strip_t)" = \
      "$("$ZK" optimize tests/data/brick_cycle.json | strip_t)" ] &&
    ok "the packaged zk optimize of the packaged example on the packaged model answers as the build's" ||
    no "the packaged zk optimize of $ex"
# the wall study's plots: the packaged script (gnuplot recommended: dpkg-shlibdeps cannot see it)
field Recommends | grep -q '^gnuplot-nox | gnuplot$' && ok "Recommends: gnuplot-nox | gnuplot (wall-plots.sh)" ||
    no "Recommends: '$(field Recommends)'"
ws=$x/usr/share/zednik/scripts/wall-plots.sh
"$x/usr/bin/zk" wall --model "$x/etc/zednik/cell.model" --rows 6-6 --max-feval 5 --out "$tmp/wp" > /dev/null 2>&1 &&
    [ -x "$ws" ] && (cd / && "$ws" "$tmp/wp") > "$tmp/wp.txt" 2>&1 && [ -s "$tmp/wp/cycles.png" ] &&
    [ "$(grep -c '\.png$' "$tmp/wp.txt")" -eq 3 ] &&
    ok "the packaged wall-plots.sh draws the packaged zk wall's plots" || no "the packaged wall-plots.sh: $(tail -2 "$tmp/wp.txt")"
# the calibration's example setup, as the README's commands use it
cs=$x/usr/share/zednik/examples/calib_setup.json
cmp -s "$cs" tests/data/calib_setup.json && "$x/usr/bin/zk" genposes --setup "$cs" --out "$tmp/poses.csv" 2> /dev/null &&
    [ "$(wc -l < "$tmp/poses.csv")" -gt 100 ] && ok "the packaged example setup plans poses (zk genposes --setup $cs)" ||
    no "the packaged calib_setup.json"
grep -q "^ExecStart=/usr/bin/zkd .*/etc/zednik/cell.model" "$x/lib/systemd/system/zkd.service" &&
    ok "the unit runs /usr/bin/zkd on /etc/zednik/cell.model" ||
    no "the unit's ExecStart: $(grep ExecStart "$x/lib/systemd/system/zkd.service")"
# the library, through its pkg-config file, in the extracted tree
cat > "$tmp/fk.c" <<'EOF'
#include <stdio.h>
#include <zednik/zednik.h>
int main(void)
{
    zk_model_t m;
    zk_model_nominal(&m);
    zk_tf_t p;
    double q[ZK_NJ] = {0};
    if (zk_fk_tool(&m, q, &p) != ZK_OK) return 1;
    printf("%s %.6f %.6f %.6f\n", ZK_VERSION, p.p[0], p.p[1], p.p[2]);
    return 0;
}
EOF
pc=$x/usr/lib/$ma/pkgconfig
flags=$(PKG_CONFIG_PATH=$pc PKG_CONFIG_SYSROOT_DIR=$x pkg-config --cflags --libs zednik 2>&1)
if cc -std=c11 -Wall -Werror "$tmp/fk.c" $flags -o "$tmp/fk" 2> "$tmp/cc.err" && "$tmp/fk" > "$tmp/fk.out"; then
    read -r v px py pz < "$tmp/fk.out"
    read -r zx zy zz _ <<< "$("$ZK" fk 0 0 0 0 0 0 0)"
    python3 -c "import sys; a = [float(s) for s in sys.argv[1:4]]; b = [float(s) for s in sys.argv[4:7]]
sys.exit(max(abs(u - w) for u, w in zip(a, b)) > 1e-6)" "$px" "$py" "$pz" "$zx" "$zy" "$zz" &&
        [ "$v" = "$upstream" ] && [ "$(PKG_CONFIG_PATH=$pc pkg-config --modversion zednik)" = "$upstream" ] &&
        ok "a program on the packaged headers and libzednik.a (pkg-config: $flags) computes zk fk's pose" ||
        no "the program on the packaged library printed $(cat "$tmp/fk.out")"
else
    no "compiling against the packaged library ($flags): $(head -3 "$tmp/cc.err")"
fi
for c in "$x"/usr/share/zednik/c/*.c; do
    cc -std=c11 -c -w -I"$x/usr/share/zednik/c" "$c" -o "$tmp/lcmtype.o" 2>> "$tmp/cc.err" || no "compiling $c"
done
ok "the packaged generated C types compile"
for l in "$x"/usr/share/zednik/lcmtypes/*.lcm; do cmp -s "$l" "lcmtypes/$(basename "$l")" || no "$l differs from the tree's"; done
# the packaged Python client and types (LCM's bindings from the test venv)
where=$(PYTHONDONTWRITEBYTECODE=1 PYTHONPATH=$x/usr/lib/python3/dist-packages "$PY" -c \
    'import zednik_client, zednik; print(zednik_client.__file__, zednik.__file__)')
[ "$where" = "$x/usr/lib/python3/dist-packages/zednik_client.py $x/usr/lib/python3/dist-packages/zednik/__init__.py" ] &&
    ok "Python finds the packaged client and types in dist-packages" || no "Python imported: $where"
PYTHONDONTWRITEBYTECODE=1 PYTHONPATH=$x/usr/lib/python3/dist-packages "$PY" tests/pyclient_tool.py memq > "$tmp/memq" 2>&1 &&
    ok "the packaged client's in-process round trips ($(grep -c '^PASS' "$tmp/memq") checks)" ||
    no "the packaged client: $(grep -v '^PASS' "$tmp/memq" | head -3)"

# --- the manual pages: one per program; zk's has every command with every
# option of its --help, and both say what "SPEC n" means
render() { MANWIDTH=250 man --nh --nj -l "$1" 2> "$tmp/man.err" | col -bx; }
render "$x/usr/share/man/man1/zk.1.gz" > "$tmp/zk.txt"
render "$x/usr/share/man/man1/zkd.1.gz" > "$tmp/zkd.txt"
cmds=$("$ZK" --help | awk '/^commands:$/ { f = 1; next } /^$/ { f = 0 } f { print $1 }')
missing="" n=0
for c in $cmds; do
    # the command's subsection: from its heading "zk COMMAND ..." to the next heading
    awk -v h="   zk $c" '$0 == h || index($0, h " ") == 1 { f = 1; next } f && /^ ? ? ?[^ ]/ { exit } f' \
        "$tmp/zk.txt" > "$tmp/block"
    [ -s "$tmp/block" ] || { missing="$missing [zk $c: no subsection]"; continue; }
    for o in $("$ZK" "$c" --help | sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p'); do
        n=$((n + 1))
        grep -qE -- "^ {7}$o( |$)" "$tmp/block" || missing="$missing [zk $c $o]"
    done
done
for o in $("$B/bin/zkd" --help | sed -n 's/^  \(--[a-z0-9-]*\).*/\1/p'); do
    n=$((n + 1))
    grep -qE -- "^ {7}$o( |$)" "$tmp/zkd.txt" || missing="$missing [zkd $o]"
done
[ -n "$cmds" ] && [ -z "$missing" ] &&
    ok "zk.1 has a subsection per command ($(echo $cmds | wc -w)) with every option of its --help, zkd.1 every zkd option ($n options)" ||
    no "the manual pages lack:$missing"
bad=""
for p in zk zkd; do
    tr -s ' \n' ' ' < "$tmp/$p.txt" | grep -qF '"SPEC n" and "section n" in this page name section n of the reference' &&
        grep -qF /usr/share/doc/zednik/reference.md "$tmp/$p.txt" || bad="$bad $p.1: no word on SPEC n;"
    grep -qi 'five criteria' "$tmp/$p.txt" && bad="$bad $p.1 says \"the five criteria\";"
done
[ -z "$bad" ] && [ ! -s "$tmp/man.err" ] &&
    ok "zk.1, zkd.1: \"SPEC n\" is section n of /usr/share/doc/zednik/reference.md; neither says \"the five criteria\"" ||
    no "manual pages:$bad $(head -2 "$tmp/man.err")"

# --- systemd-analyze verify: in a scratch root of the extracted package,
# the host's systemd units (the targets the unit names) and the host's
# programs of Exec lines other than the package's (ExecReload's kill)
r=$tmp/root
cp -a "$x" "$r"
mkdir -p "$r/usr/lib/systemd"
cp -a /usr/lib/systemd/system "$r/usr/lib/systemd/"
for c in $(sed -n 's/^Exec[A-Za-z]*=[-@:+!]*\([^ ]*\).*/\1/p' "$x/lib/systemd/system/zkd.service"); do
    [ -e "$r$c" ] || install -D "$(realpath "$c")" "$r$c"
done
systemd-analyze verify --root="$r" /lib/systemd/system/zkd.service > "$tmp/verify" 2>&1 &&
    ok "systemd-analyze verify accepts the packaged unit" || no "systemd-analyze verify: $(head -3 "$tmp/verify")"
mv "$r/usr/bin/zkd" "$r/zkd.moved"
systemd-analyze verify --root="$r" /lib/systemd/system/zkd.service > "$tmp/verify" 2>&1 &&
    no "systemd-analyze verify accepts a unit whose zkd is missing" ||
    ok "systemd-analyze verify refuses the unit when /usr/bin/zkd is missing (the check can fail)"

# --- the file list: make install PREFIX=/usr plus the Debian-only files
inst=$tmp/inst
make --no-print-directory -s install PREFIX=/usr DESTDIR="$inst" B="$B" > "$tmp/install.log" 2>&1 ||
    no "make install PREFIX=/usr: $(tail -3 "$tmp/install.log")"
list() { (cd "$1" && find . \( -type f -o -type l \) -printf '%P %m\n' | LC_ALL=C sort); }
DEBIAN_ONLY="usr/share/doc/zednik/copyright usr/share/doc/zednik/changelog.Debian.gz usr/share/lintian/overrides/zednik"
list "$x" > "$tmp/deb.list"
list "$inst" > "$tmp/inst.list"
for f in $DEBIAN_ONLY; do
    grep -q "^$f 644$" "$tmp/deb.list" || no "the package lacks $f"
done
grep -vE "^($(echo $DEBIAN_ONLY | tr ' ' '|')) " "$tmp/deb.list" > "$tmp/deb.mapped"
if cmp -s "$tmp/deb.mapped" "$tmp/inst.list"; then
    ok "the package's files (and modes) are make install PREFIX=/usr's ($(wc -l < "$tmp/inst.list") files) plus $(echo $DEBIAN_ONLY | wc -w) Debian-only ones"
else
    no "file lists differ (< package, > make install): $(diff "$tmp/deb.mapped" "$tmp/inst.list" | grep '^[<>]' | head -5 | tr '\n' ' ')"
fi
# the same bytes, the ELF files once both are stripped alike
differ=""
while read -r f _; do
    a=$x/$f b=$inst/$f
    if [ "$(head -c 4 "$b" | od -An -c | tr -d ' ')" = 177ELF ] || [[ $f == *.a ]]; then
        strip --strip-unneeded -R .comment -R .note --enable-deterministic-archives -o "$tmp/s.a" "$a" 2>/dev/null
        strip --strip-unneeded -R .comment -R .note --enable-deterministic-archives -o "$tmp/s.b" "$b" 2>/dev/null
        cmp -s "$tmp/s.a" "$tmp/s.b" || differ="$differ $f"
    else
        cmp -s "$a" "$b" || differ="$differ $f"
    fi
done < "$tmp/inst.list"
[ -z "$differ" ] && ok "every packaged file has make install's bytes (ELF: once stripped)" || no "contents differ:$differ"
grep -q "^Version: $upstream$" "$inst/usr/lib/$ma/pkgconfig/zednik.pc" &&
    grep -q "^libdir=/usr/lib/$ma$" "$inst/usr/lib/$ma/pkgconfig/zednik.pc" &&
    ok "zednik.pc: version $upstream, libdir /usr/lib/$ma" || no "zednik.pc: $(cat "$inst/usr/lib/$ma/pkgconfig/zednik.pc")"

# --- make uninstall removes exactly that (and what Python compiled of it)
PYTHONDONTWRITEBYTECODE= PYTHONPATH=$inst/usr/lib/python3/dist-packages "$PY" -c 'import zednik_client' 2>/dev/null
[ -n "$(find "$inst" -name '*.pyc' | head -1)" ] || no "importing the installed client wrote no .pyc (the uninstall check below proves less)"
make --no-print-directory -s uninstall PREFIX=/usr DESTDIR="$inst" > "$tmp/uninstall.log" 2>&1
left=$(cd "$inst" && find . \( -type f -o -type l \) | head -5)
ours=$(cd "$inst" && find . -type d -name '*zednik*' | head -5)
[ -z "$left" ] && [ -z "$ours" ] && ok "make uninstall removes every file and zednik directory make install made" ||
    no "left after make uninstall: $left $ours"
# a calibrated model stays, in both directions
inst2=$tmp/inst2
make --no-print-directory -s install PREFIX=/opt/zednik DESTDIR="$inst2" B="$B" > "$tmp/install2.log" 2>&1
m=$inst2/opt/zednik/etc/zednik/cell.model
grep -q "^ExecStart=/opt/zednik/bin/zkd .*--model /opt/zednik/etc/zednik/cell.model" \
    "$inst2/opt/zednik/lib/systemd/system/zkd.service" && [ -f "$inst2/opt/zednik/lib/libzednik.a" ] &&
    [ -f "$m" ] && [ -f "$inst2/opt/zednik/lib/python3/dist-packages/zednik_client.py" ] &&
    ok "make install PREFIX=/opt/zednik: the unit runs /opt/zednik/bin/zkd on /opt/zednik/etc/zednik/cell.model" ||
    no "make install PREFIX=/opt/zednik: $(grep ExecStart "$inst2/opt/zednik/lib/systemd/system/zkd.service" 2>&1)"
echo "# calibrated" >> "$m"
make --no-print-directory install PREFIX=/opt/zednik DESTDIR="$inst2" B="$B" > "$tmp/install3.log" 2>&1
tail -1 "$m" | grep -q '^# calibrated$' && grep -q "keeping .*cell.model" "$tmp/install3.log" &&
    ok "make install keeps an existing cell.model" || no "make install overwrote the cell's model"
make --no-print-directory uninstall PREFIX=/opt/zednik DESTDIR="$inst2" > "$tmp/uninstall2.log" 2>&1
left=$(cd "$inst2" && find . \( -type f -o -type l \) -printf '%P\n')
[ "$left" = opt/zednik/etc/zednik/cell.model ] && grep -q "keeping .*cell.model" "$tmp/uninstall2.log" &&
    ok "make uninstall keeps a cell.model that is not the nominal one, and says so" ||
    no "after make uninstall of a calibrated cell: $(echo $left)"

[ "$fails" -eq 0 ]
