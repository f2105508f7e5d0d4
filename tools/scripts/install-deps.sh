#!/usr/bin/env bash
# tools/scripts/install-deps.sh - installs the Debian packages zednik needs when any
# is missing. Idempotent and silent when everything is present; runs
# apt-get update only when it has something to install. `make test`,
# `make demo` and `make deps` call it before building, so they set up a
# fresh machine; other targets never do.
set -euo pipefail

# What each package is for:
#   gcc g++ make binutils pkg-config: build (g++ for the Eigen oracle test only)
#   libcmocka-dev: unit tests; valgrind: memcheck of every test
#   libeigen3-dev: the FK/Jacobian/cond oracle (tests only)
#   libjansson-dev: JSON requests and responses in the tools (not the core)
#   python3: the shell checks read JSON responses with it
#   clang, libclang-rt-14-dev: the libFuzzer target with ASan/UBSan
#   liblcm-dev, liblcm-bin: LCM (zkd, zk send, lcm-gen, lcm-logger/-logplayer)
#   iproute2, procps: the private network namespaces and RSS of the LCM tests
#   gnuplot-nox: the wall study's plots (tools/wall/wall-plots.sh)
#   libsuitesparse-dev: SPQR, the calibrator's least-squares solves
#   libccd-dev: MPR/GJK collision checks of the calibration poses
#   libsystemd-dev: zkd's sd_notify (readiness, watchdog); systemd: systemd-analyze verify of the unit
#   dpkg-dev: make deb (dpkg-shlibdeps computes Depends, dpkg-gencontrol the control file)
#   lintian: check_deb.sh lints the package
#   help2man: the manual pages of zk and zkd from their --help (make install, make deb)
PKGS=(gcc g++ make binutils pkg-config libcmocka-dev valgrind libeigen3-dev libjansson-dev
      python3 clang libclang-rt-14-dev liblcm-dev liblcm-bin iproute2 procps python3-venv gnuplot-nox
      libsuitesparse-dev libccd-dev libsystemd-dev systemd dpkg-dev lintian help2man)

# Test side only: LCM's Python bindings from PyPI into a venv under build/
# (Debian has no python3-lcm). Pinned; the wheel's own lcm-gen is never
# used (the Makefile calls Debian's /usr/bin/lcm-gen).
VENV=build/venv
PY_LCM=lcm==1.5.3

missing=()
for p in "${PKGS[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done
venv() {
    [ -x "$VENV/bin/python" ] && "$VENV/bin/python" -c 'import lcm' 2>/dev/null && return 0
    echo "install-deps: creating $VENV with $PY_LCM" >&2
    python3 -m venv "$VENV" >&2 && "$VENV/bin/pip" install -q --disable-pip-version-check "$PY_LCM" >&2
}

if [ ${#missing[@]} -eq 0 ]; then venv; exit $?; fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
        echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2
        exit 1
    fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
venv
