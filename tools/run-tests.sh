#!/usr/bin/env bash
# Every test of the project: the Java modules (Maven Surefire), then the Python gateway
# (pytest), then the end-to-end test across the modules (src/test/e2e: the launcher's local
# runner, gateway → topology → outputs), then docker-compose.yml (tools/check-compose.sh) and the
# cluster check (Nimbus, two Supervisors in their own network namespaces and worker JVMs on this
# machine, against RabbitMQ and ZooKeeper: tools/cluster-check.sh), and last a fault drill on that
# cluster (a worker JVM SIGKILLed mid-run: tools/faults.sh worker-kill). Tests that need RabbitMQ,
# ZooKeeper or Redis expect them on 127.0.0.1 (see tools/ci-services.sh); outside CI they skip
# with a reason when those are not running.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

echo "== Java tests (mvn install: the launcher's end-to-end run uses the installed jars) =="
mvn -B -ntp install "$@"

if [[ -d gateway ]]; then
  echo "== Python gateway tests (pytest) =="
  tools/setup-python.sh
  (cd gateway && ../.venv/bin/python -m pytest -rs)
fi

echo "== The benchmark report's scaling model (pytest tools/test_scaling_model.py) =="
.venv/bin/python -m pytest -rs tools/test_scaling_model.py

echo "== End-to-end tests (pytest src/test/e2e) =="
tools/setup-python.sh
.venv/bin/python -m pytest -rs src/test/e2e

echo "== docker-compose.yml (validated without an engine, checked against the scripts: tools/check-compose.sh) =="
tools/check-compose.sh

echo "== Cluster check (a real multi-process Storm cluster on this machine, 2 supervisors in network namespaces: tools/cluster-check.sh) =="
tools/cluster-check.sh

echo "== Fault drill: the dispatcher's worker JVM SIGKILLed on the cluster, the full ACES log; outputs equal to --serial (tools/faults.sh worker-kill) =="
tools/faults.sh worker-kill --which dispatcher --at 20 --out out/faults/ci-worker-kill
