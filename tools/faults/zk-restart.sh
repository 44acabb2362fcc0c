#!/usr/bin/env bash
# Fault drill: ZooKeeper restarted mid-run, on a ZooKeeper of its own (never the shared one):
#   tools/faults/zk-restart.sh [INPUT [AT_S [FOR_S [OUT]]]]
# defaults: the full ACES log (../shared/data/freiburg/aces.clf, else data/aces_300.clf), ZooKeeper
# stopped 40 s into the replay for 5 s (WIPE=1: restarted with its data lost, so every session
# has expired and every znode is gone), outputs in out/faults/zk-restart. The local topology uses
# the embedded broker and that ZooKeeper (--zk); then a second, short run against the same
# ZooKeeper must work, and no Storm znode may be left. Prints the fault table's row; exit 0 when
# the outputs equal the serial run's byte for byte.
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
. "$ROOT/tools/faults/lib.sh"
drill_args "$@"
PORT="${ZK_FAULT_PORT:-2182}"
NODE="$ROOT/tools/faults/zk-node.sh"

"$NODE" start "$PORT" || exit 1
trap '"$NODE" stop "$PORT"' EXIT
rm -rf "$OUT" && mkdir -p "$OUT"
serial_reference
say "local topology with ZooKeeper 127.0.0.1:$PORT stopped ${AT} s in for ${FOR} s${WIPE:+, its data lost}"
start_faulty_run --zk "127.0.0.1:$PORT"
sleep "$AT"
"$NODE" stop "$PORT"; down=$(date +%s.%N)
sleep "$FOR"
[[ -n "${WIPE:-}" ]] && "$NODE" wipe "$PORT"
"$NODE" start "$PORT"; up=$(date +%s.%N)
wait "$run"; rc=$?
say "the run exited $rc (log: $OUT/fault.log)"
report "ZooKeeper restart" "\`zkServer.sh stop\`, ${FOR} s, \`start\`${WIPE:+ (data lost)}" "$down" "$up" "$rc"; ok=$?
say "a later run against the same ZooKeeper"
"$ROOT/stormslam" map "$ROOT/data/aces_300.clf" --parallelism 2 --zk "127.0.0.1:$PORT" --out "$OUT/later" \
  --no-progress >"$OUT/later.log" 2>&1 && later=ok || { later=failed; ok=1; }
left=$("$ROOT/.venv/bin/python" - "$PORT" <<'PY'
import sys
from kazoo.client import KazooClient
zk = KazooClient(hosts=f"127.0.0.1:{sys.argv[1]}"); zk.start(timeout=10)
print(len(zk.get_children("/stormslam-local")) if zk.exists("/stormslam-local") else 0, int(bool(zk.exists("/storm"))))
zk.stop()
PY
)
say "later run: $later; Storm roots left in ZooKeeper: ${left% *}, /storm: ${left#* }"
[[ "$left" == "0 0" ]] || ok=1
exit "$ok"
