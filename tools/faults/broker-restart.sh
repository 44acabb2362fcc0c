#!/usr/bin/env bash
# Fault drill: RabbitMQ restarted mid-run (rabbitmqctl stop_app / start_app: every connection
# closed, every non-durable queue deleted), on a RabbitMQ node of its own (never the shared one):
#   tools/faults/broker-restart.sh [INPUT [AT_S [FOR_S [OUT]]]]
# defaults: the full ACES log (../shared/data/freiburg/aces.clf, else data/aces_300.clf), the
# broker stopped 40 s into the replay for 5 s, outputs in out/faults/broker-restart. Maps INPUT
# with --serial and then through the local topology (--parallelism 2, ZooKeeper
# ${ZK:-127.0.0.1:2181}) with the fault, and prints the fault-table row: when the fault was
# seen, when the run went on, readings lost, and whether trajectory.tum and map.pgm equal the
# serial run's byte for byte. Exit 0 when they do.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
INPUT="${1:-$ROOT/../shared/data/freiburg/aces.clf}"
[[ -f "$INPUT" ]] || INPUT="$ROOT/data/aces_300.clf"
AT="${2:-40}"
FOR="${3:-5}"
OUT="${4:-$ROOT/out/faults/broker-restart}"
PORT="${RABBIT_FAULT_PORT:-5673}"
ZK="${ZK:-127.0.0.1:2181}"
SEED="${SEED:-1}"
NODE="$ROOT/tools/faults/rabbit-node.sh"
URL="amqp://guest:guest@127.0.0.1:$PORT/%2F"  # the private node's loopback-only guest account
say() { echo "broker-restart: $*" >&2; }

"$NODE" start "$PORT" || exit 1
trap '"$NODE" start-app "$PORT" >/dev/null 2>&1; "$NODE" stop "$PORT"' EXIT
rm -rf "$OUT" && mkdir -p "$OUT"
say "serial reference: $INPUT, seed $SEED"
"$ROOT/stormslam" map "$INPUT" --serial --seed "$SEED" --out "$OUT/serial" --no-progress \
  >"$OUT/serial.log" 2>&1 || { say "the serial run failed ($OUT/serial.log)"; exit 1; }
say "local topology with the broker stopped ${AT} s in for ${FOR} s"
"$ROOT/stormslam" map "$INPUT" --parallelism 2 --seed "$SEED" --broker "$URL" --zk "$ZK" \
  --out "$OUT/fault" --no-progress >"$OUT/fault.log" 2>&1 &
run=$!
# the replay starts when the gateway says so
for _ in $(seq 600); do grep -q "replaying" "$OUT/fault.log" 2>/dev/null && break; sleep 0.2; done
sleep "$AT"
"$NODE" stop-app "$PORT"; stopped=$(date +%s.%N)
sleep "$FOR"
"$NODE" start-app "$PORT"; started=$(date +%s.%N)
wait "$run"; rc=$?
say "the run exited $rc (log: $OUT/fault.log)"
python3 - "$OUT" "$stopped" "$started" "$rc" <<'PY'
import json, re, sys, pathlib
out, stopped, started, rc = pathlib.Path(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
log = (out / "fault.log").read_text(errors="replace")
run = json.loads((out / "fault" / "run.json").read_text()) if (out / "fault" / "run.json").exists() else {}
same = {f: (out / "serial" / f).exists() and (out / "fault" / f).exists()
        and (out / "serial" / f).read_bytes() == (out / "fault" / f).read_bytes() for f in ("trajectory.tum", "map.pgm")}
back = re.findall(r"the broker is back: (\d+) connections reconnected after ([\d.]+) s", log)
gw = re.findall(r"reconnected to the broker after ([\d.]+) s", log)
print(f"broker stopped for {started - stopped:.1f} s; topology: {back or 'no reconnection logged'}; "
      f"gateway: reconnected after {gw or '-'} s; sent {run.get('sent')}, answered {run.get('answered')}, "
      f"dropped {run.get('dropped')}, resent {run.get('resent')}, reconnects {run.get('reconnects')}, "
      f"partial {run.get('partial')}; exit {rc}")
print("| RabbitMQ restart | `rabbitmqctl stop_app`, %.0f s, `start_app` | at once (connection closed by the broker) "
      "| topology %s s, gateway %s s after the broker went (%.1f s after start_app) | %s | trajectory.tum %s, map.pgm %s |" % (
          started - stopped, back[-1][1] if back else "?", gw[-1] if gw else "?",
          max([float(b[1]) for b in back] + [float(g) for g in gw] + [0]) - (started - stopped),
          run.get("dropped", "?"), "identical" if same["trajectory.tum"] else "DIFFERENT",
          "identical" if same["map.pgm"] else "DIFFERENT"))
sys.exit(0 if all(same.values()) and rc == 0 else 1)
PY
