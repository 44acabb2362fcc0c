#!/usr/bin/env bash
# A private ZooKeeper for ZooKeeper-restart tests and drills, never the shared one on 2181:
#   tools/faults/zk-node.sh start|stop|wipe|status [PORT]
# PORT (default 2182): 127.0.0.1:PORT, data and logs in /tmp/stormslam-zk-PORT. `stop` then
# `start` is a restart that keeps the sessions (clients back within their timeout keep their
# ephemeral znodes); `wipe` (stopped) deletes the data, so that after `start` every session has
# expired and every znode is gone — the worst case of a ZooKeeper restart. Every wait is bounded.
set -euo pipefail
cmd="${1:?usage: zk-node.sh start|stop|wipe|status [PORT]}"
PORT="${2:-2182}"
DIR="/tmp/stormslam-zk-$PORT"
ZK_HOME=/usr/share/zookeeper
ready() { [[ "$(timeout 2 bash -c "exec 3<>/dev/tcp/127.0.0.1/$PORT; echo srvr >&3; cat <&3" 2>/dev/null)" == *"Zookeeper version"* ]]; }
zk() { ZOO_LOG_DIR="$DIR/logs" ZOOPIDFILE="$DIR/zk.pid" timeout 60 "$ZK_HOME/bin/zkServer.sh" "$1" "$DIR/zoo.cfg" >>"$DIR/logs/ctl.log" 2>&1; }
case "$cmd" in
  start)
    [[ -x "$ZK_HOME/bin/zkServer.sh" ]] || { echo "zk-node: Debian's zookeeper is not installed (tools/ci-services.sh installs it)" >&2; exit 3; }
    ready && exit 0
    mkdir -p "$DIR/data" "$DIR/logs"
    cat > "$DIR/zoo.cfg" <<CFG
tickTime=500
minSessionTimeout=1000
initLimit=10
syncLimit=5
dataDir=$DIR/data
clientPort=$PORT
clientPortAddress=127.0.0.1
admin.enableServer=false
4lw.commands.whitelist=srvr
CFG
    zk start
    for _ in $(seq 60); do ready && exit 0; sleep 0.5; done
    echo "zk-node: ZooKeeper did not answer on $PORT within 30 s (log: $DIR/logs)" >&2; exit 1 ;;
  stop) [[ -f "$DIR/zoo.cfg" ]] && zk stop || true ;;
  wipe) rm -rf "$DIR/data" ;;
  status) ready ;;
  *) echo "zk-node: unknown command $cmd" >&2; exit 2 ;;
esac
