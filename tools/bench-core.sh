#!/usr/bin/env bash
# JMH benchmarks of slam-core. Arguments go to JMH, e.g.
#   tools/bench-core.sh ScoreBenchmark -prof gc
#   tools/bench-core.sh FilterStepBenchmark -p dataset=simbad -p particles=100
#   tools/bench-core.sh FilterStepBenchmark -p config=ros -p dataset=aces -p particles=30
#   tools/bench-core.sh FilterStepBenchmark -p config=ros -p dataset=aces -p particles=30 -p threads=1,2
# or, with --main CLASS, one of the benchmark source set's programs (bench-threads.sh,
# bench-particles.sh), with BENCH_JAVA_OPTS (default -Xmx1536m).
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
if [[ "${1:-}" == "--main" ]]; then
  MAIN="org.stormslam.core.bench.$2"
  shift 2
  # shellcheck disable=SC2086
  exec java ${BENCH_JAVA_OPTS:--Xmx1536m} -cp "$CP" "$MAIN" "$@"
fi
exec java -cp "$CP" -Dstormslam.root="$ROOT" -Dstormslam.data="$DATA" \
  org.openjdk.jmh.Main "$@"
