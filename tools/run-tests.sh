#!/usr/bin/env bash
# Every test of the project: the Java modules (Maven Surefire), then the Python gateway
# (pytest). Tests that need RabbitMQ or ZooKeeper expect them on 127.0.0.1 (see
# tools/ci-services.sh); outside CI they skip with a reason when those are not running.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

echo "== Java tests (mvn test) =="
mvn -B -ntp test "$@"

if [[ -d gateway ]]; then
  echo "== Python gateway tests (pytest) =="
  tools/setup-python.sh
  (cd gateway && ../.venv/bin/python -m pytest -rs)
fi
