#!/usr/bin/env bash
# A soak: sessions one after another through one long-lived local topology (`./stormslam serve`)
# for MINUTES, lossless, optionally with broker restarts injected at random (seeded) intervals.
#   tools/soak.sh MINUTES [--input LOG] [--faults] [--seed N] [--out DIR]
# Every minute one row: minute, sessions completed, scans answered, scans lost (a reading a
# session's run.json does not count as answered; must be 0), the topology JVM's heap after a
# full GC and its RSS. The heap is measured between two sessions (the last one over, the next
# not begun), where the live data is the topology's own and no session's: a leak is what grows
# there. At the end the verdict on the two figures the README reports: scans lost, and the heap
# after GC against its value after the first 5 minutes (within 10%).
# Servers of its own, so that no other gateway's session reaches its topology and its faults
# touch no one else: a RabbitMQ node (tools/faults/rabbit-node.sh, port 5680: --faults restarts
# it) and a ZooKeeper (tools/faults/zk-node.sh, port 2185).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
usage() { echo "usage: tools/soak.sh MINUTES [--input LOG] [--faults] [--seed N] [--out DIR]" >&2; exit 2; }
[[ $# -ge 1 && "$1" =~ ^[0-9]+$ && "$1" -ge 1 ]] || usage
MINUTES=$1; shift
INPUT="$ROOT/data/aces_300.clf"; FAULTS=0; SEED=1; OUT="$ROOT/out/soak"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --input) INPUT="$2"; shift 2 ;;
    --faults) FAULTS=1; shift ;;
    --seed) SEED="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    *) usage ;;
  esac
done
PORT=5680
ZK_PORT=2185
BROKER="amqp://guest:guest@127.0.0.1:$PORT/%2F"  # a private node on loopback: RabbitMQ's guest
ZK=127.0.0.1:$ZK_PORT
say() { echo "soak: $*" >&2; }
rm -rf "$OUT" && mkdir -p "$OUT/sessions"
"$ROOT/tools/faults/rabbit-node.sh" start "$PORT" || { say "no RabbitMQ node on $PORT (tools/ci-services.sh installs rabbitmq-server)"; exit 1; }
"$ROOT/tools/faults/zk-node.sh" start "$ZK_PORT" || { say "no ZooKeeper on $ZK (tools/ci-services.sh installs zookeeper)"; exit 1; }

# a session is over 1 s after its gateway left (not the default 10 s): the soak runs no gaps
"$ROOT/stormslam" serve --broker "$BROKER" --zk "$ZK" --parallelism 2 --session-grace 1 \
  >"$OUT/serve.log" 2>&1 &
SERVE=$!
cleanup() {
  kill "$SERVE" 2>/dev/null && wait "$SERVE" 2>/dev/null || true
  "$ROOT/tools/faults/rabbit-node.sh" stop "$PORT" || true
  "$ROOT/tools/faults/zk-node.sh" stop "$ZK_PORT" || true
}
trap cleanup EXIT
for _ in $(seq 120); do grep -q "stormslam: serving" "$OUT/serve.log" && break; sleep 1; done
grep -q "stormslam: serving" "$OUT/serve.log" || { say "serve did not start (log: $OUT/serve.log)"; exit 1; }
JVM=$(sed -n 's/.*pid \([0-9]*\)).*/\1/p' "$OUT/serve.log" | head -1)
say "serving (JVM $JVM); sessions of $(basename "$INPUT") for $MINUTES min$( ((FAULTS)) && echo ', broker restarts injected')"

# heap used after a full GC (MB) and RSS (MB) of the topology's JVM
heap_after_gc() {
  jcmd "$JVM" GC.run >/dev/null 2>&1 || true
  # live data after a full GC: the old generation (Parallel, Serial GC) or G1's one heap (the
  # young generation then holds only what was allocated since, which is noise here)
  jcmd "$JVM" GC.heap_info 2>/dev/null | grep -E 'ParOldGen|PSOldGen|tenured generation|garbage-first heap' |
    sed -n 's/.*total [0-9]*K, used \([0-9]*\)K.*/\1/p' | awk '{s += $1} END {printf "%.1f", s/1024}'
}
rss() { awk '/VmRSS/ {printf "%.1f", $2/1024}' "/proc/$JVM/status"; }

RANDOM=$SEED
start=$(date +%s); end=$((start + MINUTES * 60)); next_row=$((start + 60))
next_fault=$((start + 120 + RANDOM % 240))
sessions=0; answered=0; lost=0; faults=0; minute=0; heap5=""; heap="-"
echo "minute,sessions,answered,lost,faults,heap_after_gc_mb,rss_mb" > "$OUT/soak.csv"
readings=""
while (( $(date +%s) < end )); do
  n=$((sessions + 1)); dir="$OUT/sessions/$n"
  # the gateway in the background, so that rows and faults keep their times
  "$ROOT/stormslam" replay "$INPUT" --broker "$BROKER" --zk "$ZK" --out "$dir" --no-progress \
    >"$dir.log" 2>&1 &
  gw=$!
  while kill -0 "$gw" 2>/dev/null; do
    now=$(date +%s)
    if ((FAULTS && now >= next_fault)); then
      say "fault: broker stop_app / start_app"
      "$ROOT/tools/faults/rabbit-node.sh" stop-app "$PORT"; sleep 5
      "$ROOT/tools/faults/rabbit-node.sh" start-app "$PORT"
      faults=$((faults + 1)); next_fault=$((now + 120 + RANDOM % 240))
    fi
    if ((now >= next_row)); then
      minute=$((minute + 1)); next_row=$((next_row + 60))
      echo "$minute,$sessions,$answered,$lost,$faults,$heap,$(rss)" | tee -a "$OUT/soak.csv"
    fi
    sleep 1
  done
  wait "$gw" || say "session $n: the gateway exited $? (log: $dir.log)"
  if [[ -f "$dir/run.json" ]]; then
    read -r got total session < <("$ROOT/.venv/bin/python" -c \
      'import json, sys; r = json.load(open(sys.argv[1])); print(r["answered"], r["sent"], r["session"])' "$dir/run.json")
    readings=${readings:-$total}
    answered=$((answered + got)); lost=$((lost + readings - got))
    for _ in $(seq 60); do grep -q "session $session is over" "$OUT/serve.log" && break; sleep 0.25; done
    sleep 1  # the session's end travels to every participant, which then frees what it held
    heap=$(heap_after_gc)
    if [[ -z "$heap5" ]] && (( $(date +%s) >= start + 300 )); then heap5=$heap; fi
  else
    lost=$((lost + ${readings:-0})); say "session $n: no run.json (log: $dir.log)"
  fi
  sessions=$n
done
h=$heap
echo "end,$sessions,$answered,$lost,$faults,$h,$(rss)" | tee -a "$OUT/soak.csv"
verdict=0
((lost == 0)) || { say "LOST $lost scans"; verdict=1; }
if [[ -n "$heap5" ]]; then
  awk -v a="$heap5" -v b="$h" 'BEGIN { d = (b - a) / a * 100; printf "soak: heap after GC %.1f MB at 5 min, %.1f MB at the end (%+.1f%%)\n", a, b, d; exit (d > 10) }' >&2 || verdict=1
fi
say "$sessions sessions, $answered scans answered, $lost lost, $faults faults in $MINUTES min (table: $OUT/soak.csv)"
exit $verdict
