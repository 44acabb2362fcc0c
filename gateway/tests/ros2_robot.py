"""TEST FIXTURE — a ROS 2 robot as zenoh-bridge-ros2dds shows it: a Zenoh peer, listening on an
explicit tcp/127.0.0.1 endpoint with scouting off, that publishes the shipped ACES bag's
messages as CDR (rosbags converts the ROS1 serialisation) under the bridge's keys (`scan`,
`odom`, `tf`, `tf_static`), in the bag's order. It can also listen to what the gateway
publishes back (`map`, `tf`)."""

import queue
import socket
import time
from pathlib import Path

import zenoh
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from stormslam_gateway.zenoh_source import session_config, topic_key

BAG = Path(__file__).resolve().parents[2] / "data" / "aces.orig.bag"
ROS2 = get_typestore(Stores.ROS2_HUMBLE)


def free_endpoint() -> str:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return f"tcp/127.0.0.1:{s.getsockname()[1]}"


def bag_messages(scans: int) -> list[tuple[str, str, bytes]]:
    """(topic, ROS 2 type, CDR) of the bag's messages up to its `scans`-th scan, in bag order."""
    out, seen = [], 0
    with AnyReader([BAG]) as reader:
        for conn, _, raw in reader.messages():
            out.append((conn.topic, conn.msgtype, bytes(ROS2.ros1_to_cdr(raw, conn.msgtype))))
            seen += conn.topic == "/scan"
            if seen == scans:
                break
    return out


class Robot:
    def __init__(self, endpoint: str):
        self.endpoint = endpoint
        self.session = zenoh.open(session_config([], [endpoint]))
        self.publishers = {}
        self.heard: queue.Queue = queue.Queue()

    def publisher(self, topic: str):
        if topic not in self.publishers:
            self.publishers[topic] = self.session.declare_publisher(topic_key(topic))
        return self.publishers[topic]

    def wait_for_subscriber(self, topic: str, seconds: float = 10.0) -> None:
        p, end = self.publisher(topic), time.monotonic() + seconds
        while not p.matching_status.matching:
            if time.monotonic() > end:
                raise TimeoutError(f"nobody subscribed to {topic} within {seconds} s")
            time.sleep(0.02)

    def play(self, messages, pause: float = 0.002) -> None:
        for topic, _, cdr in messages:
            self.publisher(topic).put(cdr)
            time.sleep(pause)

    def listen(self, topic: str) -> None:
        self.session.declare_subscriber(topic_key(topic),
                                        lambda s: self.heard.put((str(s.key_expr), s.payload.to_bytes())))

    def close(self) -> None:
        self.session.close()
