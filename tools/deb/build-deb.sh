#!/usr/bin/env bash
# tools/deb/build-deb.sh BUILD - `make deb`: the Debian binary package
# BUILD/zednik_VERSION_ARCH.deb from the tree, no network, as a normal
# user. The package's tree is `make install PREFIX=/usr` (Debian's paths:
# the Makefile's directory variables), plus what only Debian has:
#   DEBIAN/control     from tools/deb/control; Depends computed by
#                      dpkg-shlibdeps on zk and zkd, Installed-Size by
#                      dpkg-gencontrol (in a scratch debian/ folder)
#   DEBIAN/conffiles   /etc/zednik/cell.model
#   DEBIAN/postinst, prerm, postrm   py3compile / py3clean of the Python
#                      files; zkd.service as dh_installsystemd --no-enable
#                      --no-start: daemon-reload, try-restart on upgrade,
#                      stop on remove, purge of its enable links
#   DEBIAN/md5sums
#   usr/share/doc/zednik/copyright, changelog.Debian.gz
#   usr/share/lintian/overrides/zednik (each override with its reason)
# and the ELF files stripped as dh_strip does (the only files whose bytes
# differ from make install's). Version: ZK_VERSION (include/zednik/zednik.h)
# and the Debian revision of tools/deb/changelog, which must agree.
# Prints the package's path on the last line.
set -euo pipefail
B=${1:-build}
cd "$(dirname "$0")/../.."
die() { echo "build-deb: $*" >&2; exit 1; }
for t in dpkg-deb dpkg-shlibdeps dpkg-gencontrol dpkg-architecture strip; do
    command -v "$t" > /dev/null || die "$t is missing (tools/scripts/install-deps.sh installs dpkg-dev)"
done
upstream=$(sed -n 's/^#define ZK_VERSION "\(.*\)"/\1/p' include/zednik/zednik.h)
version=$(sed -n '1s/^zednik (\([^)]*\)).*/\1/p' tools/deb/changelog)
[ "${version%-*}" = "$upstream" ] ||
    die "tools/deb/changelog is at $version, ZK_VERSION is $upstream: add a changelog entry $upstream-1"
arch=$(dpkg-architecture -qDEB_HOST_ARCH)
work=$B/deb
root=$work/root
rm -rf "$work"
mkdir -p "$work/src/debian"
umask 022

# the files: make install, Debian's paths
${MAKE:-make} --no-print-directory -s install PREFIX=/usr DESTDIR="$(realpath "$work")/root" B="$B" > "$work/install.log"
# stripped as dh_strip does (debug symbols stay in the build's binaries)
for f in "$root"/usr/bin/*; do
    strip --remove-section=.comment --remove-section=.note --strip-unneeded "$f"
done
for f in "$root"/usr/lib/*/libzednik.a; do
    strip --strip-debug --remove-section=.comment --remove-section=.note --enable-deterministic-archives "$f"
done
doc=$root/usr/share/doc/zednik
install -m 644 tools/deb/copyright "$doc/copyright"
gzip -9n < tools/deb/changelog > "$doc/changelog.Debian.gz"
chmod 644 "$doc/changelog.Debian.gz"
install -D -m 644 tools/deb/lintian-overrides "$root/usr/share/lintian/overrides/zednik"

# DEBIAN/: control with computed Depends, conffiles, maintainer scripts
install -d -m 755 "$root/DEBIAN"
install -m 644 tools/deb/conffiles "$root/DEBIAN/conffiles"
install -m 755 tools/deb/postinst tools/deb/prerm tools/deb/postrm "$root/DEBIAN/"
cp tools/deb/control "$work/src/debian/control"
cp tools/deb/changelog "$work/src/debian/changelog"
abs_root=$(realpath "$root")
( cd "$work/src" &&
  dpkg-shlibdeps -Tdebian/substvars -e"$abs_root/usr/bin/zk" -e"$abs_root/usr/bin/zkd" 2> shlibdeps.err ||
      { cat shlibdeps.err >&2; exit 1; }
  dpkg-gencontrol -pzednik -P"$abs_root" -Tdebian/substvars )
( cd "$root" && find . -path ./DEBIAN -prune -o -type f ! -path ./etc/\* -printf '%P\n' |
      LC_ALL=C sort | xargs md5sum > DEBIAN/md5sums )
chmod 644 "$root/DEBIAN/md5sums" "$root/DEBIAN/control"

deb=$B/zednik_${version}_${arch}.deb
dpkg-deb --root-owner-group -Zxz --build "$root" "$deb" > /dev/null
echo "$deb"
