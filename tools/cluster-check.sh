#!/usr/bin/env bash
# End-to-end check of the cluster deployment: RabbitMQ and ZooKeeper (tools/ci-services.sh),
# the pseudo-distributed Storm cluster on that ZooKeeper with 2 supervisors, each in its own
# network namespace (tools/cluster.sh), `./stormslam map data/aces_300.clf --cluster` with 2
# ScanMatchers on 2 workers (one per host), the outputs compared byte for byte with the serial
# core's, and — with namespaces — the connections seen from one supervisor's host: its worker
# must talk to the other host's worker, to the broker and to ZooKeeper over the bridge.
# Prints PASS or FAIL with timings; exit 0 = PASS.
# Tears down what it started (a cluster that was already up keeps running; `map --cluster` kills
# its own topology). Outputs and logs: out/cluster-check/.
#   tools/cluster-check.sh [--keep]     --keep: leave the cluster up afterwards
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
INPUT="$ROOT/data/aces_300.clf"
OUT="$ROOT/out/cluster-check"
ZK=127.0.0.1:2181
# RabbitMQ's built-in loopback-only account, as tools/ci-services.sh sets it up
BROKER="amqp://guest:guest@127.0.0.1:5672/%2F"
CLUSTER="$ROOT/tools/cluster.sh"
keep=0
[[ "${1:-}" == "--keep" ]] && keep=1

say() { printf 'cluster-check: %s\n' "$*" >&2; }
stamp() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(stamp)" 'BEGIN { printf "%.1f", b - a }'; }

t_all="$(stamp)"
timings=()
result=FAIL
reason="interrupted"
started_cluster=0
peers_pid=""

finish() {
  local rc=$?
  trap - EXIT
  [[ -z "$peers_pid" ]] || kill "$peers_pid" 2>/dev/null || true
  if ((started_cluster && !keep)); then
    local t
    t="$(stamp)"
    "$CLUSTER" down >"$OUT/down.log" 2>&1 || say "tools/cluster.sh down failed (see $OUT/down.log)"
    timings+=("down $(since "$t") s")
  fi
  printf '%s %s (%s; total %s s)\n' "$result" "$( [[ $result == PASS ]] && echo "cluster outputs equal the serial run's" || echo "$reason")" \
    "$(IFS=,; echo "${timings[*]}" | sed 's/,/, /g')" "$(since "$t_all")"
  [[ $result == PASS ]] && exit 0
  ((rc)) && exit "$rc"
  exit 1
}
trap finish EXIT

fail() { reason="$*"; exit 1; }

step() { # LABEL LOG COMMAND...: runs, times, and on failure names the log
  local label="$1" log="$2" t
  shift 2
  t="$(stamp)"
  say "$label"
  "$@" >"$log" 2>&1 || { tail -n 15 "$log" >&2; fail "$label failed (log: $log)"; }
  timings+=("${label%% *} $(since "$t") s")
}

rm -rf "$OUT" && mkdir -p "$OUT"
export STORMSLAM_BROKER_URL="$BROKER"
step "services (RabbitMQ, ZooKeeper)" "$OUT/services.log" "$ROOT/tools/ci-services.sh"
# one build before anything runs in parallel (the serial run would otherwise race it)
step "build (shaded jar, checked)" "$OUT/build.log" "$CLUSTER" build

# the serial reference runs while the cluster starts (two cores: the two overlap well)
t_serial="$(stamp)"
"$ROOT/stormslam" map "$INPUT" --serial --no-progress --out "$OUT/serial" >"$OUT/serial.log" 2>&1 &
serial_pid=$!

RUN="$ROOT/out/cluster/run"
status="$("$CLUSTER" status 2>&1 || true)"
if [[ "$status" == *"nimbus running"* ]]; then
  say "a cluster is already up: using it"
  grep -qx "$ZK" "$RUN/zk.origin" 2>/dev/null ||
    fail "the running cluster does not use ZooKeeper $ZK (tools/cluster.sh down first)"
  (($(cat "$RUN/supervisors") >= 2)) || fail "the running cluster has fewer than 2 supervisors (tools/cluster.sh down first)"
else
  started_cluster=1
  step "up (2 supervisors, Storm on ZooKeeper $ZK)" "$OUT/up.log" "$CLUSTER" up --supervisors 2 --zk "$ZK"
fi
mode="$(cat "$RUN/net.mode")"

# what sup1's host is connected to while it maps (namespaces only): ss every second
if [[ "$mode" == netns ]]; then
  (while sleep 1; do ip netns exec "${CLUSTER_NET_PREFIX:-stormslam}-sup1" ss -Htn state established; done) \
    >"$OUT/sup1-connections.txt" 2>&1 &
  peers_pid=$!
fi

step "map --cluster (2 ScanMatchers, 2 workers, $(basename "$INPUT"))" "$OUT/map.log" \
  timeout 600 "$ROOT/stormslam" map "$INPUT" --cluster --parallelism 2 --workers 2 --no-progress --out "$OUT/cluster"
[[ -z "$peers_pid" ]] || { kill "$peers_pid"; peers_pid=""; }

wait "$serial_pid" || { tail -n 15 "$OUT/serial.log" >&2; fail "the serial run failed (log: $OUT/serial.log)"; }
timings+=("serial $(since "$t_serial") s (overlapped)")

for f in trajectory.tum map.pgm map.yaml config.yaml; do
  [[ -f "$OUT/cluster/$f" ]] || fail "the cluster run wrote no $f (log: $OUT/map.log; workers: out/cluster/logs/sup*/workers-artifacts/)"
  [[ -f "$OUT/serial/$f" ]] || fail "the serial run wrote no $f"
  cmp -s "$OUT/cluster/$f" "$OUT/serial/$f" || fail "$f differs from the serial run's ($(cmp "$OUT/cluster/$f" "$OUT/serial/$f" 2>&1 | head -1))"
done

if [[ "$mode" == netns ]]; then
  # sup1's worker and sup2's (either may open the connection), the broker and ZooKeeper via the bridge
  address() { awk -v h="$1" '$1 == h { print $2 }' "$RUN/net.hosts"; }
  sup1="$(address sup1)" sup2="$(address sup2)" bridge="$(address bridge)"
  grep -Eq "$sup1:[0-9]+ +$sup2:[0-9]+" "$OUT/sup1-connections.txt" ||
    fail "no connection between the workers on sup1 ($sup1) and sup2 ($sup2) while mapping (see $OUT/sup1-connections.txt)"
  for peer in "$bridge:5672" "$bridge:${ZK##*:}"; do
    grep -Eq "$sup1:[0-9]+ +$peer( |\$)" "$OUT/sup1-connections.txt" ||
      fail "sup1's host ($sup1) never connected to $peer while mapping (see $OUT/sup1-connections.txt)"
  done
  timings+=("sup1 $sup1 talked to sup2 $sup2 and to the broker and ZooKeeper at $bridge")
else
  timings+=("loopback: no namespaces here")
fi
result=PASS
