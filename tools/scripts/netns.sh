# tools/scripts/netns.sh - sourced by the LCM tests, the LCM benchmark and the demo:
# a private network namespace for zkd and its clients, so LCM's UDP
# multicast never reaches the host's network (own lo with multicast on and
# a 224.0.0.0/4 route; URLs use ttl=0).
#   zk_netns_up NAME    create it (returns 1 when that is not possible)
#   zk_netns_down NAME  stop what runs in it and delete it
ZK_LCM_URL="udpm://239.255.76.67:7667?ttl=0"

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
