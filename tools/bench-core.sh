#!/usr/bin/env bash
# JMH benchmarks of slam-core. Arguments go to JMH, e.g.
#   tools/bench-core.sh ScoreBenchmark -prof gc
#   tools/bench-core.sh FilterStepBenchmark -p dataset=simbad -p particles=100
#   tools/bench-core.sh FilterStepBenchmark -p config=ros -p dataset=aces -p particles=30
# Data: ../shared/data beside the repository, or STORMSLAM_DATA=DIR.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
if [[ -z "${BENCH_SKIP_BUILD:-}" ]]; then # tools/bench-paper.sh builds once for all its runs
  echo "bench: building slam-core with its benchmarks..." >&2
  mvn -q -B -pl slam-core -DskipTests package >&2
fi
DATA="${STORMSLAM_DATA:-$ROOT/../shared/data}"
CP="slam-core/target/test-classes:slam-core/target/classes:$(cat slam-core/target/bench-classpath.txt)"
exec java -cp "$CP" -Dstormslam.root="$ROOT" -Dstormslam.data="$DATA" \
  org.openjdk.jmh.Main "$@"
