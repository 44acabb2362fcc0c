"""Replay against a real RabbitMQ (and ZooKeeper), answered by the FakeCloud test fixture."""

import csv
import subprocess
import sys
import time

import pytest

from conftest import ACES_300
from fake_cloud import FakeCloud
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.geometry import ominus, oplus
from stormslam_gateway.replay import ReplayOptions, replay, trajectory, write_outputs

READINGS = read_carmen(ACES_300)[:60]


@pytest.fixture
def cloud_factory(broker_url):
    clouds = []

    def make(**kw):
        c = FakeCloud(broker_url, **kw)
        c.start()
        assert c.ready.wait(10), "fake cloud did not start"
        clouds.append(c)
        return c

    yield make
    for c in clouds:
        c.stop()


def options(broker_url, session, **kw):
    fields = dict(progress=False, timeout=5.0, linger=0.3)
    fields.update(kw)
    return ReplayOptions(broker_url=broker_url, session=session, **fields)


def test_lossless_replay_with_zookeeper_discovery(broker_url, zk_connect, cloud_factory, tmp_path):
    session = f"t-lossless-{time.time_ns()}"
    cloud = cloud_factory(zk=zk_connect, session=session, malformed_every=7)
    result = replay(READINGS, options(broker_url, session, zk=zk_connect, rate="lossless", window=1))
    assert cloud.discovered["scan_queue"] == f"stormslam.{session}.scans"
    assert cloud.discovered["broker_url"] == "amqp://127.0.0.1:5672/%2F"  # no credentials
    assert cloud.discovered["wire_version"] == 1
    assert (result.sent, result.answered, result.dropped(final=True)) == (60, 60, 0)
    assert result.malformed == 60 // 7
    assert result.map is not None and result.map.step == 60
    write_outputs(tmp_path, READINGS, result)
    tum = (tmp_path / "trajectory.tum").read_text().splitlines()
    assert len(tum) == 60 and all(len(line.split(" ")) == 8 for line in tum)
    first = [float(v) for v in tum[0].split()]
    assert first[:3] == pytest.approx([READINGS[0].stamp, *READINGS[0].odometry[:2]])
    rows = list(csv.DictReader(open(tmp_path / "timings.csv")))
    assert len(rows) == 60 and set(rows[0]) == {"reading", "stamp", "latency_ms", "compute", "io"}
    assert all(float(r["latency_ms"]) > 0 for r in rows)
    assert (tmp_path / "map.pgm").read_bytes().startswith(b"P5\n4 3\n255\n")
    assert "mode: trinary" in (tmp_path / "map.yaml").read_text()
    assert (tmp_path / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_max_rate_with_a_cloud_that_drops(broker_url, cloud_factory):
    session = f"t-max-{time.time_ns()}"
    cloud_factory(session=session, drop=lambda seq: seq % 5 == 2)
    result = replay(READINGS, options(broker_url, session, rate="max"))
    assert result.sent == 60 and result.answered == 48 and result.dropped(final=True) == 12
    poses = trajectory(READINGS, result.poses)
    assert len(poses) == 60
    # an unanswered reading: last answered pose ⊕ odometry motion since
    want = oplus(result.poses[1], ominus(READINGS[2].odometry, READINGS[1].odometry))
    assert poses[2] == pytest.approx(want)


def test_realtime_keeps_the_recording_pace(broker_url, cloud_factory):
    session = f"t-rt-{time.time_ns()}"
    cloud_factory(session=session)
    readings = READINGS[:12]
    span = readings[-1].stamp - readings[0].stamp
    start = time.monotonic()
    result = replay(readings, options(broker_url, session, rate="realtime"))
    assert time.monotonic() - start >= span
    assert result.answered == 12


def test_cloud_that_stops_answering_fails_clearly(broker_url, cloud_factory):
    session = f"t-stop-{time.time_ns()}"
    cloud_factory(session=session, stop_after=5)
    start = time.monotonic()
    with pytest.raises(GatewayError, match="the cloud stopped answering: no reply for 2 s"):
        replay(READINGS, options(broker_url, session, rate="lossless", timeout=2.0))
    assert time.monotonic() - start < 10


def test_unreachable_broker():
    with pytest.raises(GatewayError, match="cannot reach the broker at amqp://127.0.0.1:1/"):
        replay(READINGS, ReplayOptions("amqp://guest:guest@127.0.0.1:1/%2F", "s", progress=False,
                                       connect_timeout=2))


def test_unreachable_zookeeper(broker_url):
    start = time.monotonic()
    with pytest.raises(GatewayError, match="cannot reach ZooKeeper at 127.0.0.1:1"):
        replay(READINGS, ReplayOptions(broker_url, f"t-zk-{time.time_ns()}", zk="127.0.0.1:1",
                                       progress=False, connect_timeout=2))
    assert time.monotonic() - start < 10


def test_cli_replay_end_to_end(broker_url, cloud_factory, tmp_path):
    session = f"t-cli-{time.time_ns()}"
    cloud_factory(session=session, map_every=5)
    clf = tmp_path / "in.clf"
    clf.write_text("".join(line for k, line in enumerate(open(ACES_300)) if k < 80))
    proc = subprocess.run([sys.executable, "-m", "stormslam_gateway", "replay", str(clf), "--broker", broker_url,
                           "--session", session, "--out", str(tmp_path / "out"), "--timeout", "5",
                           "--linger", "0.3"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "dropped 0" in proc.stderr and "guest" not in proc.stderr
    n = len(read_carmen(clf))
    assert len((tmp_path / "out" / "trajectory.tum").read_text().splitlines()) == n


def test_output_ros_bag(broker_url, cloud_factory, tmp_path):
    from rosbags.highlevel import AnyReader
    session = f"t-bag-{time.time_ns()}"
    cloud_factory(session=session, map_every=5)
    readings = READINGS[:20]
    result = replay(readings, options(broker_url, session, rate="max"))
    bag = tmp_path / "out_bag"
    write_outputs(tmp_path / "out", readings, result, bag)
    with AnyReader([bag]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts == {"/scan": 20, "/pose": 20, "/tf": 20, "/tf_static": 1, "/map": 1}
        for conn, _, raw in reader.messages([c for c in reader.connections if c.topic in ("/map", "/tf")]):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == "/map":
                assert (msg.info.width, msg.info.height) == (4, 3) and msg.data.tolist() == result.map.cells.tolist()
            else:
                # the fake cloud answers with the odometry pose: map→odom is the identity
                map_odom = msg.transforms[0].transform
                assert (map_odom.translation.x, map_odom.translation.y) == pytest.approx((0.0, 0.0), abs=1e-9)
