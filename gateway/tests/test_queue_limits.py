"""The broker bounds every stormslam queue (tools/rabbit-policy.sh, which tools/ci-services.sh
applies to the RabbitMQ server): a gateway sending faster than anyone takes does not grow a scan
queue without end — the oldest scans go (drop-head), the newest stay."""

import time

from stormslam_gateway.broker import Broker
from stormslam_gateway.session import reply_queue, scan_queue

SCAN_LIMIT = 2048


def test_a_scan_queue_keeps_the_newest_2048_scans(broker_url):
    session = f"t-limit-{time.time_ns()}"
    broker = Broker(broker_url, scan_queue(session), reply_queue(session))
    try:
        for sequence in range(SCAN_LIMIT + 100):
            broker.publish(str(sequence).encode(), sequence)
        ready = broker.channel.queue_declare(scan_queue(session), passive=True).method.message_count
        assert ready == SCAN_LIMIT
        _, _, oldest = broker.channel.basic_get(scan_queue(session), auto_ack=True)
        assert oldest == b"100"
    finally:
        broker.close()
