#!/usr/bin/env bash
# Installs (Debian packages, only if missing) the headless browser that the live page's test
# drives: chromium and chromium-driver (Selenium, from gateway/requirements.lock, talks to it).
# Idempotent; every wait is bounded.
set -euo pipefail
missing=()
command -v chromium >/dev/null || missing+=(chromium)
command -v chromedriver >/dev/null || missing+=(chromium-driver)
if ((${#missing[@]})); then
  echo "ci-browser: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  timeout 300 apt-get update -qq
  timeout 900 apt-get install -y -qq "${missing[@]}" >/dev/null
fi
echo "ci-browser: $(chromium --version 2>/dev/null | head -1), $(chromedriver --version | head -1)" >&2
