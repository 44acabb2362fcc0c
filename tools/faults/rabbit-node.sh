#!/usr/bin/env bash
# A private RabbitMQ node for broker-restart tests and drills, never the shared one:
#   tools/faults/rabbit-node.sh start|start-tls|stop|stop-app|start-app|status [PORT]
# PORT (default 5673) picks the node: name rabbit-PORT@localhost, AMQP on 127.0.0.1:PORT,
# distribution port PORT+20000, data and logs under /tmp/stormslam-rabbit-PORT. guest/guest;
# the stormslam queues bounded as on the shared server (tools/rabbit-policy.sh).
# start-tls makes a node that speaks only AMQP over TLS (amqps) on PORT, with a CA made now
# (openssl): $BASE/tls/ca.pem signed its certificate (for 127.0.0.1 only, not localhost), and
# $BASE/tls/other-ca.pem is a CA that signed nothing (a client trusting it must refuse the node).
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
# A fresh CA and server certificate in $BASE/tls, and the node's configuration to use them.
make_tls() {
  local d="$BASE/tls"
  rm -rf "$d" && mkdir -p "$d"
  local subj=(-subj "/CN=stormslam test CA $PORT")
  openssl req -x509 -newkey rsa:2048 -nodes -days 2 -keyout "$d/ca.key" -out "$d/ca.pem" "${subj[@]}" 2>/dev/null
  openssl req -x509 -newkey rsa:2048 -nodes -days 2 -keyout "$d/other-ca.key" -out "$d/other-ca.pem" \
    -subj "/CN=stormslam unrelated CA $PORT" 2>/dev/null
  openssl req -newkey rsa:2048 -nodes -keyout "$d/server.key" -out "$d/server.csr" -subj "/CN=stormslam test broker" 2>/dev/null
  printf 'subjectAltName=IP:127.0.0.1\nextendedKeyUsage=serverAuth\n' > "$d/server.ext"
  openssl x509 -req -in "$d/server.csr" -CA "$d/ca.pem" -CAkey "$d/ca.key" -CAcreateserial \
    -days 2 -extfile "$d/server.ext" -out "$d/server.pem" 2>/dev/null
  cat > "$BASE/rabbitmq.conf" <<CONF
listeners.tcp = none
listeners.ssl.default = 127.0.0.1:$PORT
ssl_options.cacertfile = $d/ca.pem
ssl_options.certfile = $d/server.pem
ssl_options.keyfile = $d/server.key
ssl_options.verify = verify_none
ssl_options.fail_if_no_peer_cert = false
CONF
}
case "$cmd" in
  start|start-tls)
    command -v rabbitmq-server >/dev/null || { echo "rabbit-node: rabbitmq-server is not installed (tools/ci-services.sh installs it)" >&2; exit 3; }
    if ctl ping >/dev/null 2>&1; then
      ctl start_app >/dev/null 2>&1 || true
      await
      exit 0
    fi
    mkdir -p "$BASE/mnesia" "$BASE/log"
    config=()
    if [[ $cmd == start-tls ]]; then
      make_tls
      config=(RABBITMQ_CONFIG_FILE="$BASE/rabbitmq.conf")
    fi
    # the server drops to the rabbitmq user when started as root
    if [[ $EUID == 0 ]] && id rabbitmq >/dev/null 2>&1; then chown -R rabbitmq: "$BASE"; fi
    RABBITMQ_NODENAME="$NODE" RABBITMQ_NODE_IP_ADDRESS=127.0.0.1 RABBITMQ_NODE_PORT="$PORT" \
      RABBITMQ_DIST_PORT=$((PORT + 20000)) ERL_EPMD_ADDRESS=127.0.0.1 \
      RABBITMQ_MNESIA_BASE="$BASE/mnesia" RABBITMQ_LOG_BASE="$BASE/log" \
      RABBITMQ_PID_FILE="$BASE/pid" RABBITMQ_ENABLED_PLUGINS_FILE="$BASE/enabled_plugins" \
      RABBITMQ_SERVER_ADDITIONAL_ERL_ARGS="-kernel inet_dist_use_interface {127,0,0,1}" \
      env "${config[@]}" rabbitmq-server -detached
    await
    "$(dirname "$0")/../rabbit-policy.sh" "$NODE" ;;
  stop) ctl stop >/dev/null 2>&1 || true ;;
  stop-app) ctl stop_app ;;
  start-app) ctl start_app; await ;;
  status) ctl ping >/dev/null 2>&1 && port_open ;;
  *) echo "rabbit-node: unknown command $cmd" >&2; exit 2 ;;
esac
