#!/usr/bin/env bash
# Creates (or refreshes) the project's Python virtual environment at .venv/ with the gateway
# installed in editable mode. Idempotent: reinstalls only when gateway/requirements.lock or
# gateway/pyproject.toml changed since the last successful install (stamp: .venv/.stormslam-lock).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.stormslam-lock"
lock="$root/gateway/requirements.lock"
want="$(cat "$lock" "$root/gateway/pyproject.toml" | sha256sum | cut -d' ' -f1)"

if [[ -x "$venv/bin/python" && -f "$stamp" && "$(cat "$stamp")" == "$want" ]]; then
  exit 0
fi
if [[ ! -x "$venv/bin/python" ]]; then
  echo "setup-python: creating $venv" >&2
  if ! python3 -m venv "$venv"; then
    echo "setup-python: python3 -m venv failed; on Debian/Ubuntu install python3-venv" >&2
    rm -rf "$venv"
    exit 1
  fi
fi
echo "setup-python: installing gateway/requirements.lock and the gateway package" >&2
"$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$lock"
"$venv/bin/python" -m pip install -q --disable-pip-version-check --no-deps -e "$root/gateway"
echo "$want" > "$stamp"
