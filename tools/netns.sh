# Sourced (`. tools/netns.sh`) by a script run as `sh SCRIPT BUILD_DIR` that needs LCM's udpm multicast:
# the script is run again inside a fresh network namespace with loopback alone (unshare -n; nothing
# leaves the machine), as `sh SCRIPT BUILD_DIR --inside`, with loopback up and multicast routed on it.
# Where unshare is not permitted it prints NETNS_SKIP and exits 0; where loopback cannot be set up,
# NETNS_FAIL and exits 1 (both set by the script before sourcing this).
if [ "${2:-}" != "--inside" ]; then
    if ! unshare -n true 2> /dev/null; then
        echo "$NETNS_SKIP"
        exit 0
    fi
    exec unshare -n sh "$0" "${1:-build}" --inside
fi
ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || {
    echo "$NETNS_FAIL"
    exit 1
}
