#!/usr/bin/env bash
# The paper's evaluation on this machine (./stormslam bench paper): Table 2 (FilterStepBenchmark,
# JMH) and Figures 4, 5a, 5b, 5c, 6, 7, 8 (TopologyBenchmark in local mode, and
# `./stormslam map --cluster` on 2 simulated hosts), then tools/bench_paper.py writes a CSV and a
# PNG per table and figure, the scaling model and report.md beside the paper's numbers.
#   tools/bench-paper.sh [--quick] [--out DIR]      (default out/bench-paper)
# --quick: fewer particles, readings and tasks, short JMH runs (under 10 minutes on 2 cores).
# The cluster part needs root for the namespaces (else loopback) and a broker:
# STORMSLAM_BROKER_URL, by default tools/ci-services.sh's RabbitMQ on 127.0.0.1.
# Raw outputs stay in DIR/raw/; a cluster this script started is taken down at the end.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
OUT="$ROOT/out/bench-paper"
quick=0
while (($#)); do
  case "$1" in
    --quick) quick=1; shift ;;
    --out) OUT="$(realpath -m "${2:?--out needs DIR}")"; shift 2 ;;
    *) echo "bench paper: unknown option $1 (usage: bench paper [--quick] [--out DIR])" >&2; exit 2 ;;
  esac
done
DATA_DIR="${STORMSLAM_DATA:-$ROOT/../shared/data}"
SIMBAD="$DATA_DIR/simbad/simbad_1.txt"
[[ -f "$SIMBAD" ]] || { echo "bench paper: no $SIMBAD (set STORMSLAM_DATA)" >&2; exit 1; }
# RabbitMQ's loopback-only built-in account, as tools/ci-services.sh sets it up
export STORMSLAM_BROKER_URL="${STORMSLAM_BROKER_URL:-amqp://guest:guest@127.0.0.1:5672/%2F}"

# the paper's Simbad runs (640 beams, every reading processed, 100 particles), without the
# cut-off for Figures 4 and 5 (the paper's cut-off comes in with Figure 6)
# ROUNDS: the serial core and each p of Figures 4 and 5 run that many times, interleaved (local
# mode and on the cluster), their medians taken: this VM's speed drifts ±10% over minutes, and a
# single run per p decided the speed-up targets and the model's check by that drift
if ((quick)); then
  PARTICLES=30 READINGS=60 LOCAL_PS="1 2 3 4 6 8" SHORT_PS="2 4" CLUSTER_PS="1 2 4" ROUNDS=1
  JMH=(-f 1 -wi 1 -w 2s -i 1 -r 3s)
else
  PARTICLES=100 READINGS=100 LOCAL_PS="1 2 3 4 5 6 7 8" SHORT_PS="1 2 3 4" CLUSTER_PS="1 2 3 4" ROUNDS=3
  JMH=()
fi
RAW="$OUT/raw"
mkdir -p "$RAW"
say() { printf 'bench paper: %s\n' "$*" >&2; }
t0=$SECONDS
every_reading=(linearUpdate=0 angularUpdate=0)
printf 'quick=%d particles=%d readings=%d local_ps="%s" short_ps="%s" cluster_ps="%s" rounds=%d\n' \
  "$quick" "$PARTICLES" "$READINGS" "$LOCAL_PS" "$SHORT_PS" "$CLUSTER_PS" "$ROUNDS" >"$RAW/settings.txt"

say "building slam-core and the topology with their benchmarks"
mvn -q -B -pl slam-core,topology -am -DskipTests install >"$RAW/build.log" 2>&1 ||
  { tail -20 "$RAW/build.log" >&2; exit 1; }
tools/setup-python.sh >&2
export BENCH_SKIP_BUILD=1

say "Table 2: the serial filter, 20/60/100 particles, 180 and 640 beams, with and without the cut-off (JMH)"
tools/bench-core.sh FilterStepBenchmark -p dataset=aces,simbad -p particles=20,60,100 -p cutoff=0 \
  "${JMH[@]}" -rf csv -rff "$RAW/table2.csv" >"$RAW/table2.log" 2>&1
tools/bench-core.sh FilterStepBenchmark -p dataset=simbad -p particles=20,60,100 -p cutoff=140 \
  "${JMH[@]}" -rf csv -rff "$RAW/table2-cutoff.csv" >"$RAW/table2-cutoff.log" 2>&1

topology() { # NAME KEY=VALUE... P...
  local name="$1"
  shift
  say "local mode: $name ($(date -u +%H:%M:%S))"
  tools/bench-topology.sh "$SIMBAD" config/paper-simbad.yaml "$PARTICLES" "$READINGS" \
    "${every_reading[@]}" "$@" >"$RAW/$name.csv" 2>"$RAW/$name.log" ||
    { tail -20 "$RAW/$name.log" >&2; exit 1; }
}
# shellcheck disable=SC2086
topology local rounds=$ROUNDS maxScoreEvaluations=0 $LOCAL_PS  # Figures 4, 5a, 5b, 5c
# shellcheck disable=SC2086
topology local-cutoff maxScoreEvaluations=140 $SHORT_PS  # Figures 6, 7
# shellcheck disable=SC2086
topology local-resample maxScoreEvaluations=0 resampleThreshold=1 $SHORT_PS # Figure 8

say "cluster: 2 simulated hosts ($(date -u +%H:%M:%S))"
head -n "$READINGS" "$SIMBAD" >"$RAW/simbad-$READINGS.txt"
started=0
# set before the up: a cluster that came only partly up is taken down too
trap 'if ((started)); then tools/cluster.sh down >"$RAW/cluster-down.log" 2>&1; fi' EXIT
if ! tools/cluster.sh status 2>&1 | grep -q "nimbus running"; then
  tools/ci-services.sh >"$RAW/services.log" 2>&1
  started=1
  # the paper's network: 1 Gbit per host
  tools/cluster.sh up --supervisors 2 --bandwidth 1gbit >"$RAW/cluster-up.log" 2>&1 || { tail -5 "$RAW/cluster-up.log" >&2; exit 1; }
fi
# the cluster's speed-ups are over the serial core run here and now, beside the cluster (its
# daemons idle), not over the local series' serial pass; each round runs the two-thread probe,
# the serial core (with the workers' collector, tools/cluster.sh's worker.childopts, not the
# launcher's serial default) and each p in turn. Every run warms up first (--warm-up), as
# TopologyBenchmark does in local mode: each topology gets fresh worker JVMs, whose JIT would
# otherwise compile on the cores the ScanMatchers need, where the serial core's has a free one
cluster_map() { # NAME MAP-FLAGS...
  local name="$1"
  shift
  ./stormslam map "$RAW/simbad-$READINGS.txt" "$@" --warm-up --config config/paper-simbad.yaml \
    --particles "$PARTICLES" --set maxScoreEvaluations=0 --set linearUpdate=0 --set angularUpdate=0 \
    --no-progress --out "$RAW/$name" >"$RAW/$name.log" 2>&1 || { tail -5 "$RAW/$name.log" >&2; exit 1; }
}
for ((round = 1; round <= ROUNDS; round++)); do
  say "cluster: round $round of $ROUNDS: the probe and the serial core beside it ($(date -u +%H:%M:%S))"
  tools/bench-core.sh --main CpuProbe >"$RAW/cluster-r$round-probe.csv"
  STORMSLAM_JAVA_OPTS="-Xmx1536m -XX:+UseParallelGC" cluster_map "cluster-r$round-serial" --serial --threads 1
  for p in $CLUSTER_PS; do
    say "cluster: round $round: p = $p ($(date -u +%H:%M:%S))"
    cluster_map "cluster-r$round-p$p" --cluster --parallelism "$p" --workers "$((p < 4 ? p : 4))" --step-timeout 60
  done
done
grep -o 'nimbus [0-9.]*.*bridge[^,]*' "$RAW/cluster-up.log" 2>/dev/null >"$RAW/cluster-hosts.txt" || true

say "tables, plots, model and report ($(date -u +%H:%M:%S))"
"$ROOT/.venv/bin/python" "$ROOT/tools/bench_paper.py" "$OUT" --paper "$ROOT/../shared/docs/paper.md"
say "done in $((SECONDS - t0)) s: $OUT/report.md"
