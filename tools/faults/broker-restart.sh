#!/usr/bin/env bash
# Fault drill: RabbitMQ restarted mid-run (rabbitmqctl stop_app / start_app: every connection
# closed, every non-durable queue deleted), on a RabbitMQ node of its own (never the shared one):
#   tools/faults/broker-restart.sh [INPUT [AT_S [FOR_S [OUT]]]]
# defaults: the full ACES log (../shared/data/freiburg/aces.clf, else data/aces_300.clf), the
# broker stopped 40 s into the replay for 5 s, outputs in out/faults/broker-restart. Maps INPUT
# with --serial and then through the local topology (--parallelism 2, ZooKeeper
# ${ZK:-127.0.0.1:2181}) with the fault, and prints the fault table's row; exit 0 when
# trajectory.tum and map.pgm equal the serial run's byte for byte.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
. "$ROOT/tools/faults/lib.sh"
drill_args "$@"
PORT="${RABBIT_FAULT_PORT:-5673}"
NODE="$ROOT/tools/faults/rabbit-node.sh"
URL="amqp://guest:guest@127.0.0.1:$PORT/%2F"  # the private node's loopback-only guest account

"$NODE" start "$PORT" || exit 1
trap '"$NODE" stop "$PORT"' EXIT
rm -rf "$OUT" && mkdir -p "$OUT"
serial_reference
say "local topology with the broker stopped ${AT} s in for ${FOR} s"
start_faulty_run --broker "$URL" --zk "${ZK:-127.0.0.1:2181}"
sleep "$AT"
"$NODE" stop-app "$PORT"; down=$(date +%s.%N)
sleep "$FOR"
"$NODE" start-app "$PORT"; up=$(date +%s.%N)
wait "$run"; rc=$?
say "the run exited $rc (log: $OUT/fault.log)"
report "RabbitMQ restart" "\`rabbitmqctl stop_app\`, ${FOR} s, \`start_app\`" "$down" "$up" "$rc"
