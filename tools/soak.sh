#!/usr/bin/env bash
# A soak: sessions one after another through one long-lived topology for MINUTES, lossless
# (or, with --rate realtime|max [--speed X], overloaded), optionally with faults injected at
# random (seeded) intervals of 2–6 minutes.
#   tools/soak.sh MINUTES [--cluster] [--input LOG] [--rate R] [--speed X] [--faults] [--seed N]
#                 [--timeout S] [--out DIR]
# Local (default): the topology is `./stormslam serve` (p = 2) on this machine; --faults restarts
# the broker (stop_app, 5 s, start_app). --cluster: the topology is submitted (p = 2, 2 workers)
# to the pseudo-distributed cluster, which the soak brings up itself (`./stormslam cluster up
# --supervisors 2`, two hosts in network namespaces) and takes down at the end; --faults then
# picks at random between that broker restart and a kill -9 of one of the topology's worker
# JVMs (tools/faults/workers.sh), which the supervisor relaunches and the topology recovers from
# its Redis checkpoints.
# Every minute one row: minute, sessions completed, scans answered, scans lost (a reading a
# session's run.json does not count as answered; lossless: must be 0; real time: the dropped),
# readings processed (the sessions' filter steps), sessions whose trajectory.tum or map.pgm
# differs from the serial core's on the same log (every session maps it with the same seed, so
# each must equal it byte for byte, faults or not; lossless only: must be 0), the topology's
# heap after a full GC now (mid-session: the session's state and what waits for the tasks) and
# between sessions, and its RSS (cluster: summed over its worker JVMs). The heap is judged between two sessions
# (the last one over, the next not begun), where the live data is the topology's own and no
# session's: a leak is what grows there. At the end the verdict on the two figures the README
# reports: scans lost, sessions differing, and the heap after GC against its value after the first 5 minutes
# (within 10%; a killed worker's new JVM starts from its checkpoint: a leak there starts again).
# Servers of its own, so that no other gateway's session reaches its topology and its faults
# touch no one else: a RabbitMQ node (tools/faults/rabbit-node.sh, port 5680) and a ZooKeeper
# (local: tools/faults/zk-node.sh, port 2185; cluster: the cluster's own).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
usage() {
  echo "usage: tools/soak.sh MINUTES [--cluster] [--input LOG] [--rate R] [--speed X] [--faults] [--seed N] [--timeout S] [--out DIR]" >&2
  exit 2
}
[[ $# -ge 1 && "$1" =~ ^[0-9]+$ && "$1" -ge 1 ]] || usage
MINUTES=$1; shift
INPUT="$ROOT/data/aces_300.clf"; FAULTS=0; SEED=1; OUT="$ROOT/out/soak"; CLUSTER=0; TIMEOUT=30; RATE=lossless; SPEED=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cluster) CLUSTER=1; shift ;;
    --input) INPUT="$2"; shift 2 ;;
    --rate) RATE="$2"; shift 2 ;;
    --speed) SPEED="$2"; shift 2 ;;
    --faults) FAULTS=1; shift ;;
    --seed) SEED="$2"; shift 2 ;;
    --timeout) TIMEOUT="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    *) usage ;;
  esac
done
[[ "$RATE" =~ ^(lossless|realtime|max)$ ]] || usage
PORT=5680
ZK_PORT=2185
BROKER="amqp://guest:guest@127.0.0.1:$PORT/%2F"  # a private node on loopback: RabbitMQ's guest
TOPOLOGY=soak
say() { echo "soak: $*" >&2; }
# shellcheck source=tools/faults/workers.sh
source "$ROOT/tools/faults/workers.sh"
if ((CLUSTER)) && "$ROOT/tools/cluster.sh" status 2>&1 | grep -q "nimbus running"; then
  say "a cluster is running: take it down first (./stormslam cluster down); the soak's faults would hit its topologies"
  exit 2
fi
rm -rf "$OUT" && mkdir -p "$OUT/sessions"
"$ROOT/tools/faults/rabbit-node.sh" start "$PORT" || { say "no RabbitMQ node on $PORT (tools/ci-services.sh installs rabbitmq-server)"; exit 1; }

SERVE=""
cleanup() {
  if ((CLUSTER)); then
    "$ROOT/tools/cluster.sh" down >"$OUT/down.log" 2>&1 || say "cluster down failed: see $OUT/down.log"
  else
    [[ -z "$SERVE" ]] || { kill "$SERVE" 2>/dev/null && wait "$SERVE" 2>/dev/null || true; }
    "$ROOT/tools/faults/zk-node.sh" stop "$ZK_PORT" || true
  fi
  "$ROOT/tools/faults/rabbit-node.sh" stop "$PORT" || true
}
trap cleanup EXIT

if ((CLUSTER)); then
  # the workers inherit the broker's URL from the supervisors (reached through the bridge)
  export STORMSLAM_BROKER_URL="$BROKER"
  say "cluster up --supervisors 2 (log $OUT/up.log)"
  "$ROOT/tools/cluster.sh" up --supervisors 2 >"$OUT/up.log" 2>&1 || { say "cluster up failed: see $OUT/up.log"; exit 1; }
  # a session is over 1 s after its gateway left (not the default 10 s): the soak runs no gaps
  "$ROOT/tools/cluster.sh" submit --name "$TOPOLOGY" --parallelism 2 --workers 2 --session-grace 1 \
    >"$OUT/submit.log" 2>&1 || { say "submit failed: see $OUT/submit.log"; exit 1; }
  ZK="$(cat "${STORMSLAM_CLUSTER_DIR:-$ROOT/out/cluster}/run/zk.connect")"
  ARTIFACTS="${STORMSLAM_CLUSTER_DIR:-$ROOT/out/cluster}/logs"
  jvms() { worker_jvms "$TOPOLOGY"; }
  # the topology's log lines: its workers' logs, every incarnation
  topology_log() { cat "$ARTIFACTS"/sup*/workers-artifacts/"$TOPOLOGY"-*/*/worker.log 2>/dev/null || true; }
  say "topology $TOPOLOGY on the cluster (worker JVMs $(jvms | paste -sd, -)); ZooKeeper $ZK"
else
  ZK=127.0.0.1:$ZK_PORT
  "$ROOT/tools/faults/zk-node.sh" start "$ZK_PORT" || { say "no ZooKeeper on $ZK (tools/ci-services.sh installs zookeeper)"; exit 1; }
  "$ROOT/stormslam" serve --broker "$BROKER" --zk "$ZK" --parallelism 2 --session-grace 1 \
    >"$OUT/serve.log" 2>&1 &
  SERVE=$!
  for _ in $(seq 120); do grep -q "stormslam: serving" "$OUT/serve.log" && break; sleep 1; done
  grep -q "stormslam: serving" "$OUT/serve.log" || { say "serve did not start (log: $OUT/serve.log)"; exit 1; }
  JVM=$(sed -n 's/.*pid \([0-9]*\)).*/\1/p' "$OUT/serve.log" | head -1)
  jvms() { echo "$JVM"; }
  topology_log() { cat "$OUT/serve.log"; }
  say "serving (JVM $JVM)"
fi
if [[ "$RATE" == lossless ]]; then
  "$ROOT/stormslam" map "$INPUT" --serial --out "$OUT/serial" --no-progress >"$OUT/serial.log" 2>&1 ||
    { say "the serial reference failed: see $OUT/serial.log"; exit 1; }
fi
say "sessions of $(basename "$INPUT") ($RATE$([[ "$RATE" == realtime ]] && echo " ×$SPEED")) for $MINUTES min$( ((FAULTS)) && echo ', faults injected')"

# heap used after a full GC (MB) and RSS (MB) of the topology's JVMs, summed
heap_after_gc() {
  local pid
  for pid in $(jvms); do
    jcmd "$pid" GC.run >/dev/null 2>&1 || true
    # live data after a full GC: the old generation (Parallel, Serial GC) or G1's one heap (the
    # young generation then holds only what was allocated since, which is noise here)
    jcmd "$pid" GC.heap_info 2>/dev/null | grep -E 'ParOldGen|PSOldGen|tenured generation|garbage-first heap' |
      sed -n 's/.*total [0-9]*K, used \([0-9]*\)K.*/\1/p'
  done | awk '{s += $1} END {printf "%.1f", s/1024}'
}
rss() {
  local pid
  for pid in $(jvms); do awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null; done |
    awk '{s += $1} END {printf "%.1f", s/1024}'
}

inject_fault() {
  if ((CLUSTER && RANDOM % 2)); then
    local victim pid what
    # the worker with the dispatcher (and the resampler, the map builder, a task) or the other
    if victim="$(pick_worker "$TOPOLOGY" "$( ((RANDOM % 2)) && echo dispatcher || echo scanmatcher)")"; then
      read -r pid _ what <<<"$victim"
      say "fault: kill -9 of worker JVM $pid ($(tr ' ' ',' <<<"${what% }"))"
      kill -9 "$pid"; kills=$((kills + 1))
      return
    fi
  fi
  say "fault: broker stop_app / start_app"
  "$ROOT/tools/faults/rabbit-node.sh" stop-app "$PORT"; sleep 5
  "$ROOT/tools/faults/rabbit-node.sh" start-app "$PORT"
}

RANDOM=$SEED
start=$(date +%s); end=$((start + MINUTES * 60)); next_row=$((start + 60))
next_fault=$((start + 120 + RANDOM % 240))
sessions=0; answered=0; lost=0; processed=0; differing=0; faults=0; kills=0; minute=0; heap5=""; heap="-"
echo "minute,sessions,answered,lost,processed,differing,faults,heap_now_mb,heap_after_gc_mb,rss_mb" > "$OUT/soak.csv"
readings=""
while (( $(date +%s) < end )); do
  n=$((sessions + 1)); dir="$OUT/sessions/$n"
  # the gateway in the background, so that rows and faults keep their times
  "$ROOT/stormslam" replay "$INPUT" --broker "$BROKER" --zk "$ZK" --out "$dir" --no-progress \
    --timeout "$TIMEOUT" --rate "$RATE" --speed "$SPEED" >"$dir.log" 2>&1 &
  gw=$!
  while kill -0 "$gw" 2>/dev/null; do
    now=$(date +%s)
    if ((FAULTS && now >= next_fault)); then
      inject_fault
      faults=$((faults + 1)); next_fault=$((now + 120 + RANDOM % 240))
    fi
    if ((now >= next_row)); then
      minute=$((minute + 1)); next_row=$((next_row + 60))
      echo "$minute,$sessions,$answered,$lost,$processed,$differing,$faults,$(heap_after_gc),$heap,$(rss)" | tee -a "$OUT/soak.csv"
    fi
    sleep 1
  done
  wait "$gw" || say "session $n: the gateway exited $? (log: $dir.log)"
  if [[ -f "$dir/run.json" ]]; then
    read -r got total steps session < <("$ROOT/.venv/bin/python" -c \
      'import json, sys; r = json.load(open(sys.argv[1])); print(r["answered"], r["sent"], r["steps"], r["session"])' "$dir/run.json")
    readings=${readings:-$total}
    answered=$((answered + got)); lost=$((lost + readings - got)); processed=$((processed + steps))
    [[ "$RATE" != lossless ]] || for f in trajectory.tum map.pgm; do
      cmp -s "$dir/$f" "$OUT/serial/$f" || { differing=$((differing + 1)); say "session $n: $f differs from the serial core's"; break; }
    done
    for _ in $(seq 60); do topology_log | grep -q "session $session is over" && break; sleep 0.25; done
    sleep 1  # the session's end travels to every participant, which then frees what it held
    heap=$(heap_after_gc)
    if [[ -z "$heap5" ]] && (( $(date +%s) >= start + 300 )); then heap5=$heap; fi
  else
    lost=$((lost + ${readings:-0})); say "session $n: no run.json (log: $dir.log)"
  fi
  sessions=$n
done
h=$heap
echo "end,$sessions,$answered,$lost,$processed,$differing,$faults,-,$h,$(rss)" | tee -a "$OUT/soak.csv"
verdict=0
[[ "$RATE" != lossless ]] || ((lost == 0)) || { say "LOST $lost scans"; verdict=1; }
((differing == 0)) || { say "$differing sessions differ from the serial core"; verdict=1; }
if [[ -n "$heap5" ]]; then
  awk -v a="$heap5" -v b="$h" 'BEGIN { d = (b - a) / a * 100; printf "soak: heap after GC %.1f MB at 5 min, %.1f MB at the end (%+.1f%%)\n", a, b, d; exit (d > 10) }' >&2 || verdict=1
fi
say "$sessions sessions, $answered scans answered, $lost $([[ "$RATE" == lossless ]] && echo lost || echo dropped), $processed processed, $differing differing, $faults faults ($kills worker kills) in $MINUTES min (table: $OUT/soak.csv)"
exit $verdict
