#!/usr/bin/env bash
# Bounds every stormslam queue on a RabbitMQ node (policies: the broker applies them to queues as
# they are declared, whoever declares them, so the gateway's and the topology's declarations stay
# plain AMQP 0-9-1 — the embedded Qpid broker refuses RabbitMQ's x-max-length arguments):
#   stormslam.<session>.scans   at most 2048 scans and 64 MiB (about 50 s of a 40 Hz laser)
#   every other stormslam.*     (replies with maps, map acknowledgements, task queues) 256 MiB
# Overflow drops the oldest messages (drop-head): a gateway that sends faster than the cloud
# takes loses its oldest scans (counted as unanswered; in lossless mode the window of 8 never
# comes near the limit), and a reply queue no one consumes stops growing.
#   tools/rabbit-policy.sh [NODE]     (default rabbit@localhost; run where rabbitmqctl reaches it)
set -euo pipefail
NODE="${1:-rabbit@localhost}"
ctl() { timeout 30 rabbitmqctl -q -n "$NODE" "$@"; }
ctl set_policy --apply-to queues --priority 1 stormslam-scans '^stormslam\..+\.scans$' \
  '{"max-length":2048,"max-length-bytes":67108864,"overflow":"drop-head"}' >/dev/null
ctl set_policy --apply-to queues --priority 0 stormslam-queues '^stormslam\.' \
  '{"max-length-bytes":268435456,"overflow":"drop-head"}' >/dev/null
