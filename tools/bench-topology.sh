#!/usr/bin/env bash
# The topology's speed-up benchmark in local mode (embedded broker, ZooKeeper, LocalCluster):
# the serial core, then p = 1..4 ScanMatcher tasks, on the same readings in one JVM.
#   tools/bench-topology.sh [DATA_FILE [CONFIG [PARTICLES [READINGS [KEY=VALUE... P...]]]]]
# Default: the paper's Simbad run (640 beams), its config (every reading processed),
# 100 particles, the first 100 readings, p = 1 2 3 4. Prints CSV (see TopologyBenchmark).
# rounds=R among the KEY=VALUE pairs repeats the serial core and each p R times, interleaved
# (a p's speed-up is then the median of its rounds'; "# round" lines give each).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
DATA_DIR="${STORMSLAM_DATA:-$ROOT/../shared/data}"
DATA="${1:-$DATA_DIR/simbad/simbad_1.txt}"
CONFIG="${2:-config/paper-simbad.yaml}"
PARTICLES="${3:-100}"
READINGS="${4:-100}"
shift $(( $# < 4 ? $# : 4 ))
PS=("${@:-1 2 3 4}")
if [[ -z "${BENCH_SKIP_BUILD:-}" ]]; then # tools/bench-paper.sh builds once for all its runs
  echo "bench: building slam-core and the topology with its benchmarks..." >&2
  mvn -q -B -pl slam-core,topology -am -DskipTests install >&2
fi
CP="topology/target/test-classes:topology/target/classes:$(cat topology/target/bench-classpath.txt)"
# shellcheck disable=SC2068
exec java ${BENCH_JAVA_OPTS:--Xmx4g -XX:+UseParallelGC} -cp "$CP" -Dlog4j2.configurationFile="$ROOT/topology/config/log4j2-local.xml" \
  org.stormslam.topology.bench.TopologyBenchmark "$DATA" "$CONFIG" "$PARTICLES" "$READINGS" ${PS[@]}
