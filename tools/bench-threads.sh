#!/usr/bin/env bash
# The serial core on two threads against one, paired round by round, beside the machine's
# two-thread ceiling measured in each round (CPU probe); see ThreadsBenchmark.
#   tools/bench-threads.sh [DATA_FILE [CONFIG|ros [PARTICLES [READINGS [ROUNDS]]]]]
# Default: the full ACES log, ROS defaults, 30 particles, every reading of the log, 5 rounds.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DATA_DIR="${STORMSLAM_DATA:-$ROOT/../shared/data}"
exec "$ROOT/tools/bench-core.sh" --main ThreadsBenchmark "${1:-$DATA_DIR/freiburg/aces.clf}" \
  "${2:-ros}" "${3:-30}" "${4:-100000}" "${5:-5}"
