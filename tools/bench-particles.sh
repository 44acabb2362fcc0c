#!/usr/bin/env bash
# Memory and time of many particles on a whole log, serial core; see ManyParticlesProbe.
#   tools/bench-particles.sh [PARTICLES [SEED [THREADS [EVERY [DATA_FILE [CONFIG|ros [RELATIONS]]]]]]]
# Default: 1000 particles, seed 1, all cores, a row every 50 processed readings, the full ACES
# log with the ROS defaults and its relations; heap -Xmx4g (BENCH_JAVA_OPTS to change).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA_DIR="${STORMSLAM_DATA:-$ROOT/../shared/data}"
BENCH_JAVA_OPTS="${BENCH_JAVA_OPTS:--Xmx4g}" exec "$ROOT/tools/bench-core.sh" \
  --main ManyParticlesProbe "${5:-$DATA_DIR/freiburg/aces.clf}" "${6:-ros}" "${1:-1000}" \
  "${2:-1}" "${3:-$(nproc)}" "${4:-50}" "${7:-$DATA_DIR/freiburg/aces.relations}"
