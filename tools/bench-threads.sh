#!/usr/bin/env bash
# The serial core on two threads against one, paired round by round, beside the machine's
# two-thread ceiling measured in each round (CPU probe).
#   tools/bench-threads.sh [DATA_FILE [CONFIG|ros [PARTICLES [READINGS [ROUNDS]]]]]
# Default: the full ACES log, ROS defaults, 30 particles, every reading of the log, 5 rounds.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
DATA_DIR="${STORMSLAM_DATA:-$ROOT/../shared/data}"
DATA="${1:-$DATA_DIR/freiburg/aces.clf}"
CONFIG="${2:-ros}"
PARTICLES="${3:-30}"
READINGS="${4:-100000}"
ROUNDS="${5:-5}"
echo "bench: building slam-core with its benchmarks..." >&2
mvn -q -B -pl slam-core -DskipTests package >&2
CP="slam-core/target/test-classes:slam-core/target/classes:$(cat slam-core/target/bench-classpath.txt)"
# shellcheck disable=SC2086
exec java ${BENCH_JAVA_OPTS:--Xmx1536m} -cp "$CP" org.stormslam.core.bench.ThreadsBenchmark \
  "$DATA" "$CONFIG" "$PARTICLES" "$READINGS" "$ROUNDS"
