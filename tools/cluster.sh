#!/usr/bin/env bash
# A pseudo-distributed Storm cluster on this machine, from the Maven jars (docs/cluster.md):
# ZooKeeper (Storm's shaded copy; skipped with --zk), Nimbus and K Supervisors with two worker
# slots each, every one its own JVM, with a generated storm.home under out/cluster/. Each host
# (nimbus: ZooKeeper and Nimbus; sup1 ... supK) is a Linux network namespace with its own
# address on a bridge (tools/cluster/hosts.sh); where namespaces cannot be made, all is 127.0.0.1.
#
#   tools/cluster.sh up [--supervisors K] [--bandwidth RATE] [--loopback] [--zk HOST:PORT]
#                                            start (or confirm) the cluster (K = 2; RATE caps
#                                            each supervisor's link, e.g. 1gbit; --loopback: no
#                                            namespaces); needs STORMSLAM_BROKER_URL (the
#                                            workers inherit it) and takes the checkpoints'
#                                            STORMSLAM_REDIS_URL (redis://127.0.0.1:6379/0)
#   tools/cluster.sh map INPUT [--parallelism P] [--workers W] [map's options...]
#                                            map INPUT through the running cluster (submit,
#                                            replay, outputs, kill): ./stormslam map --cluster
#   tools/cluster.sh submit [--name N] [--parallelism P] [--workers W] [--config F]
#                    [--particles N] [--seed S] [--set K=V] [--zk C] [--session ID] [--step-timeout S]
#                    [--session-grace S] [--sessions N] [--max-scan-rate R] [--no-wait]             submit the shaded topology jar (broker URL from
#                                            STORMSLAM_BROKER_URL) and wait until it runs
#   tools/cluster.sh build                   build (if stale) and check the shaded jar
#   tools/cluster.sh status                  daemons, slots, topologies, the sessions' checkpoints
#   tools/cluster.sh kill NAME               kill one topology
#   tools/cluster.sh down                    kill every topology, stop the daemons
#
# Every command is idempotent and every wait is bounded. Settings (environment):
#   STORMSLAM_CLUSTER_DIR (out/cluster)  CLUSTER_ZK_PORT (2182)  CLUSTER_NIMBUS_PORT (6627)
#   CLUSTER_SUPERVISOR_PORT (6628)  CLUSTER_SLOT_PORTS ("6700 6701"), the same on every host
#   (on loopback, supervisor i adds i-1 to its Thrift port and 10·(i-1) to its slots);
#   CLUSTER_SUBNET (10.213.0), CLUSTER_NET_PREFIX (stormslam): see tools/cluster/hosts.sh
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
HOME_DIR="${STORMSLAM_CLUSTER_DIR:-$ROOT/out/cluster}"
ZK_PORT="${CLUSTER_ZK_PORT:-2182}"
NIMBUS_PORT="${CLUSTER_NIMBUS_PORT:-6627}"
SUPERVISOR_PORT="${CLUSTER_SUPERVISOR_PORT:-6628}"
read -r -a SLOT_PORTS <<<"${CLUSTER_SLOT_PORTS:-6700 6701}"
RUN="$HOME_DIR/run"
LOGS="$HOME_DIR/logs"
JAR_GLOB="$ROOT/topology/target/topology-*-storm.jar"
# SubmitTopology and ClusterControl with picocli: the client side, never uploaded to the workers
SUBMIT_GLOB="$ROOT/cli/target/cli-*-submit.jar"

say() { printf 'cluster: %s\n' "$*" >&2; }
die() { say "$*"; exit 1; }
port_open() { (exec 3<>"/dev/tcp/$1/$2") 2>/dev/null; } # ADDRESS PORT
redis_answers() { # URL: a TCP connection to its host:port
  [[ "$1" =~ ^redis://([^@/]*@)?([^:/@]+)(:([0-9]+))? ]] && port_open "${BASH_REMATCH[2]}" "${BASH_REMATCH[4]:-6379}"
}
zk_ready() { # HOST:PORT
  [[ "$(timeout 2 bash -c "exec 3<>/dev/tcp/${1%:*}/${1##*:}; echo srvr >&3; cat <&3" 2>/dev/null)" == *"Zookeeper version"* ]]
}
storm_version() { sed -n 's:.*<storm.version>\(.*\)</storm.version>.*:\1:p' "$ROOT/pom.xml" | head -1; }

# pid of a daemon we started, if it still runs
alive_pid() { # NAME
  local f="$RUN/$1.pid" pid
  [[ -f "$f" ]] || return 1
  pid="$(cat "$f")"
  [[ -n "$pid" ]] && kill -0 "$pid" 2>/dev/null && grep -qaF "$HOME_DIR" "/proc/$pid/cmdline" 2>/dev/null &&
    { echo "$pid"; return 0; }
  return 1
}

# Whether a daemon just started has exited: its pid is gone. (Not `! alive_pid`: between the
# fork and the exec the pid still runs this script, whose command line alive_pid does not own.)
exited() { # NAME
  local pid
  pid="$(cat "$RUN/$1.pid" 2>/dev/null)"
  [[ -z "$pid" ]] || ! kill -0 "$pid" 2>/dev/null
}

# Waits up to $2 s for $1 to succeed (a command string); returns its status.
wait_for() { # COMMAND SECONDS
  local deadline=$((SECONDS + $2))
  until eval "$1"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.25
  done
}

# shellcheck source=cluster/hosts.sh
source "$ROOT/tools/cluster/hosts.sh"

supervisors() { # sup1 ... supK of the running (or starting) cluster
  local i
  for ((i = 1; i <= $(cat "$RUN/supervisors" 2>/dev/null || echo 0); i++)); do echo "sup$i"; done
}
# a supervisor's storm.home; its Thrift port and worker slots
host_home() { echo "$HOME_DIR/hosts/$1"; }
port_shift() { [[ "$(net_mode)" == netns ]] && echo 0 || echo $((${1#sup} - 1)); } # SUPERVISOR
supervisor_port() { echo $((SUPERVISOR_PORT + $(port_shift "$1"))); }
slot_ports() { local p; for p in "${SLOT_PORTS[@]}"; do echo $((p + 10 * $(port_shift "$1"))); done; }

# --- storm.home: lib/, lib-worker/, conf/storm.yaml, log4j2/{cluster,worker}.xml

link_jars() { # PROFILE DIR
  local cp="$HOME_DIR/$1.classpath" version
  version="$(storm_version)"
  if [[ ! -s "$cp" || "$(cat "$HOME_DIR/$1.version" 2>/dev/null)" != "$version" ]]; then
    say "resolving Storm $version ($1) with Maven"
    mvn -o -q -B -f "$ROOT/tools/cluster/storm-home.pom.xml" -P"$1" -Dstorm.version="$version" \
      dependency:build-classpath -Dmdep.outputFile="$cp" >"$LOGS/maven-$1.log" 2>&1 ||
      mvn -q -B -f "$ROOT/tools/cluster/storm-home.pom.xml" -P"$1" -Dstorm.version="$version" \
        dependency:build-classpath -Dmdep.outputFile="$cp" >"$LOGS/maven-$1.log" 2>&1 ||
      die "cannot resolve storm-$1 $version (see $LOGS/maven-$1.log)"
    echo "$version" >"$HOME_DIR/$1.version"
  fi
  rm -rf "$HOME_DIR/$2" && mkdir -p "$HOME_DIR/$2"
  tr ':' '\n' <"$cp" | while read -r jar; do
    [[ -f "$jar" ]] || die "$jar from $cp is gone; remove $cp and retry"
    ln -s "$jar" "$HOME_DIR/$2/"
  done
}

# log4j2 layout that masks the password of any amqp:// or redis:// URL, also JSON-escaped
# (amqp:\/\/): should a topology's configuration hold one, the submitter, Nimbus and the workers
# log it
layout() {
  cat <<'XML'
      <PatternLayout pattern="%d{yyyy-MM-dd HH:mm:ss.SSS} %-5p [%t] %c{1.} - %m%n">
        <replace regex="((amqps?|redis):(\\?/){2}[^:/@\s\\]*):[^@\s]*@" replacement="$1:***@"/>
      </PatternLayout>
XML
}

# storm.yaml of one host: what it advertises (storm.local.hostname), where it keeps its state
storm_yaml() { # HOST STORM_HOME LOG_DIR SUPERVISOR_PORT SLOT_PORT...
  local host="$1" home="$2" logs="$3" sport="$4" slots="" p
  shift 4
  for p in "$@"; do slots+="  - $p"$'\n'; done
  cat <<YAML
# generated by tools/cluster.sh: host $host of a one-machine cluster ($(net_mode))
storm.zookeeper.servers: ["${STORM_ZK%:*}"]
storm.zookeeper.port: ${STORM_ZK##*:}
storm.zookeeper.root: "/stormslam-storm"
storm.local.dir: "$home/data"
storm.local.hostname: "$(host_address "$host")"
storm.log.dir: "$logs"
nimbus.seeds: ["$(host_address nimbus)"]
nimbus.thrift.port: $NIMBUS_PORT
nimbus.monitor.freq.secs: 2
# workers report their executors to Nimbus this often (default 60): ClusterControl wait-active
executor.metrics.frequency.secs: 2
supervisor.thrift.port: $sport
supervisor.slots.ports:
${slots}supervisor.worker.shutdown.sleep.secs: 1
worker.childopts: "-Xmx%HEAP-MEM%m -XX:+UseParallelGC -Djava.net.preferIPv4Stack=true -XX:+HeapDumpOnOutOfMemoryError -XX:HeapDumpPath=artifacts/heapdump"
YAML
}

write_home() {
  mkdir -p "$HOME_DIR"/{conf,log4j2,data,extlib} "$RUN" "$LOGS"
  link_jars daemons lib
  link_jars worker lib-worker
  # Nimbus and the clients
  storm_yaml nimbus "$HOME_DIR" "$LOGS" "$SUPERVISOR_PORT" "${SLOT_PORTS[@]}" >"$HOME_DIR/conf/storm.yaml"
  # each supervisor: its own storm.home (state, logs, advertised address), the same jars
  local sup home d
  rm -rf "$HOME_DIR/hosts"
  for sup in $(supervisors); do
    home="$(host_home "$sup")"
    mkdir -p "$home"/{conf,data} "$LOGS/$sup"
    for d in lib lib-worker extlib log4j2; do ln -s "$HOME_DIR/$d" "$home/$d"; done
    # shellcheck disable=SC2046
    storm_yaml "$sup" "$home" "$LOGS/$sup" "$(supervisor_port "$sup")" $(slot_ports "$sup") \
      >"$home/conf/storm.yaml"
  done
  cat >"$HOME_DIR/log4j2/cluster.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- Nimbus, Supervisor, ZooKeeper and the clients: \${sys:storm.log.dir}/\${sys:logfile.name} -->
<Configuration shutdownHook="disable">
  <Appenders>
    <RollingFile name="A1" fileName="\${sys:storm.log.dir}/\${sys:logfile.name}"
                 filePattern="\${sys:storm.log.dir}/\${sys:logfile.name}.%i.gz">
$(layout)
      <Policies><SizeBasedTriggeringPolicy size="50 MB"/></Policies>
      <DefaultRolloverStrategy max="3"/>
    </RollingFile>
  </Appenders>
  <Loggers>
    <Root level="info"><AppenderRef ref="A1"/></Root>
  </Loggers>
</Configuration>
XML
  cat >"$HOME_DIR/log4j2/worker.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<!-- workers (and their log writers): logs/workers-artifacts/TOPOLOGY-ID/PORT/worker.log{,.out,.err} -->
<Configuration shutdownHook="disable">
  <Properties>
    <Property name="dir">\${sys:workers.artifacts}/\${sys:storm.id}/\${sys:worker.port}</Property>
  </Properties>
  <Appenders>
    <RollingFile name="A1" fileName="\${dir}/\${sys:logfile.name}" filePattern="\${dir}/\${sys:logfile.name}.%i.gz">
$(layout)
      <Policies><SizeBasedTriggeringPolicy size="50 MB"/></Policies>
      <DefaultRolloverStrategy max="3"/>
    </RollingFile>
    <RollingFile name="STDOUT" fileName="\${dir}/\${sys:logfile.name}.out" filePattern="\${dir}/\${sys:logfile.name}.out.%i.gz">
$(layout)
      <Policies><SizeBasedTriggeringPolicy size="50 MB"/></Policies>
      <DefaultRolloverStrategy max="1"/>
    </RollingFile>
    <RollingFile name="STDERR" fileName="\${dir}/\${sys:logfile.name}.err" filePattern="\${dir}/\${sys:logfile.name}.err.%i.gz">
$(layout)
      <Policies><SizeBasedTriggeringPolicy size="50 MB"/></Policies>
      <DefaultRolloverStrategy max="1"/>
    </RollingFile>
  </Appenders>
  <Loggers>
    <Root level="info"><AppenderRef ref="A1"/></Root>
    <Logger name="STDOUT" level="info" additivity="false"><AppenderRef ref="STDOUT"/></Logger>
    <Logger name="STDERR" level="info" additivity="false"><AppenderRef ref="STDERR"/></Logger>
  </Loggers>
</Configuration>
XML
}

# --- daemons

# Starts a daemon on HOST (in its namespace) with the given storm.home; logs in LOG_DIR/NAME.log.
start_daemon() { # NAME HOST STORM_HOME LOG_DIR HEAP MAIN [ARGS...]
  local name="$1" host="$2" home="$3" logs="$4" heap="$5" main="$6" pid prefix
  shift 6
  read -r -a prefix <<<"$(host_prefix "$host")"
  if pid="$(alive_pid "$name")"; then
    say "$name already running (pid $pid)"
    return
  fi
  # `ip netns exec` and nohup exec the JVM: $! is its pid
  "${prefix[@]}" nohup java -Xmx"$heap" -Djava.net.preferIPv4Stack=true \
    -Dstorm.home="$home" -Dstorm.log.dir="$logs" -Dlogfile.name="$name.log" \
    -Dlog4j.configurationFile="$HOME_DIR/log4j2/cluster.xml" \
    -cp "$home/lib/*:$home/conf" "$main" "$@" >"$logs/$name.out" 2>&1 </dev/null &
  echo $! >"$RUN/$name.pid"
  say "$name started on $host $(host_address "$host") (pid $!, log $logs/$name.log)"
}

await_port() { # NAME ADDRESS PORT SECONDS LOG
  local t0=$SECONDS
  wait_for "port_open $2 $3 || exited $1" "$4" || true
  if ! port_open "$2" "$3"; then
    # the time it really waited, and whether the daemon is gone now: a bench run once stopped
    # here within a second of the start, "after 60 s", with Nimbus alive and soon listening
    die "$1 is not listening on $2:$3 after $((SECONDS - t0)) s (of $4)$(exited "$1" &&
      echo ", its pid $(cat "$RUN/$1.pid" 2>/dev/null) is gone" || echo ", though it runs"); see $5"
  fi
  say "$1 ready on $2:$3 ($((SECONDS - t0)) s)"
}

check_port_free() { # PORT WHAT
  [[ "$(net_mode)" == netns ]] && return 0 # a fresh namespace has every port free
  port_open 127.0.0.1 "$1" && die "127.0.0.1:$1 ($2) is taken by another process: stop it or set the port (see tools/cluster.sh)"
  return 0
}

start_zookeeper() {
  mkdir -p "$HOME_DIR/zookeeper"
  cat >"$HOME_DIR/conf/zoo.cfg" <<CFG
tickTime=2000
dataDir=$HOME_DIR/zookeeper
clientPort=$ZK_PORT
clientPortAddress=$(host_address nimbus)
maxClientCnxns=0
admin.enableServer=false
4lw.commands.whitelist=srvr
CFG
  start_daemon zookeeper nimbus "$HOME_DIR" "$LOGS" 256m \
    org.apache.storm.shade.org.apache.zookeeper.server.ZooKeeperServerMain "$HOME_DIR/conf/zoo.cfg"
  local t0=$SECONDS
  wait_for "zk_ready $STORM_ZK || exited zookeeper" 30 && zk_ready "$STORM_ZK" ||
    die "ZooKeeper did not answer on $STORM_ZK within 30 s; see $LOGS/zookeeper.log"
  say "zookeeper ready on $STORM_ZK ($((SECONDS - t0)) s)"
}

# java with the client classpath of a worker (lib-worker) plus the cluster's storm.yaml, the
# shaded topology jar and the submit jar
client_java() { # JAR MAIN [ARGS...]
  local jar="$1"
  shift
  java -Xmx256m -Djava.net.preferIPv4Stack=true -Dstorm.home="$HOME_DIR" -Dstorm.log.dir="$LOGS" \
    -Dlogfile.name=client.log -Dlog4j.configurationFile="$HOME_DIR/log4j2/cluster.xml" \
    -Dstorm.jar="$jar" -cp "$HOME_DIR/lib-worker/*:$HOME_DIR/conf:$jar:$(submit_jar)" "$@"
}

control() { client_java "$(storm_jar)" org.stormslam.cli.cluster.ClusterControl "$@"; }

cluster_up() {
  local sup
  alive_pid nimbus >/dev/null && [[ -n "$(supervisors)" ]] || return 1
  for sup in $(supervisors); do alive_pid "supervisor-$sup" >/dev/null || return 1; done
}
require_up() { cluster_up || die "the cluster is not running: tools/cluster.sh up"; }

# The broker URL the workers get: a loopback broker is reached through the bridge (net_reach).
worker_broker_url() { # URL
  if [[ "$1" =~ ^(amqps?://([^@/]*@)?)([^:/@]+)(:([0-9]+))?(/.*)?$ ]]; then
    local scheme_user="${BASH_REMATCH[1]}" host="${BASH_REMATCH[3]}" port="${BASH_REMATCH[5]}"
    local rest="${BASH_REMATCH[6]}"
    [[ -n "$port" ]] || { [[ "$1" == amqps:* ]] && port=5671 || port=5672; }
    echo "$scheme_user$(net_reach broker "$host:$port")$rest"
  else
    die "STORMSLAM_BROKER_URL is not an amqp://USER:PASSWORD@HOST:PORT/VHOST URL"
  fi
}

# The Redis URL the workers get (checkpoints: STORMSLAM_REDIS_URL, default the loopback
# Redis), reached through the bridge like the broker.
worker_redis_url() { # URL
  if [[ "$1" =~ ^(redis://([^@/]*@)?)([^:/@]+)(:([0-9]+))?(/.*)?$ ]]; then
    local scheme_user="${BASH_REMATCH[1]}" host="${BASH_REMATCH[3]}" port="${BASH_REMATCH[5]:-6379}"
    echo "$scheme_user$(net_reach redis "$host:$port")${BASH_REMATCH[6]}"
  else
    die "STORMSLAM_REDIS_URL is not a redis://[:PASSWORD@]HOST:PORT/DB URL"
  fi
}

cmd_up() {
  local zk="" k=2 rate="" mode=netns
  while (($#)); do
    case "$1" in
      --zk) zk="${2:?--zk needs HOST:PORT}"; shift 2 ;;
      --supervisors) k="${2:?--supervisors needs K}"; shift 2 ;;
      --bandwidth) rate="${2:?--bandwidth needs a rate, e.g. 1gbit}"; shift 2 ;;
      --loopback) mode=loopback; shift ;;
      *) die "up: unknown option $1" ;;
    esac
  done
  [[ "$k" =~ ^[1-9][0-9]?$ ]] || die "--supervisors must be 1 ... 99: $k"
  command -v java >/dev/null || die "java (17+) is not on PATH"
  # the workers read the broker URL from their environment, inherited from the supervisor
  [[ -n "${STORMSLAM_BROKER_URL:-}" ]] ||
    die "set STORMSLAM_BROKER_URL (amqp://USER:PASSWORD@HOST:PORT/VHOST) before up: the workers inherit it"
  mkdir -p "$RUN" "$LOGS"
  if cluster_up; then
    say "already up ($(net_mode), $(supervisors | wc -l) supervisor(s), ZooKeeper $(cat "$RUN/zk.connect"), Nimbus $(host_address nimbus):$NIMBUS_PORT)"
    [[ -z "$zk" || "$(cat "$RUN/zk.origin")" == "$zk" ]] ||
      die "it runs on ZooKeeper $(cat "$RUN/zk.origin"), not $zk: tools/cluster.sh down first"
    return
  fi
  local t0=$SECONDS
  if alive_pid nimbus >/dev/null || alive_pid zookeeper >/dev/null || [[ -n "$(supervisors)" ]]; then
    say "partly up: taking it down first"
    cmd_down
  fi
  net_plan "$mode"
  echo "$k" >"$RUN/supervisors"
  if [[ -n "$zk" ]]; then
    [[ "$zk" == *:* ]] || zk="$zk:2181"
    zk_ready "$zk" || die "no ZooKeeper answers on $zk"
  fi
  if [[ "$(net_mode)" == loopback ]]; then
    check_port_free "$NIMBUS_PORT" "Nimbus"
    [[ -n "$zk" ]] || check_port_free "$ZK_PORT" "ZooKeeper"
    for sup in $(supervisors); do
      check_port_free "$(supervisor_port "$sup")" "Supervisor $sup"
      for p in $(slot_ports "$sup"); do check_port_free "$p" "worker slot of $sup"; done
    done
  fi
  net_up "$k" "$rate"
  # ZooKeeper as every host reaches it (the gateways, here, use the same address)
  if [[ -n "$zk" ]]; then STORM_ZK="$(net_reach zookeeper "$zk")"; else STORM_ZK="$(host_address nimbus):$ZK_PORT"; fi
  # a fresh cluster every time: no state survives a down (Nimbus drops the topologies that
  # a shared ZooKeeper still lists but whose jars are gone)
  rm -rf "$HOME_DIR/data" "$LOGS"/sup* "$LOGS/workers-artifacts"
  [[ -n "$zk" ]] || rm -rf "$HOME_DIR/zookeeper"
  write_home
  echo "$STORM_ZK" >"$RUN/zk.connect"
  echo "${zk:-$STORM_ZK}" >"$RUN/zk.origin"
  [[ -n "$zk" ]] || start_zookeeper
  start_daemon nimbus nimbus "$HOME_DIR" "$LOGS" 512m org.apache.storm.daemon.nimbus.Nimbus
  local url redis sup
  url="$(worker_broker_url "$STORMSLAM_BROKER_URL")"
  redis="${STORMSLAM_REDIS_URL:-redis://127.0.0.1:6379/0}"
  redis_answers "$redis" ||
    say "no Redis answers at ${redis##*@}: map --cluster runs without checkpoints (tools/ci-services.sh starts one)"
  redis="$(worker_redis_url "$redis")"
  for sup in $(supervisors); do
    STORMSLAM_BROKER_URL="$url" STORMSLAM_REDIS_URL="$redis" start_daemon "supervisor-$sup" \
      "$sup" "$(host_home "$sup")" "$LOGS/$sup" 256m org.apache.storm.daemon.supervisor.Supervisor
  done
  await_port nimbus "$(host_address nimbus)" "$NIMBUS_PORT" 60 "$LOGS/nimbus.log"
  for sup in $(supervisors); do
    await_port "supervisor-$sup" "$(host_address "$sup")" "$(supervisor_port "$sup")" 60 \
      "$LOGS/$sup/supervisor-$sup.log"
  done
  # Nimbus is ready once it leads and sees every supervisor's slots
  ensure_jar
  control slots --at-least $((k * ${#SLOT_PORTS[@]})) --timeout 60 >"$RUN/slots.txt" 2>&1 ||
    die "Nimbus does not report the supervisors' slots: $(tail -1 "$RUN/slots.txt"); see $LOGS/nimbus.log"
  say "up in $((SECONDS - t0)) s: $(cat "$RUN/slots.txt")"
}

# --- the shaded topology jar

storm_jar() {
  local jar
  jar="$(ls $JAR_GLOB 2>/dev/null | head -1)"
  [[ -n "$jar" ]] || die "no shaded topology jar in topology/target"
  echo "$jar"
}

submit_jar() {
  local jar
  jar="$(ls $SUBMIT_GLOB 2>/dev/null | head -1)"
  [[ -n "$jar" ]] || die "no submit jar in cli/target"
  echo "$jar"
}

# Builds the shaded jar and the submit jar when either is missing or older than a source or POM,
# then checks the shaded jar.
ensure_jar() {
  local jar submit
  jar="$(ls $JAR_GLOB 2>/dev/null | head -1 || true)"
  submit="$(ls $SUBMIT_GLOB 2>/dev/null | head -1 || true)"
  if [[ -z "$jar" || -z "$submit" ]] ||
     [[ -n "$(find "$ROOT/pom.xml" "$ROOT"/{slam-core,topology,cli}/pom.xml \
        "$ROOT"/{slam-core,topology,cli}/src/main -newer "$jar" -print -quit)" ]] ||
     [[ -n "$(find "$ROOT"/cli/pom.xml "$ROOT"/cli/src/main -newer "$submit" -print -quit)" ]]; then
    say "building the shaded topology jar and the submit jar (Maven)"
    # offline first (fast, and what CI has fetched); online when a dependency was never fetched
    # (a fresh machine whose first command was not the cli's build: bench paper)
    (cd "$ROOT" && { mvn -o -q -B -pl slam-core,topology,cli -am -Dmaven.test.skip=true package ||
      mvn -q -B -pl slam-core,topology,cli -am -Dmaven.test.skip=true package; }) \
      >"$LOGS/maven-build.log" 2>&1 || die "the build failed: see $LOGS/maven-build.log"
  fi
  "$ROOT/tools/check-storm-jar.sh" "$(storm_jar)" >"$LOGS/check-storm-jar.log" 2>&1 ||
    die "the shaded jar is wrong: $(cat "$LOGS/check-storm-jar.log")"
  say "$(cat "$LOGS/check-storm-jar.log")"
}

cmd_submit() {
  require_up
  local name=stormslam wait=1 zk="" args=()
  while (($#)); do
    case "$1" in
      --name) name="${2:?}"; shift 2 ;;
      --zk) zk="${2:?}"; shift 2 ;;
      --no-wait) wait=0; shift ;;
      --parallelism | --workers | --config | --particles | --seed | --set | --session | --step-timeout | --session-grace | --sessions | --max-scan-rate)
        args+=("$1" "${2:?$1 needs a value}"); shift 2 ;;
      *) die "submit: unknown option $1" ;;
    esac
  done
  [[ -n "${STORMSLAM_BROKER_URL:-}" ]] ||
    die "set STORMSLAM_BROKER_URL to the broker's URL (amqp://USER:PASSWORD@HOST:PORT/VHOST)"
  ensure_jar
  local jar t0=$SECONDS
  jar="$(storm_jar)"
  # the gateways register in the cluster's ZooKeeper unless told otherwise; a loopback one is
  # reached from the hosts through the bridge
  if [[ -z "$zk" || "$zk" == "$(cat "$RUN/zk.origin")" ]]; then
    zk="$(cat "$RUN/zk.connect")"
  else
    zk="$(net_reach gateway-zookeeper "$zk")"
  fi
  say "submitting $(basename "$jar") as $name"
  client_java "$jar" org.stormslam.cli.cluster.SubmitTopology --name "$name" --zk "$zk" "${args[@]}" ||
    die "submission failed (client log: $LOGS/client.log)"
  if ((wait)); then
    control wait-active "$name" --timeout 120 ||
      die "$name did not start; see $LOGS/sup*/supervisor-*.log and $LOGS/sup*/workers-artifacts/"
  fi
  say "submit took $((SECONDS - t0)) s"
}

# ./stormslam map INPUT --cluster: ClusterMapCommand submits, replays, writes and kills
cmd_map() {
  require_up
  [[ -n "${STORMSLAM_BROKER_URL:-}" ]] ||
    die "set STORMSLAM_BROKER_URL to the broker's URL (amqp://USER:PASSWORD@HOST:PORT/VHOST)"
  ensure_jar
  "$ROOT/tools/setup-python.sh" >&2
  local jar
  jar="$(storm_jar)"
  client_java "$jar" -Xmx1g -Dstormslam.root="$ROOT" \
    org.stormslam.cli.cluster.ClusterMapCommand --zk "$(cat "$RUN/zk.connect")" "$@"
}

cmd_status() {
  local n pid
  for n in zookeeper nimbus $(supervisors | sed 's/^/supervisor-/'); do
    if pid="$(alive_pid "$n")"; then say "$n running (pid $pid)"; else say "$n not running"; fi
  done
  if cluster_up; then
    say "$(net_mode): $(for h in nimbus $(supervisors); do printf '%s %s  ' "$h" "$(host_address "$h")"; done)ZooKeeper $(cat "$RUN/zk.connect")"
    control slots
    control list
    # the sessions' checkpoints (what a restarted worker restores from)
    control sessions --redis "${STORMSLAM_REDIS_URL:-redis://127.0.0.1:6379/0}" \
      || say "the checkpoint store does not answer"
  fi
}

cmd_kill() {
  require_up
  control kill "${1:?kill NAME}" --wait 0 --timeout 30
}

# worker processes the supervisor launched (its pid files), still alive and ours
worker_pids() {
  local f pid
  for f in "$HOME_DIR"/hosts/*/data/workers/*/pids/*; do
    [[ -e "$f" ]] || continue
    pid="$(basename "$f")"
    kill -0 "$pid" 2>/dev/null && grep -qaF "$HOME_DIR" "/proc/$pid/cmdline" 2>/dev/null && echo "$pid"
  done
  return 0
}

stop_pids() { # WHAT PID...
  local what="$1" pid
  shift
  (($#)) || return 0
  kill "$@" 2>/dev/null || true
  if ! wait_for "! kill -0 $* 2>/dev/null" 20; then
    say "$what did not stop within 20 s: kill -9"
    kill -9 "$@" 2>/dev/null || true
    for pid in "$@"; do wait_for "! kill -0 $pid 2>/dev/null" 5 || say "pid $pid survives kill -9"; done
  fi
}

cmd_down() {
  local t0=$SECONDS pid name
  if cluster_up && [[ -n "$(ls $JAR_GLOB 2>/dev/null)" ]]; then
    for name in $(control list 2>/dev/null | awk 'NR > 1 && $1 != "no" {print $1}'); do
      control kill "$name" --wait 0 --timeout 30 || say "could not kill $name; stopping anyway"
    done
  fi
  # the supervisors stop the workers of killed topologies within a few seconds
  wait_for '[[ -z "$(worker_pids)" ]] || ! cluster_up' 15 || true
  for name in $(supervisors | sed 's/^/supervisor-/') nimbus; do
    if pid="$(alive_pid "$name")"; then stop_pids "$name" "$pid"; say "$name stopped"; fi
    rm -f "$RUN/$name.pid"
  done
  # workers outlive their supervisor
  mapfile -t pids < <(worker_pids)
  ((${#pids[@]} == 0)) || { stop_pids "workers" "${pids[@]}"; say "stopped ${#pids[@]} worker process(es)"; }
  if pid="$(alive_pid zookeeper)"; then stop_pids zookeeper "$pid"; say "zookeeper stopped"; fi
  rm -f "$RUN/zookeeper.pid" "$RUN/zk.connect" "$RUN/zk.origin" "$RUN/supervisors"
  net_down
  say "down ($((SECONDS - t0)) s)"
}

cmd="${1:-}"
[[ $# -gt 0 ]] && shift
case "$cmd" in
  up) cmd_up "$@" ;;
  build) mkdir -p "$LOGS" && ensure_jar ;;
  submit) cmd_submit "$@" ;;
  map) cmd_map "$@" ;;
  status) cmd_status ;;
  kill) cmd_kill "$@" ;;
  down) cmd_down ;;
  *) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0" >&2; exit 2 ;;
esac
