#!/usr/bin/env bash
# Installs (Debian packages, only if missing) and starts RabbitMQ, ZooKeeper and Redis on the
# loopback interface for the tests that need real servers, and waits until each answers; installs
# docker-compose (to validate docker-compose.yml) and socat (the cluster's forwarders). Already running
# servers are left as they are. Idempotent; every wait is bounded.
#   RabbitMQ  127.0.0.1:${RABBIT_PORT:-5672}, node ${RABBIT_NODE:-rabbit@localhost}, guest/guest,
#             the stormslam queues bounded (tools/rabbit-policy.sh)
#   ZooKeeper 127.0.0.1:${ZK_PORT:-2181}, data in ${ZK_DIR:-/tmp/stormslam-zk-$ZK_PORT}
#   Redis     127.0.0.1:${REDIS_PORT:-6379}, no persistence (checkpoints live as long as a run),
#             log in ${REDIS_DIR:-/tmp/stormslam-redis-$REDIS_PORT}
set -euo pipefail
RABBIT_PORT="${RABBIT_PORT:-5672}"
RABBIT_NODE="${RABBIT_NODE:-rabbit@localhost}"
ZK_PORT="${ZK_PORT:-2181}"
ZK_DIR="${ZK_DIR:-/tmp/stormslam-zk-$ZK_PORT}"
ZK_HOME=/usr/share/zookeeper
REDIS_PORT="${REDIS_PORT:-6379}"
REDIS_DIR="${REDIS_DIR:-/tmp/stormslam-redis-$REDIS_PORT}"

say() { echo "ci-services: $*" >&2; }
port_open() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }

missing=()
command -v rabbitmq-server >/dev/null || missing+=(rabbitmq-server)
[[ -x "$ZK_HOME/bin/zkServer.sh" ]] || missing+=(zookeeper)
command -v redis-server >/dev/null || missing+=(redis-server)
# tools without their recommendations (docker-compose's would bring a Docker engine):
# docker-compose validates docker-compose.yml (tools/check-compose.sh); socat and iproute2
# make the cluster's simulated hosts (tools/cluster/hosts.sh); openssl the TLS tests' CA
tools=()
command -v docker-compose >/dev/null || tools+=(docker-compose)
command -v socat >/dev/null || tools+=(socat)
command -v ip >/dev/null || tools+=(iproute2)
# openssl makes the CA of the TLS tests' RabbitMQ node (tools/faults/rabbit-node.sh start-tls)
command -v openssl >/dev/null || tools+=(openssl)
if ((${#missing[@]} + ${#tools[@]})); then
  say "installing ${missing[*]} ${tools[*]}"
  export DEBIAN_FRONTEND=noninteractive
  timeout 300 apt-get update -qq
  ((${#missing[@]} == 0)) || timeout 600 apt-get install -y -qq "${missing[@]}" >/dev/null
  ((${#tools[@]} == 0)) || timeout 600 apt-get install -y -qq --no-install-recommends "${tools[@]}" >/dev/null
fi

# --- RabbitMQ
if port_open "$RABBIT_PORT"; then
  say "RabbitMQ already listening on 127.0.0.1:$RABBIT_PORT"
else
  say "starting RabbitMQ on 127.0.0.1:$RABBIT_PORT"
  export RABBITMQ_NODENAME="$RABBIT_NODE" RABBITMQ_NODE_IP_ADDRESS=127.0.0.1 \
         RABBITMQ_NODE_PORT="$RABBIT_PORT" ERL_EPMD_ADDRESS=127.0.0.1 \
         RABBITMQ_DIST_PORT=$((RABBIT_PORT + 20000)) \
         RABBITMQ_SERVER_ADDITIONAL_ERL_ARGS="-kernel inet_dist_use_interface {127,0,0,1}"
  rabbitmq-server -detached
  for _ in $(seq 60); do
    if rabbitmqctl -q -n "$RABBIT_NODE" await_startup >/dev/null 2>&1; then break; fi
    sleep 1
  done
  port_open "$RABBIT_PORT" || { say "RabbitMQ did not start within 60 s"; exit 1; }
fi
"$(dirname "$0")/rabbit-policy.sh" "$RABBIT_NODE"  # every stormslam queue bounded (also on a server already running)

# --- ZooKeeper
zk_ready() { [[ "$(timeout 2 bash -c "exec 3<>/dev/tcp/127.0.0.1/$ZK_PORT; echo srvr >&3; cat <&3" 2>/dev/null)" == *"Zookeeper version"* ]]; }
if zk_ready; then
  say "ZooKeeper already answering on 127.0.0.1:$ZK_PORT"
else
  say "starting ZooKeeper on 127.0.0.1:$ZK_PORT"
  mkdir -p "$ZK_DIR/data" "$ZK_DIR/logs"
  cat > "$ZK_DIR/zoo.cfg" <<CFG
tickTime=2000
initLimit=10
syncLimit=5
dataDir=$ZK_DIR/data
clientPort=$ZK_PORT
clientPortAddress=127.0.0.1
admin.enableServer=false
4lw.commands.whitelist=srvr
CFG
  ZOO_LOG_DIR="$ZK_DIR/logs" ZOOPIDFILE="$ZK_DIR/zk.pid" timeout 60 "$ZK_HOME/bin/zkServer.sh" start "$ZK_DIR/zoo.cfg" >"$ZK_DIR/logs/start.log" 2>&1
  for _ in $(seq 30); do zk_ready && break; sleep 1; done
  zk_ready || { say "ZooKeeper did not answer within 30 s (log: $ZK_DIR/logs)"; exit 1; }
fi

# --- Redis (the checkpoint store of a cluster)
redis_ready() { [[ "$(timeout 2 redis-cli -h 127.0.0.1 -p "$REDIS_PORT" ping 2>/dev/null)" == PONG ]]; }
if redis_ready; then
  say "Redis already answering on 127.0.0.1:$REDIS_PORT"
else
  say "starting Redis on 127.0.0.1:$REDIS_PORT"
  mkdir -p "$REDIS_DIR"
  # the Debian package's service is not used: this one binds to loopback only, keeps nothing on
  # disk, and runs until the machine stops (or redis-cli -p PORT shutdown nosave)
  timeout 30 redis-server --bind 127.0.0.1 --port "$REDIS_PORT" --protected-mode yes \
    --save '' --appendonly no --daemonize yes --dir "$REDIS_DIR" \
    --logfile "$REDIS_DIR/redis.log" --pidfile "$REDIS_DIR/redis.pid"
  for _ in $(seq 30); do redis_ready && break; sleep 1; done
  redis_ready || { say "Redis did not answer within 30 s (log: $REDIS_DIR/redis.log)"; exit 1; }
fi
say "RabbitMQ, ZooKeeper and Redis ready"
