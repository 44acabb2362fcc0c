#!/usr/bin/env bash
# Memory and time of many particles on a whole log, serial core (see ManyParticlesProbe):
#   tools/bench-particles.sh [PARTICLES [SEED [THREADS [EVERY [DATA_FILE [CONFIG|ros [RELATIONS]]]]]]]
# Default: 1000 particles, seed 1, all cores, a row every 50 processed readings, the full ACES
# log with the ROS defaults and its relations; heap -Xmx4g (BENCH_JAVA_OPTS to change).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
DATA_DIR="${STORMSLAM_DATA:-$ROOT/../shared/data}"
PARTICLES="${1:-1000}"
SEED="${2:-1}"
THREADS="${3:-$(nproc)}"
EVERY="${4:-50}"
DATA="${5:-$DATA_DIR/freiburg/aces.clf}"
CONFIG="${6:-ros}"
RELATIONS="${7:-$DATA_DIR/freiburg/aces.relations}"
echo "bench: building slam-core with its benchmarks..." >&2
mvn -q -B -pl slam-core -DskipTests package >&2
CP="slam-core/target/test-classes:slam-core/target/classes:$(cat slam-core/target/bench-classpath.txt)"
# shellcheck disable=SC2086
exec java ${BENCH_JAVA_OPTS:--Xmx4g} -cp "$CP" org.stormslam.core.bench.ManyParticlesProbe \
  "$DATA" "$CONFIG" "$PARTICLES" "$SEED" "$THREADS" "$EVERY" "$RELATIONS"
