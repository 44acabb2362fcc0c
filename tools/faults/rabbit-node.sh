#!/usr/bin/env bash
# A private RabbitMQ node for broker-restart tests and drills, never the shared one:
#   tools/faults/rabbit-node.sh start|stop|stop-app|start-app|status [PORT]
# PORT (default 5673) picks the node: name rabbit-PORT@localhost, AMQP on 127.0.0.1:PORT,
# distribution port PORT+20000, data and logs under /tmp/stormslam-rabbit-PORT. guest/guest.
# stop-app / start-app are what an operator's `rabbitmqctl stop_app` / `start_app` do:
# every connection is closed and every non-durable queue deleted. Every wait is bounded.
set -euo pipefail
cmd="${1:?usage: rabbit-node.sh start|stop|stop-app|start-app|status [PORT]}"
PORT="${2:-5673}"
NODE="rabbit-$PORT@localhost"
BASE="/tmp/stormslam-rabbit-$PORT"
port_open() { (exec 3<>"/dev/tcp/127.0.0.1/$PORT") 2>/dev/null; }
ctl() { timeout 30 rabbitmqctl -q -n "$NODE" "$@"; }
await() {
  for _ in $(seq 60); do
    if ctl await_startup >/dev/null 2>&1 && port_open; then return 0; fi
    sleep 0.5
  done
  echo "rabbit-node: $NODE did not start within 30 s (log: $BASE/log)" >&2
  return 1
}
case "$cmd" in
  start)
    command -v rabbitmq-server >/dev/null || { echo "rabbit-node: rabbitmq-server is not installed (tools/ci-services.sh installs it)" >&2; exit 3; }
    if ctl ping >/dev/null 2>&1; then
      ctl start_app >/dev/null 2>&1 || true
      await
      exit 0
    fi
    mkdir -p "$BASE/mnesia" "$BASE/log"
    # the server drops to the rabbitmq user when started as root
    if [[ $EUID == 0 ]] && id rabbitmq >/dev/null 2>&1; then chown -R rabbitmq: "$BASE"; fi
    RABBITMQ_NODENAME="$NODE" RABBITMQ_NODE_IP_ADDRESS=127.0.0.1 RABBITMQ_NODE_PORT="$PORT" \
      RABBITMQ_DIST_PORT=$((PORT + 20000)) ERL_EPMD_ADDRESS=127.0.0.1 \
      RABBITMQ_MNESIA_BASE="$BASE/mnesia" RABBITMQ_LOG_BASE="$BASE/log" \
      RABBITMQ_PID_FILE="$BASE/pid" RABBITMQ_ENABLED_PLUGINS_FILE="$BASE/enabled_plugins" \
      RABBITMQ_SERVER_ADDITIONAL_ERL_ARGS="-kernel inet_dist_use_interface {127,0,0,1}" \
      rabbitmq-server -detached
    await ;;
  stop) ctl stop >/dev/null 2>&1 || true ;;
  stop-app) ctl stop_app ;;
  start-app) ctl start_app; await ;;
  status) ctl ping >/dev/null 2>&1 && port_open ;;
  *) echo "rabbit-node: unknown command $cmd" >&2; exit 2 ;;
esac
