#!/usr/bin/env bash
# End-to-end check of the cluster deployment: RabbitMQ and ZooKeeper (tools/ci-services.sh),
# the pseudo-distributed Storm cluster on that ZooKeeper (tools/cluster.sh), the shaded topology
# with 2 ScanMatchers on 2 workers, the gateway replaying data/aces_300.clf, and the outputs
# compared byte for byte with the serial core's. Prints PASS or FAIL with timings; exit 0 = PASS.
# Tears down what it started (a cluster that was already up keeps running; only the check's
# topology is killed). Outputs and logs: out/cluster-check/.
#   tools/cluster-check.sh [--keep]     --keep: leave the cluster up afterwards
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
INPUT="$ROOT/data/aces_300.clf"
OUT="$ROOT/out/cluster-check"
NAME=stormslam-check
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
submitted=0

finish() {
  local rc=$?
  trap - EXIT
  if ((submitted)); then "$CLUSTER" kill "$NAME" >/dev/null 2>&1 || say "could not kill $NAME"; fi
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

status="$("$CLUSTER" status 2>&1 || true)"
if [[ "$status" == *"nimbus running"* ]]; then
  say "a cluster is already up: using it"
  grep -qx "$ZK" "$ROOT/out/cluster/run/zk.connect" 2>/dev/null ||
    fail "the running cluster does not use ZooKeeper $ZK (tools/cluster.sh down first)"
else
  started_cluster=1
  step "up (Storm on ZooKeeper $ZK)" "$OUT/up.log" "$CLUSTER" up --zk "$ZK"
fi

submitted=1
step "submit (2 ScanMatchers, 2 workers)" "$OUT/submit.log" \
  "$CLUSTER" submit --name "$NAME" --parallelism 2 --workers 2 --zk "$ZK"

wait "$serial_pid" || { tail -n 15 "$OUT/serial.log" >&2; fail "the serial run failed (log: $OUT/serial.log)"; }
timings+=("serial $(since "$t_serial") s (overlapped)")

step "replay (gateway, $(basename "$INPUT"))" "$OUT/replay.log" \
  timeout 600 "$ROOT/stormslam" replay "$INPUT" --broker "$BROKER" --zk "$ZK" --no-progress --out "$OUT/cluster"

for f in trajectory.tum map.pgm; do
  [[ -f "$OUT/cluster/$f" ]] || fail "the cluster run wrote no $f (log: $OUT/replay.log; workers: out/cluster/logs/workers-artifacts/)"
  [[ -f "$OUT/serial/$f" ]] || fail "the serial run wrote no $f"
  cmp -s "$OUT/cluster/$f" "$OUT/serial/$f" || fail "$f differs from the serial run's ($(cmp "$OUT/cluster/$f" "$OUT/serial/$f" 2>&1 | head -1))"
done
result=PASS
