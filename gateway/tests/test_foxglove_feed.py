"""`--foxglove`: a replay streamed over the Foxglove WebSocket protocol, received by a client
that speaks the protocol (websockets), subscribes to every channel and decodes the messages with
the protobuf schemas the server advertises."""

import base64
import json
import struct
import threading
import time

import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from websockets.exceptions import ConnectionClosed
from websockets.sync.client import connect

from conftest import ACES_300
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.foxglove_feed import FoxgloveFeed
from stormslam_gateway.replay import ReplayOptions, replay

READINGS = read_carmen(ACES_300)[:40]
SUBPROTOCOL = "foxglove.sdk.v1"  # the SDK's name of the Foxglove WebSocket protocol


class Client(threading.Thread):
    """Subscribes to every advertised channel; keeps the decoded messages per topic."""

    def __init__(self, port: int):
        super().__init__(daemon=True)
        self.port = port
        self.ws = None
        self.server_info: dict | None = None
        self.channels: dict[int, dict] = {}
        self.classes: dict[int, type] = {}
        self.received: dict[str, list] = {}
        self.subscribed = threading.Event()

    def run(self):
        with connect(f"ws://127.0.0.1:{self.port}", subprotocols=[SUBPROTOCOL], open_timeout=5) as ws:
            self.ws = ws
            try:
                for frame in ws:
                    if isinstance(frame, str):
                        self._control(json.loads(frame))
                    else:
                        self._data(frame)
            except ConnectionClosed:  # the server stopped at the end of the test
                pass

    def _control(self, msg: dict):
        if msg["op"] == "serverInfo":
            self.server_info = msg
        elif msg["op"] == "advertise":
            subscriptions = []
            for ch in msg["channels"]:
                self.channels[ch["id"]] = ch
                self.classes[ch["id"]] = decoder(ch)
                subscriptions.append({"id": ch["id"], "channelId": ch["id"]})
            self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subscriptions}))
            self.subscribed.set()

    def _data(self, frame: bytes):
        opcode, subscription, _ = struct.unpack_from("<BIQ", frame)
        if opcode != 1:
            return
        msg = self.classes[subscription]()
        msg.ParseFromString(frame[13:])
        self.received.setdefault(self.channels[subscription]["topic"], []).append(msg)


def decoder(channel: dict) -> type:
    assert channel["encoding"] == "protobuf" and channel["schemaEncoding"] == "protobuf"
    files = descriptor_pb2.FileDescriptorSet.FromString(base64.b64decode(channel["schema"]))
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(channel["schemaName"]))


def test_a_replay_streams_the_standard_schemas_to_a_foxglove_client(broker_url, cloud_factory):
    feed = FoxgloveFeed(port=0)
    client = Client(feed.port)
    client.start()
    try:
        assert client.subscribed.wait(10), "no advertisement"
        topics = {ch["topic"]: ch["schemaName"] for ch in client.channels.values()}
        assert topics == {"/map": "foxglove.Grid", "/pose": "foxglove.PoseInFrame",
                          "/trajectory": "foxglove.PosesInFrame", "/scan": "foxglove.LaserScan",
                          "/tf": "foxglove.FrameTransforms", "/tf_static": "foxglove.FrameTransforms"}
        time.sleep(0.3)  # the subscription reaches the server
        session = f"t-foxglove-{time.time_ns()}"
        cloud_factory(session=session, map_every=10)
        result = replay(READINGS, ReplayOptions(broker_url=broker_url, session=session, window=1,
                                                progress=False, linger=5, watchers=(feed,)))
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and len(client.received.get("/pose", [])) < 40:
            time.sleep(0.1)
    finally:
        feed.close()
        client.join(10)
    got = client.received
    assert len(got["/pose"]) == 40 and got["/pose"][-1].frame_id == "map"
    assert got["/pose"][-1].pose.position.x == pytest.approx(result.poses[39][0])
    scan = got["/scan"][-1]
    assert scan.frame_id == "laser" and len(scan.ranges) == READINGS[39].beam_count
    assert scan.start_angle == pytest.approx(READINGS[39].angle_min)
    tf = got["/tf"][-1].transforms
    assert [(t.parent_frame_id, t.child_frame_id) for t in tf] == [("map", "odom"), ("odom", "base_link")]
    static = got["/tf_static"][0].transforms[0]
    assert (static.parent_frame_id, static.child_frame_id) == ("base_link", "laser")
    grid = got["/map"][-1]
    assert (grid.column_count, grid.row_stride, grid.cell_stride) == (4, 4, 1)
    assert bytes(grid.data) == result.map.cells.tobytes()
    assert grid.fields[0].name == "occupancy"
    assert len(got["/trajectory"][-1].poses) == result.trajectory.sequences.size
