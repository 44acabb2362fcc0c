"""TEST FIXTURE — a stand-in for the SLAM cloud, not part of the gateway.

Consumes a session's scan queue and answers each scan with a pose reply carrying the scan's
odometry (and a small timing trace), plus a map reply every `map_every` scans. Knobs make it
misbehave the ways a real cloud can: skip scans (`drop`), send garbage replies (`malformed`),
stop answering after a number of scans (`stop_after`), or be slow (`delay`). The session is
given, or discovered in ZooKeeper like the topology's spout does.
"""

import json
import threading
import time

import numpy as np
import pika

from stormslam_gateway import wire
from stormslam_gateway.session import ZK_ROOT


class FakeCloud(threading.Thread):
    def __init__(self, broker_url, session=None, zk=None, map_every=10, drop=lambda seq: False,
                 malformed_every=0, stop_after=None, delay=0.0):
        super().__init__(daemon=True)
        self.url, self.session, self.zk = broker_url, session, zk
        self.map_every, self.drop, self.malformed_every = map_every, drop, malformed_every
        self.stop_after, self.delay = stop_after, delay
        self.discovered: dict | None = None
        self.received = 0
        self.stopping = threading.Event()
        self.ready = threading.Event()
        self.error: BaseException | None = None

    def run(self):
        try:
            self._run()
        except BaseException as e:  # reported to the test through .error
            self.error = e
            self.ready.set()

    def _discover(self) -> dict:
        from kazoo.client import KazooClient
        zk = KazooClient(hosts=self.zk)
        zk.start(timeout=5)
        try:
            while not self.stopping.is_set():
                if zk.exists(ZK_ROOT):
                    for child in zk.get_children(ZK_ROOT):
                        if self.session is None or child == self.session:
                            return json.loads(zk.get(f"{ZK_ROOT}/{child}")[0])
                time.sleep(0.05)
        finally:
            zk.stop()
            zk.close()
        raise RuntimeError("stopped before a gateway registered")

    def _run(self):
        if self.zk:
            self.ready.set()
            self.discovered = self._discover()
            self.session = self.discovered["session"]
            scans, replies = self.discovered["scan_queue"], self.discovered["reply_queue"]
        else:
            scans, replies = f"stormslam.{self.session}.scans", f"stormslam.{self.session}.replies"
        conn = pika.BlockingConnection(pika.URLParameters(self.url))
        ch = conn.channel()
        for q in (scans, replies):
            ch.queue_declare(q, durable=False, auto_delete=False)
        self.step = 0
        ch.basic_consume(scans, lambda c, m, p, body: self._answer(c, replies, body), auto_ack=True)
        self.ready.set()
        try:
            while not self.stopping.is_set():
                conn.process_data_events(time_limit=0.05)
        finally:
            conn.close()

    def _answer(self, ch, replies: str, body: bytes) -> None:
        frame = wire.decode(body)
        self.received += 1
        if self.stop_after is not None and self.received > self.stop_after:
            return
        if self.delay:
            time.sleep(self.delay)
        if self.malformed_every and self.received % self.malformed_every == 0:
            ch.basic_publish("", replies, b"SSLM\x01\x00\x02\x00garbage")
        if self.drop(frame.sequence):
            return
        self.step += 1
        step = self.step
        pose = wire.PoseReply(frame.session, step, frame.sequence, frame.reading.odometry,
                              (0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001),
                              (("compute", 1.0 + frame.sequence % 3), ("io", 0.5)))
        ch.basic_publish("", replies, wire.encode(pose))
        if self.map_every and step % self.map_every == 0:
            cells = np.full(4 * 3, -1, dtype=np.int8)
            cells[:step % 12 + 1] = 0
            cells[0] = 100
            ch.basic_publish("", replies, wire.encode(
                wire.MapReply(frame.session, step, 4, 3, 0.05, -0.1, -0.05, cells)))

    def stop(self):
        self.stopping.set()
        self.join(timeout=10)
