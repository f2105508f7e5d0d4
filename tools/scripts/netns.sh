# tools/scripts/netns.sh - sourced by the LCM tests, the LCM benchmark and the demo:
# a private network namespace for zkd and its clients, so LCM's UDP
# multicast never reaches the host's network (own lo with multicast on and
# a 224.0.0.0/4 route; URLs use ttl=0); Debian's LCM tools by full path;
# bounded waits, so a hung step fails with its name instead of hanging CI.
#   zk_netns_up NAME            create it (returns 1 when that is not possible)
#   zk_netns_down NAME          stop what runs in it and delete it
#   zk_lcm_tools_check          1 (and a line on stdout) unless ZK_LCM_LOGGER and
#                               ZK_LCM_LOGPLAYER are Debian's LCM 1.3.1 programs
#   zk_wait_bounded PID SECS NAME
#                               wait for PID (a child of this shell) at most SECS
#                               seconds; its exit status, or 124 after killing it
#                               with "FAIL: NAME: ..." on stdout
#   zk_netns_check NAME [EXTRA_NS..]
#                               a namespace check's start: NS=zk-NAME-PID, a
#                               scratch $tmp, the array pids (processes to kill)
#                               and an EXIT trap that kills them, deletes NS and
#                               the EXTRA_NS namespaces and removes $tmp
ZK_LCM_URL="udpm://239.255.76.67:7667?ttl=0"
# not whichever lcm-logger is first on PATH: PyPI's lcm wrapper does not pass
# SIGINT on to the logger it starts, and is a newer LCM
ZK_LCM_LOGGER=/usr/bin/lcm-logger
ZK_LCM_LOGPLAYER=/usr/bin/lcm-logplayer

zk_netns_up() {
    ip netns add "$1" 2>/dev/null || return 1
    ip netns exec "$1" ip link set lo up &&
        ip netns exec "$1" ip link set lo multicast on &&
        ip netns exec "$1" ip route add 224.0.0.0/4 dev lo
}

zk_netns_down() {
    ip netns pids "$1" 2>/dev/null | xargs -r kill -TERM 2>/dev/null
    sleep 0.2
    ip netns pids "$1" 2>/dev/null | xargs -r kill -9 2>/dev/null
    ip netns del "$1" 2>/dev/null || true
}

zk_netns_check() {
    NS=zk-$1-$$
    shift
    ZK__NETNS_EXTRA=("$@")
    tmp=$(mktemp -d)
    pids=()
    trap zk__netns_check_cleanup EXIT
}
zk__netns_check_cleanup() {
    local p n
    for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
    zk_netns_down "$NS"
    for n in "${ZK__NETNS_EXTRA[@]}"; do ip netns del "$n" 2>/dev/null; done
    rm -rf "$tmp"
}

# The tools have no --version: the package that owns them tells (the
# Makefile checks lcm-gen --version the same way).
zk_lcm_tools_check() {
    local f v
    for f in "$ZK_LCM_LOGGER" "$ZK_LCM_LOGPLAYER"; do
        if [ ! -x "$f" ] || [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" != '177ELF' ] ||
           ! dpkg-query -S "$f" 2>/dev/null | grep -q '^liblcm-bin:'; then
            echo "need Debian's LCM tools (liblcm-bin 1.3.1): $f is missing or not the package's"
            return 1
        fi
    done
    v=$(dpkg-query -W -f='${Version}' liblcm-bin 2>/dev/null)
    case "$v" in
        1.3.1*) return 0 ;;
        *) echo "need Debian's LCM tools 1.3.1 (liblcm-bin is '$v')"; return 1 ;;
    esac
}

zk_wait_bounded() {
    local pid=$1 secs=$2 name=$3 rc mark
    mark=$(mktemp)
    # the watchdog polls instead of being killed when PID ends: a signal to
    # a job not yet exec'd would run the caller's EXIT trap in it
    bash -c 'end=$((SECONDS + $1))
        while kill -0 "$2" 2>/dev/null; do
            if [ "$SECONDS" -ge "$end" ]; then echo fired > "$3"; kill -9 "$2"; exit 0; fi
            sleep 0.1
        done' zk-watchdog "$secs" "$pid" "$mark" > /dev/null 2>&1 &
    wait "$pid"; rc=$?
    if [ -s "$mark" ]; then
        echo "FAIL: $name: did not end within $secs s (killed)"
        rc=124
    fi
    rm -f "$mark"
    return "$rc"
}
