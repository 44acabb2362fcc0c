"""`live --zenoh ENDPOINT`: readings from a running ROS 2 system bridged with
zenoh-bridge-ros2dds (docs/live-input.md). The bridge publishes each ROS topic under the key of
its name without the leading slash (`/scan` → `scan`, with the bridge's namespace in front when
it has one), the payload being the message's CDR serialisation (4-byte encapsulation header
included), which rosbags' serde decodes. Scans are paired with odometry as for bags (the latest
odometry at or before the scan's stamp; from nav_msgs/Odometry or tf odom→base_link) and the
laser's mounting comes from tf_static, as bag.py does.

The Zenoh session runs in peer mode with multicast and gossip scouting off, connects only to the
given endpoints and listens on none, so nothing is announced or reached beyond them.
"""

import json
import logging
import queue
import time
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import zenoh
from rosbags.typesys import Stores, get_typestore

from .bag import LASER_SCAN, ODOMETRY, TF, Scan, laser_mounting
from .errors import GatewayError
from .geometry import ZERO, Pose, ominus, oplus, yaw_of
from .pairing import reading_of
from .reading import LaserReading
from .rosout import grid_msg, tf_msg, transform_msg
from .wire import MapReply

log = logging.getLogger(__name__)
STORE = get_typestore(Stores.ROS2_HUMBLE)
DEFAULT_ENDPOINT = "tcp/127.0.0.1:7447"  # the bridge's default port, on this machine only


def session_config(connect: list[str], listen: list[str] = ()) -> zenoh.Config:
    """A peer that reaches exactly `connect` (and accepts on `listen`): no scouting."""
    config = zenoh.Config()
    config.insert_json5("mode", '"peer"')
    config.insert_json5("connect/endpoints", json.dumps(list(connect)))
    config.insert_json5("listen/endpoints", json.dumps(list(listen)))
    config.insert_json5("scouting/multicast/enabled", "false")
    config.insert_json5("scouting/gossip/enabled", "false")
    return config


def topic_key(topic: str, namespace: str = "") -> str:
    """The bridge's key expression of a ROS topic: its name without the leading slash."""
    name = topic.strip("/")
    return f"{namespace.strip('/')}/{name}" if namespace.strip("/") else name


@dataclass
class LiveOptions:
    endpoint: str = DEFAULT_ENDPOINT
    scan_topic: str = "/scan"
    odom_topic: str | None = "/odom"  # None: odometry from tf odom→base_link
    namespace: str = ""
    odom_frame: str = "odom"
    base_frame: str = "base_link"
    idle: float = 10.0  # stop when no scan came for this long (s)
    duration: float | None = None  # stop after this long (s)


class ZenohSource:
    """Subscribes to the scan, odometry and tf keys; `readings()` yields paired readings as they
    come (and None every `tick` seconds without one, so the caller can do other work). The Zenoh
    threads only queue raw samples; decoding and pairing happen on the caller's thread. A sample
    that does not decode is counted and logged, never fatal."""

    def __init__(self, options: LiveOptions):
        self.opt = options
        self.inbox: queue.Queue = queue.Queue(maxsize=10000)
        self.odometry: list[tuple[float, Pose]] = []
        self.tf_tree: dict = {}
        self.mounting: tuple[Pose, bool] | None = None
        self.undecodable = self.without_odometry = self.overflow = 0
        try:
            self.session = zenoh.open(session_config([options.endpoint]))
        except Exception as e:
            raise GatewayError(f"--zenoh {options.endpoint}: cannot open a Zenoh session: {e}") from None
        keys = {topic_key(options.scan_topic, options.namespace): LASER_SCAN,
                topic_key("/tf_static", options.namespace): TF}
        if options.odom_topic is None:
            keys[topic_key("/tf", options.namespace)] = TF
        else:
            keys[topic_key(options.odom_topic, options.namespace)] = ODOMETRY
        self.keys = keys
        self.subscribers = [self.session.declare_subscriber(k, self._hand_over) for k in keys]

    def _hand_over(self, sample) -> None:
        try:
            self.inbox.put_nowait((str(sample.key_expr), sample.payload.to_bytes()))
        except queue.Full:
            self.overflow += 1  # the caller is far behind: real time drops, as the cloud would

    def readings(self, tick: float = 0.05) -> Iterator[LaserReading | None]:
        start = last_scan = time.monotonic()
        while True:
            now = time.monotonic()
            if self.opt.duration is not None and now - start >= self.opt.duration:
                return
            if now - last_scan >= self.opt.idle:
                return
            try:
                key, raw = self.inbox.get(timeout=tick)
            except queue.Empty:
                yield None
                continue
            reading = self._take(key, raw)
            if reading is not None:
                last_scan = time.monotonic()
            yield reading

    def _take(self, key: str, raw: bytes) -> LaserReading | None:
        msgtype = self.keys.get(key)
        try:
            msg = STORE.deserialize_cdr(raw, msgtype)
        except Exception as e:  # rosbags raises several types for bad CDR
            self.undecodable += 1
            log.warning("%s: undecodable %s sample (%d bytes): %s", key, msgtype, len(raw), e)
            return None
        if msgtype == ODOMETRY:
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            self._odometry(_stamp(msg.header), (p.x, p.y, yaw_of(q.x, q.y, q.z, q.w)))
        elif msgtype == TF:
            self._transforms(msg, key.endswith("tf_static"))
        else:
            return self._scan(msg)
        return None

    def _odometry(self, stamp: float, pose: Pose) -> None:
        self.odometry.append((stamp, pose))
        if len(self.odometry) > 1 and stamp < self.odometry[-2][0]:
            self.odometry.sort(key=lambda e: e[0])
        del self.odometry[:-1000]  # scans pair with recent odometry only

    def _transforms(self, msg, static: bool) -> None:
        for t in msg.transforms:
            parent, child = t.header.frame_id.lstrip("/"), t.child_frame_id.lstrip("/")
            if not static and (parent, child) == (self.opt.odom_frame, self.opt.base_frame):
                r, q = t.transform.translation, t.transform.rotation
                self._odometry(_stamp(t.header), (r.x, r.y, yaw_of(q.x, q.y, q.z, q.w)))
            elif static or child not in self.tf_tree:
                self.tf_tree[child] = (parent, t.transform)

    def _scan(self, msg) -> LaserReading | None:
        stamp = _stamp(msg.header)
        if self.mounting is None:
            mounting, flip, note = laser_mounting(self.tf_tree, self.opt.base_frame, msg.header.frame_id.lstrip("/"))
            if note:
                log.warning("%s", note)
            self.mounting = (mounting, flip)
        mounting, flip = self.mounting
        stamps = [s for s, _ in self.odometry]
        i = int(np.searchsorted(stamps, stamp, side="right")) - 1
        if i < 0:
            self.without_odometry += 1
            return None
        sign = -1.0 if flip else 1.0
        scan = Scan(stamp, sign * msg.angle_min, sign * msg.angle_increment, msg.range_min, msg.range_max,
                    np.asarray(msg.ranges, dtype=np.float32))
        try:
            return reading_of(scan, tuple(float(v) for v in self.odometry[i][1]), mounting)
        except GatewayError as e:
            self.undecodable += 1
            log.warning("%s", e)
            return None

    def close(self) -> None:
        for s in self.subscribers:
            s.undeclare()
        self.session.close()


class ZenohFeed:
    """`live --publish`: the results back to the robot over the same session, as the bridge
    expects ROS messages: `map` (nav_msgs/OccupancyGrid, at most one a second) and `tf`
    (map→odom, for every answered reading). Fed like the live page (the same calls)."""

    MAP_PERIOD_S = 1.0

    def __init__(self, source: ZenohSource):
        ns = source.opt.namespace
        self.map_key, self.tf_key = topic_key("/map", ns), topic_key("/tf", ns)
        self.session = source.session
        self.map_publisher = self.session.declare_publisher(self.map_key)
        self.tf_publisher = self.session.declare_publisher(self.tf_key)
        self.stamp, self.pending_map, self.map_sent_at = 0.0, None, -float("inf")

    def pose(self, sequence, step, pose, covariance, trace, reading: LaserReading, counts) -> None:
        self.stamp = reading.stamp
        map_to_odom = oplus(pose, ominus(ZERO, reading.odometry))  # (map→odom) ⊕ odometry = pose
        tf = tf_msg(transform_msg(reading.stamp, "map", "odom", map_to_odom))
        self.tf_publisher.put(bytes(STORE.serialize_cdr(tf, TF)))
        self.flush()

    def map(self, m: MapReply) -> None:
        self.pending_map = m
        self.flush()

    def trajectory(self, poses) -> None:
        pass  # ROS has no standard message for it; the page and Foxglove show it

    def flush(self, force: bool = False) -> None:
        now = time.monotonic()
        if self.pending_map is not None and (force or now - self.map_sent_at >= self.MAP_PERIOD_S):
            msg = grid_msg(self.stamp, self.pending_map)
            self.map_publisher.put(bytes(STORE.serialize_cdr(msg, "nav_msgs/msg/OccupancyGrid")))
            self.pending_map, self.map_sent_at = None, now

    def close(self) -> None:
        self.map_publisher.undeclare()
        self.tf_publisher.undeclare()


def _stamp(header) -> float:
    return header.stamp.sec + header.stamp.nanosec * 1e-9
