"""TEST FIXTURE — a stand-in for the SLAM cloud, not part of the gateway.

Consumes a session's scan queue and answers each scan with a pose reply carrying the scan's
odometry (and a small timing trace), plus, every `map_every` scans, a map reply and a trajectory
reply of the same step covering every scan received so far with `smoothed(odometry)`, settled
(type 7); with `settle_after` S those are provisional (type 4) and, as the topology's map builder
does, once no scan has come for S seconds it settles the last step: a settled trajectory reply of
it, the same poses. Knobs make
it misbehave the ways a real cloud can: skip scans (`drop`), send garbage replies (`malformed`),
stop answering after a number of scans (`stop_after`), be slow (`delay`; `pause` {seq: seconds}
before answering the first arrival of a scan), send no trajectories
(`trajectories=False`) or send them broken (`trajectory_fault`: "malformed" = a NaN pose,
"foreign" = another session's, "unsent" = covering a scan not sent, each instead of the real
one). With `changes=True` it reads the gateway's map acknowledgements and sends each map after
the first acknowledged one as changes on the newest acknowledged map (one patch of the whole
grid). The session is given, or discovered in ZooKeeper like the topology's spout does. Like the
topology's dispatcher it does not take a scan twice (a gateway's resend): it answers it again. With
`reconnect=True` it survives a broker restart as the topology does: it connects again and declares
its queues again, and publishes with confirms, sending a reply again that did not get through (as
the topology's send bolts do); `lose_once` names sequences whose first arrival it ignores (lost on the way).
`refuse(seq)` returns None or (wire.RefusalReason, detail): such a scan is answered with a scan
refusal in place of a pose reply, is not taken (no step, not in the trajectories) and, sent
again, is refused again; `stray_refusals` {k: s} sends, right after answering scan k, a refusal
of sequence s (one answered already, or not sent). `arrivals` counts every arrival of each
sequence (resends included).
"""

import json
import math
import struct
import threading
import time
from collections import Counter

import numpy as np
import pika
import pika.exceptions

from stormslam_gateway import wire
from stormslam_gateway.session import ZK_ROOT


def smoothed(odometry):
    """The fake cloud's "smoothed" pose of a scan: its odometry moved by (0.5, -0.25, 0.125)."""
    x, y, theta = odometry
    return (x + 0.5, y - 0.25, theta + 0.125)


class FakeCloud(threading.Thread):
    def __init__(self, broker_url, session=None, zk=None, map_every=10, drop=lambda seq: False,
                 malformed_every=0, stop_after=None, delay=0.0, trajectories=True,
                 trajectory_fault=None, changes=False, reconnect=False, lose_once=(),
                 refuse=lambda seq: None, stray_refusals=None, pause=None, settle_after=None):
        super().__init__(daemon=True)
        self.url, self.session, self.zk = broker_url, session, zk
        self.map_every, self.drop, self.malformed_every = map_every, drop, malformed_every
        self.stop_after, self.delay, self.pause = stop_after, delay, dict(pause or {})
        self.trajectories, self.trajectory_fault = trajectories, trajectory_fault
        self.settle_after, self.settled_step, self.last_arrival = settle_after, 0, time.monotonic()
        self.changes, self.acked, self.changes_sent = changes, -1, 0
        self.reconnect, self.lose_once = reconnect, set(lose_once)
        self.refuse, self.stray_refusals = refuse, dict(stray_refusals or {})
        self.refused: set[int] = set()  # sequences refused
        self.arrivals: Counter = Counter()  # sequence -> times it arrived
        self.duplicates = self.reconnects = 0
        self.answers: dict[int, bytes] = {}  # the pose reply of every scan answered
        self.unsent: list[tuple[str, bytes]] = []  # replies not confirmed when the broker went
        self.odometry: dict[int, tuple] = {}  # of every scan received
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
        self.step = 0
        while not self.stopping.is_set():
            try:
                self._serve(scans, replies)
            except (pika.exceptions.AMQPError, OSError):
                if not self.reconnect:
                    raise
                self.reconnects += 1
                time.sleep(0.25)

    def _serve(self, scans: str, replies: str) -> None:
        conn = pika.BlockingConnection(pika.URLParameters(self.url))
        try:
            ch = conn.channel()
            for q in (scans, replies):
                ch.queue_declare(q, durable=False, auto_delete=False)
            if self.reconnect:
                ch.confirm_delivery()
                while self.unsent:
                    ch.basic_publish("", *self.unsent[0])
                    self.unsent.pop(0)
            ch.basic_consume(scans, lambda c, m, p, body: self._answer(c, replies, body), auto_ack=True)
            self.ready.set()
            while not self.stopping.is_set():
                conn.process_data_events(time_limit=0.05)
                self._settle(ch, replies)
        finally:
            if conn.is_open:
                conn.close()

    def _settle(self, ch, replies: str) -> None:
        """The settled trajectory of the last step, once the scans stopped for settle_after s."""
        if (self.settle_after is not None and self.trajectories and self.step > self.settled_step
                and time.monotonic() - self.last_arrival >= self.settle_after):
            self.settled_step = self.step
            self._publish(ch, replies, self._trajectory(self.session, self.step, settled=True))

    def _answer(self, ch, replies: str, body: bytes) -> None:
        frame = wire.decode(body)
        self.last_arrival = time.monotonic()
        self.arrivals[frame.sequence] += 1
        if frame.sequence in self.lose_once:
            self.lose_once.discard(frame.sequence)
            return
        if frame.sequence in self.odometry or frame.sequence in self.refused:
            self.duplicates += 1
            if frame.sequence in self.answers:
                self._publish(ch, replies, self.answers[frame.sequence])
            return
        refusal = self.refuse(frame.sequence)
        if refusal is not None:
            self.refused.add(frame.sequence)
            self.answers[frame.sequence] = wire.encode(wire.ScanRefusal(frame.session, frame.sequence, *refusal))
            self._publish(ch, replies, self.answers[frame.sequence])
            return
        self.received += 1
        self.odometry[frame.sequence] = frame.reading.odometry
        if self.stop_after is not None and self.received > self.stop_after:
            return
        if self.delay or frame.sequence in self.pause:
            time.sleep(self.delay + self.pause.get(frame.sequence, 0.0))
        if self.malformed_every and self.received % self.malformed_every == 0:
            ch.basic_publish("", replies, b"SSLM\x01\x00\x02\x00garbage")
        if self.drop(frame.sequence):
            return
        self.step += 1
        step = self.step
        pose = wire.PoseReply(frame.session, step, frame.sequence, frame.reading.odometry,
                              (0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001),
                              (("compute", 1.0 + frame.sequence % 3), ("io", 0.5)))
        self.answers[frame.sequence] = wire.encode(pose)
        self._publish(ch, replies, self.answers[frame.sequence])
        if frame.sequence in self.stray_refusals:
            self._publish(ch, replies, wire.encode(wire.ScanRefusal(
                frame.session, self.stray_refusals[frame.sequence], wire.RefusalReason.BEAM_COUNT, "stray")))
        if self.map_every and step % self.map_every == 0:
            cells = np.full(4 * 3, -1, dtype=np.int8)
            cells[:step % 12 + 1] = 0
            cells[0] = 100
            ch.basic_publish("", replies, wire.encode(self._map(ch, frame.session, step, cells)))
            if self.trajectories:
                ch.basic_publish("", replies, self._trajectory(frame.session, step,
                                                               settled=self.settle_after is None))

    def _publish(self, ch, queue: str, body: bytes) -> None:
        try:
            ch.basic_publish("", queue, body)
        except (pika.exceptions.AMQPError, OSError):
            self.unsent.append((queue, body))
            raise

    def _map(self, ch, session: str, step: int, cells):
        if self.changes:
            while (got := ch.basic_get(f"stormslam.{session}.acks", auto_ack=True))[0]:
                ack = wire.decode(got[2])
                if not ack.whole_requested:
                    self.acked = max(self.acked, ack.step)
            if self.acked >= 0:
                self.changes_sent += 1
                return wire.MapChanges(session, step, self.acked, 4, 3, 0.05, -0.1, -0.05, 0, 0,
                                       (wire.MapPatch(0, 0, 4, 3, cells),))
        return wire.MapReply(session, step, 4, 3, 0.05, -0.1, -0.05, cells)

    def _trajectory(self, session: str, step: int, settled: bool) -> bytes:
        entries = [(seq, smoothed(odom)) for seq, odom in sorted(self.odometry.items())]
        if self.trajectory_fault == "foreign":
            session = "someone-else"
        elif self.trajectory_fault == "unsent":
            entries.append((entries[-1][0] + 1000, (0.0, 0.0, 0.0)))
        data = wire.encode(wire.TrajectoryReply.of(session, step, entries, settled))
        if self.trajectory_fault == "malformed":
            data = data[:-8] + struct.pack("<d", math.nan)  # the last theta
        return data

    def stop(self):
        self.stopping.set()
        self.join(timeout=10)
