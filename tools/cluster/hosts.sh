# Simulated hosts for tools/cluster.sh (sourced, not run): one Linux network namespace per
# Storm host, each with its own private address on a bridge that this file makes and removes,
# so that Nimbus, the supervisors and their workers talk over real interfaces and every address
# they advertise must be right. Where namespaces cannot be made (not root, no `ip`), every host
# is 127.0.0.1 and the supervisors take distinct ports instead.
#
# Nothing here touches an interface or address it did not make: the bridge and the veth pairs
# carry only CLUSTER_SUBNET (a private /24), namespaces get no default route, and the
# loopback-only services of the host (RabbitMQ, ZooKeeper, Redis) are reached through forwarders that
# listen on the bridge's own address and connect to 127.0.0.1 (so RabbitMQ still sees a
# loopback client, which its guest account requires).
#
# Settings: CLUSTER_SUBNET (10.213.0), CLUSTER_NET_PREFIX (stormslam): the bridge is
# ${CLUSTER_NET_PREFIX}0, the namespaces ${CLUSTER_NET_PREFIX}-nimbus, -sup1, -sup2, ...
# Expects from cluster.sh: RUN, LOGS, say, die, wait_for.

NET_SUBNET="${CLUSTER_SUBNET:-10.213.0}"
NET_PREFIX="${CLUSTER_NET_PREFIX:-stormslam}"
NET_BRIDGE="${NET_PREFIX:0:13}0"
NET_GATEWAY="$NET_SUBNET.1"

# netns | loopback, as decided by the last `up` (net_plan)
net_mode() { cat "$RUN/net.mode" 2>/dev/null || echo loopback; }

# the host names of a cluster: nimbus (ZooKeeper and Nimbus), sup1 ... supK
host_namespace() { echo "$NET_PREFIX-$1"; }
host_address() { # HOST
  [[ "$(net_mode)" == netns ]] || { echo 127.0.0.1; return; }
  case "$1" in
    nimbus) echo "$NET_SUBNET.2" ;;
    sup*) echo "$NET_SUBNET.$((10 + ${1#sup}))" ;;
  esac
}

# The command prefix that runs a command on HOST: `ip netns exec NS`, or nothing on loopback.
# (A prefix, not a function, so that `PREFIX cmd &` gives the command's own pid: each execs.)
host_prefix() { # HOST
  [[ "$(net_mode)" == netns ]] && echo "ip netns exec $(host_namespace "$1")"
  return 0
}

# Decides the mode for `up`: namespaces when they can be made here, else loopback with one line.
net_plan() { # WANT(netns|loopback)
  local mode="$1" probe="$NET_PREFIX-probe$$"
  if [[ "$mode" == netns ]]; then
    if ! command -v ip >/dev/null || ((EUID != 0)) || ! ip netns add "$probe" 2>/dev/null; then
      say "network namespaces cannot be made here (needs root and iproute2): every host is 127.0.0.1"
      mode=loopback
    else
      ip netns delete "$probe"
    fi
  fi
  echo "$mode" >"$RUN/net.mode"
}

# Caps both directions of a link at RATE (tc's units, e.g. 1gbit, 100mbit) with a token bucket.
net_cap() { # DEVICE RATE [NAMESPACE]
  local ns=() burst
  [[ -n "${3:-}" ]] && ns=(ip netns exec "$3")
  # a burst of at least rate/HZ (250) bytes, and never below 64 KiB (Storm's frames are larger)
  burst="$(awk -v r="$2" 'BEGIN { n = r + 0; u = tolower(r); sub(/^[0-9.]+/, "", u)
    m = (u ~ /^g/) ? 1e9 : (u ~ /^m/) ? 1e6 : (u ~ /^k/) ? 1e3 : 1
    if (u ~ /bps$/) m *= 8; b = n * m / 8 / 250; printf "%d", (b < 65536 ? 65536 : b) }')"
  "${ns[@]}" tc qdisc replace dev "$1" root tbf rate "$2" burst "$burst" latency 100ms ||
    die "tc cannot cap $1 at $2 (a rate like 100mbit or 1gbit)"
}

# Makes the bridge and one namespace per host (idempotent). RATE: cap each supervisor's link.
net_up() { # SUPERVISORS RATE
  [[ "$(net_mode)" == netns ]] || return 0
  local k="$1" rate="$2" host ns veth i
  if ! ip link show "$NET_BRIDGE" >/dev/null 2>&1; then
    ip link add "$NET_BRIDGE" type bridge
    ip addr add "$NET_GATEWAY/24" dev "$NET_BRIDGE"
    ip link set "$NET_BRIDGE" up
  fi
  local hosts=(nimbus)
  for ((i = 1; i <= k; i++)); do hosts+=("sup$i"); done
  for host in "${hosts[@]}"; do
    ns="$(host_namespace "$host")"
    veth="v${NET_PREFIX:0:5}-$host"
    if ! ip netns list | grep -qw "$ns"; then
      ip netns add "$ns"
      # a host end left by an earlier run (its namespace deleted while a stray daemon still
      # held it) would make the new pair "File exists"
      ip link del "$veth" 2>/dev/null || true
      ip link add "$veth" type veth peer name eth0 netns "$ns"
      ip link set "$veth" master "$NET_BRIDGE" up
      ip netns exec "$ns" ip link set lo up
      ip netns exec "$ns" ip addr add "$(host_address "$host")/24" dev eth0
      ip netns exec "$ns" ip link set eth0 up
    fi
    if [[ -n "$rate" && "$host" == sup* ]]; then
      net_cap "$veth" "$rate"
      net_cap eth0 "$rate" "$ns"
    fi
  done
  # NAME ADDRESS per line, the bridge's own address last (tools/cluster-check.sh reads it)
  { for host in "${hosts[@]}"; do echo "$host $(host_address "$host")"; done
    echo "bridge $NET_GATEWAY"; } >"$RUN/net.hosts"
  say "hosts: $(for h in "${hosts[@]}"; do printf '%s %s  ' "$h" "$(host_address "$h")"; done)bridge $NET_BRIDGE $NET_GATEWAY/24${rate:+, supervisor links capped at $rate}"
}

# The address at which the hosts reach a loopback service of this machine (starting a
# forwarder on the bridge in netns mode); other addresses are returned as they are.
net_reach() { # NAME HOST:PORT
  local name="$1" host="${2%:*}" port="${2##*:}"
  if [[ "$(net_mode)" != netns ]] || [[ "$host" != 127.0.0.1 && "$host" != localhost ]]; then
    echo "$2"
    return
  fi
  command -v socat >/dev/null || die "socat is needed to reach 127.0.0.1:$port from the namespaces"
  if ! alive_pid "forward-$name" >/dev/null; then
    # the log file under HOME_DIR on the command line marks the process as ours (alive_pid);
    # nodelay on both legs, as the AMQP client and RabbitMQ set it on theirs: a step's small
    # frames (an assignment, an ack) must not wait behind Nagle for the other side's delayed ack
    nohup socat -lf "$LOGS/forward-$name.log" "TCP-LISTEN:$port,bind=$NET_GATEWAY,reuseaddr,fork,nodelay" \
      "TCP:127.0.0.1:$port,nodelay" >/dev/null 2>&1 </dev/null &
    echo $! >"$RUN/forward-$name.pid"
    wait_for "(exec 3<>/dev/tcp/$NET_GATEWAY/$port) 2>/dev/null" 10 ||
      die "the forwarder $NET_GATEWAY:$port -> 127.0.0.1:$port did not start; see $LOGS/forward-$name.log"
  fi
  echo "$NET_GATEWAY:$port"
}

# Removes the forwarders, the namespaces and the bridge this file made.
net_down() {
  local pid name ns
  for name in broker redis zookeeper gateway-zookeeper; do
    if pid="$(alive_pid "forward-$name")"; then kill "$pid" 2>/dev/null || true; fi
    rm -f "$RUN/forward-$name.pid"
  done
  for ns in $(ip netns list 2>/dev/null | awk '{print $1}' | grep -E "^$NET_PREFIX-(nimbus|sup[0-9]+)$" || true); do
    ip netns delete "$ns"
  done
  if ip link show "$NET_BRIDGE" >/dev/null 2>&1; then ip link delete "$NET_BRIDGE"; fi
  rm -f "$RUN/net.hosts"
}
