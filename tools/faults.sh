#!/usr/bin/env bash
# The fault table (README "The fault table"): injects one fault into a run as a user would
# meet it, compares the outputs with the fault-free serial run's byte for byte, and prints one
# row: fault | how injected | detected after | recovered after | readings lost | result vs
# fault-free. Exit 0 only when the outputs are identical.
#
#   tools/faults.sh broker-restart|zk-restart [INPUT [AT_S [FOR_S [OUT]]]]
#       the local-mode drills of tools/faults/: RabbitMQ stop_app/start_app, ZooKeeper stopped
#       and started, AT_S (40) seconds into the replay for FOR_S (5), on servers of their own.
#
#   tools/faults.sh worker-kill [INPUT] [--at SECONDS] [--which scanmatcher|dispatcher|any]
#                               [--seed S] [--out DIR] [--keep]
#       `./stormslam cluster up --supervisors 2` (unless it is up), `./stormslam map INPUT
#       --cluster --parallelism 2 --workers 2 --seed S --out DIR/fault` in the background, and
#       SECONDS (25) into the replay a kill -9 of one worker JVM of that topology: the one that
#       holds a ScanMatcher task and not the dispatcher (scanmatcher), the one that holds the
#       dispatcher and the resampler (dispatcher), or the first found (any, the default). Then
#       the same map with --serial, and the comparison. INPUT: data/aces.orig.bag (the full
#       ACES log); DIR: out/faults/worker-kill. A cluster this script started is taken down
#       at the end (--keep: left up).
#
# Which worker holds what: tools/faults/workers.sh (the worker JVMs of a topology, their logs,
# the components they loaded: "Loading executor tasks DispatcherBolt:[2, 2]").
#
# The timings come from the logs, to the log's millisecond: detected = the supervisor's slot
# leaving its running state after the kill (to relaunch the worker), restarted = the new
# worker JVM's "Launching worker" line, and the resampler's "did not report within" (a silent
# task after the step timeout); recovered = the dispatcher's "given up, back to checkpoint"
# (the steps since are redone from there), else the run's extra time over a fault-free cluster
# run of the same input (an estimate; only when the faulty run ended by itself);
# readings lost = the input's readings that run.json does not count as answered; the tasks live at the end
# from timings.csv.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
STORMSLAM="$ROOT/stormslam"
# shellcheck source=tools/faults/workers.sh
source "$ROOT/tools/faults/workers.sh"
# RabbitMQ's loopback-only account, as tools/ci-services.sh sets it up (tools/cluster-check.sh)
export STORMSLAM_BROKER_URL="${STORMSLAM_BROKER_URL:-amqp://guest:guest@127.0.0.1:5672/%2F}"

say() { printf 'faults: %s\n' "$*" >&2; }
die() { say "$*"; exit 2; }
now() { date +%s.%N; }
# seconds from epoch A to epoch B, one decimal
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
# a log line's "YYYY-MM-DD HH:MM:SS.mmm" as epoch seconds
log_epoch() { date -d "$(cut -c1-23 <<<"$1")" +%s.%N; }

wait_for() { # SECONDS COMMAND...: until it succeeds; 1 on timeout
  local deadline
  deadline=$(awk -v t="$(now)" -v s="$1" 'BEGIN { printf "%d", t + s }')
  shift
  until "$@"; do
    (($(date +%s) < deadline)) || return 1
    sleep 0.2
  done
}

json() { # FILE KEY
  python3 -c 'import json, sys; print(json.load(open(sys.argv[1])).get(sys.argv[2]))' "$1" "$2" 2>/dev/null || echo ""
}

cmd_worker_kill() {
  local input="$ROOT/data/aces.orig.bag" at=25 which=any seed=1 out="$ROOT/out/faults/worker-kill"
  local keep=0
  while (($#)); do
    case "$1" in
      --at) at="${2:?--at needs seconds}"; shift 2 ;;
      --which) which="${2:?--which needs scanmatcher, dispatcher or any}"; shift 2 ;;
      --seed) seed="${2:?--seed needs a number}"; shift 2 ;;
      --out) out="${2:?--out needs a folder}"; shift 2 ;;
      --keep) keep=1; shift ;;
      -*) die "worker-kill: unknown option $1" ;;
      *) input="$1"; shift ;;
    esac
  done
  [[ "$at" =~ ^[0-9]+$ ]] || die "--at must be whole seconds: $at"
  [[ "$which" =~ ^(scanmatcher|dispatcher|any)$ ]] || die "--which: scanmatcher, dispatcher or any, not $which"
  [[ -e "$input" ]] || die "$input: no such file"
  out="$(realpath -m "$out")"
  mkdir -p "$out"
  rm -rf "$out/fault" "$out/serial" "$out/baseline"

  local started=0
  if ! "$ROOT/tools/cluster.sh" status 2>&1 | grep -q "nimbus running"; then started=1; fi
  say "cluster up --supervisors 2 (log $out/up.log)"
  # set before `up`: an up that fails half-way is torn down too (its daemons would outlive it)
  # shellcheck disable=SC2064
  ((started && !keep)) && trap "\"$STORMSLAM\" cluster down >\"$out/down.log\" 2>&1 || true" EXIT
  "$STORMSLAM" cluster up --supervisors 2 >"$out/up.log" 2>&1 || die "cluster up failed: see $out/up.log"

  say "map $(basename "$input") --cluster --seed $seed in the background (log $out/fault.log)"
  "$STORMSLAM" map "$input" --cluster --parallelism 2 --workers 2 --seed "$seed" --no-progress \
    --out "$out/fault" >"$out/fault.log" 2>&1 &
  local map_pid=$!
  replaying() { grep -q "replaying" "$out/fault.log" || ! kill -0 "$map_pid" 2>/dev/null; }
  wait_for 300 replaying || die "the topology did not start replaying within 300 s: see $out/fault.log"
  kill -0 "$map_pid" 2>/dev/null || die "map --cluster ended before the replay: see $out/fault.log"
  local t_replay topology
  t_replay="$(now)"
  topology="$(sed -n 's/.*topology \(stormslam-[^ ]*\) with.*/\1/p' "$out/fault.log" | head -1)"
  sleep "$at"

  local victim pid log what port t_kill
  victim="$(pick_worker "$topology" "$which")" ||
    die "no $which worker JVM of $topology (is the replay over already? try a smaller --at)"
  read -r pid log what <<<"$victim"
  local sid
  port="$(jvm_prop "$pid" worker.port)"
  sid="$(jvm_prop "$pid" storm.id)"
  what="$(tr ' ' '\n' <<<"$what" | sed '/^$/d' | paste -sd, -)"
  kill -9 "$pid"
  t_kill="$(now)"
  say "killed worker JVM $pid (port $port: $what) $(secs "$t_replay" "$t_kill") s into the replay"

  # the supervisor notices (its first line about the slot since), the new JVM launches
  local sup_log detected="?" restarted="?" line
  sup_log="$(dirname "$(dirname "$(dirname "$(dirname "$log")")")")"
  sup_log="$(ls "$sup_log"/supervisor-*.log 2>/dev/null | head -1)"
  new_launch() { [[ "$(grep -c 'Launching worker for' "$log")" -ge 2 ]]; }
  if wait_for 120 new_launch; then
    line="$(grep 'Launching worker for' "$log" | tail -1)"
    restarted="$(secs "$t_kill" "$(log_epoch "$line")") s"
  fi
  if [[ -n "$sup_log" ]]; then
    line="$(awk -v t="$(date -d "@$t_kill" '+%Y-%m-%d %H:%M:%S.%3N')" -v p="$port" \
      'substr($0, 1, 23) >= t && index($0, "[SLOT_" p "]") && index($0, "STATE running") { print; exit }' \
      "$sup_log")"
    [[ -z "$line" ]] || detected="$(secs "$t_kill" "$(log_epoch "$line")") s"
  fi

  local rc=0
  wait "$map_pid" || rc=$?
  # the topology's own word, in any of its workers' logs: the resampler giving the silent task
  # up after the step timeout, the dispatcher going back to the last complete checkpoint
  local since topo_detected="" rewound=""
  since="$(date -d "@$t_kill" '+%Y-%m-%d %H:%M:%S.%3N')"
  first_after() { # PATTERN: the first line of the topology's worker logs after the kill
    cat "$(dirname "$(dirname "$sup_log")")"/sup*/workers-artifacts/"$sid"/*/worker.log 2>/dev/null |
      awk -v t="$since" -v p="$1" 'substr($0, 1, 23) >= t && index($0, p)' | sort | head -1
  }
  line="$(first_after "did not report within")"
  [[ -z "$line" ]] || topo_detected="; the resampler after $(secs "$t_kill" "$(log_epoch "$line")") s"
  line="$(first_after "given up, back to checkpoint")"
  [[ -z "$line" ]] ||
    rewound="$(secs "$t_kill" "$(log_epoch "$line")") s: $(sed 's/.*given up, //' <<<"$line")"
  say "map --cluster exited $rc"
  say "map --serial --seed $seed (log $out/serial.log)"
  "$STORMSLAM" map "$input" --serial --seed "$seed" --no-progress --out "$out/serial" \
    >"$out/serial.log" 2>&1 || die "the serial run failed: see $out/serial.log"

  local total answered lost result recovered="not recovered" f diff=()
  total="$(sed -n 's/.*: replaying \([0-9]*\) readings.*/\1/p' "$out/fault.log" | head -1)"
  answered="$(json "$out/fault/run.json" answered)"
  if [[ -n "$total" && "$answered" =~ ^[0-9]+$ ]]; then
    lost="$((total - answered)) of $total"
  else
    lost="all (no run.json)"
  fi
  for f in trajectory.tum map.pgm; do
    cmp -s "$out/fault/$f" "$out/serial/$f" 2>/dev/null || diff+=("$f")
  done
  if ((${#diff[@]} == 0)); then
    result="identical (trajectory.tum, map.pgm)"
  elif [[ ! -f "$out/fault/trajectory.tum" ]]; then
    result="no output (map exit $rc)"
  else
    result="differs: ${diff[*]}$([[ "$(json "$out/fault/run.json" partial)" == True ]] && echo ' (partial run)' || true)"
  fi
  local live
  live="$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "live_tasks") c = i; next }
    c && $c != "" { v = $c } END { if (v != "") printf "%d", v }' "$out/fault/timings.csv" 2>/dev/null || true)"
  [[ -z "$live" ]] || result+="; $live of 2 tasks live at the end"
  if [[ -n "$rewound" ]]; then
    recovered="$rewound"
  elif [[ "$rc" == 0 ]]; then
    say "a fault-free cluster run for the recovery estimate (log $out/baseline.log)"
    if "$STORMSLAM" map "$input" --cluster --parallelism 2 --workers 2 --seed "$seed" \
        --no-progress --out "$out/baseline" >"$out/baseline.log" 2>&1; then
      recovered="~$(secs "$(json "$out/baseline/run.json" elapsed_s)" "$(json "$out/fault/run.json" elapsed_s)") s (extra run time; estimated)"
    fi
  fi
  printf '| worker SIGKILL (%s) | kill -9 of the worker JVM holding %s, %s s into the replay | the supervisor after %s (JVM restarted after %s)%s | %s | %s | %s |\n' \
    "$which" "$what" "$(secs "$t_replay" "$t_kill")" "$detected" "$restarted" "$topo_detected" \
    "$recovered" "$lost" "$result"
  ((${#diff[@]} == 0))
}

cmd="${1:-}"
[[ $# -gt 0 ]] && shift
case "$cmd" in
  worker-kill) cmd_worker_kill "$@" ;;
  # the local-mode drills against servers of their own (tools/faults/)
  broker-restart) exec "$ROOT/tools/faults/broker-restart.sh" "$@" ;;
  zk-restart) exec "$ROOT/tools/faults/zk-restart.sh" "$@" ;;
  *) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0" >&2; exit 2 ;;
esac
