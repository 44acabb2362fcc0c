#!/usr/bin/env bash
# Every test of the project: the Java modules (Maven Surefire), then the Python gateway
# (pytest), then the end-to-end test across the modules (src/test/e2e: the launcher's local
# runner, gateway → topology → outputs), then the cluster check (Nimbus, a Supervisor and
# worker JVMs on this machine, against RabbitMQ and ZooKeeper: tools/cluster-check.sh). Tests that need RabbitMQ or ZooKeeper expect them on 127.0.0.1 (see
# tools/ci-services.sh); outside CI they skip with a reason when those are not running.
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

echo "== End-to-end tests (pytest src/test/e2e) =="
tools/setup-python.sh
.venv/bin/python -m pytest -rs src/test/e2e

echo "== Cluster check (a real multi-process Storm cluster on this machine, tools/cluster-check.sh) =="
tools/cluster-check.sh
