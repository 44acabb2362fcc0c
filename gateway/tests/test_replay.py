"""Replay against a real RabbitMQ (and ZooKeeper), answered by the FakeCloud test fixture."""

import csv
import json
import logging
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import ACES_300
from fake_cloud import FakeCloud, smoothed
from stormslam_gateway import wire
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.geometry import ominus, oplus
from stormslam_gateway.outputs import write_tum
from stormslam_gateway.replay import (ReplayOptions, replay, smoothed_trajectory, trajectory,
                                      write_outputs)

READINGS = read_carmen(ACES_300)[:60]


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
    assert cloud.discovered["wire_version"] == 2
    assert (result.sent, result.answered, result.dropped(final=True)) == (60, 60, 0)
    assert result.malformed == 60 // 7
    assert result.map is not None and result.map.step == 60
    assert result.trajectory is not None and result.trajectory.step == 60
    write_outputs(tmp_path, READINGS, result)
    tum = (tmp_path / "trajectory.tum").read_text().splitlines()
    assert len(tum) == 60 and all(len(line.split(" ")) == 8 for line in tum)
    first = [float(v) for v in (tmp_path / "trajectory_online.tum").read_text().split("\n")[0].split()]
    assert first[:3] == pytest.approx([READINGS[0].stamp, *READINGS[0].odometry[:2]])
    rows = list(csv.DictReader(open(tmp_path / "timings.csv")))
    assert len(rows) == 60 and set(rows[0]) == {"reading", "stamp", "latency_ms", "map_bytes",
                                                "compute", "io"}
    assert all(float(r["latency_ms"]) > 0 for r in rows)
    whole_map = len(wire.encode(result.map))  # every map of the fake cloud has that size
    assert sum(int(r["map_bytes"]) for r in rows if r["map_bytes"]) == 6 * whole_map
    assert (tmp_path / "map.pgm").read_bytes().startswith(b"P5\n4 3\n255\n")
    assert "mode: trinary" in (tmp_path / "map.yaml").read_text()
    assert (tmp_path / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_maps_sent_as_changes_are_assembled_and_acknowledged(broker_url, cloud_factory, tmp_path):
    session = f"t-changes-{time.time_ns()}"
    cloud = cloud_factory(session=session, changes=True)
    result = replay(READINGS, options(broker_url, session, rate="lossless", window=1))
    assert cloud.changes_sent >= 4 and cloud.acked >= 40  # maps every 10 scans, acknowledged
    assert result.map.step == 60 and result.map_gaps == 0
    cells = np.full(12, -1, dtype=np.int8)
    cells[:60 % 12 + 1] = 0
    cells[0] = 100
    assert result.map.cells.tolist() == cells.tolist()
    write_outputs(tmp_path, READINGS, result)
    assert (tmp_path / "map.pgm").read_bytes().startswith(b"P5\n4 3\n255\n")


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


def test_max_rate_sends_the_second_scan_once_the_first_is_answered(broker_url, cloud_factory):
    # a cloud still starting (here: 2 s on its first scan) would only find the rest waiting in
    # the broker, to drop all but the newest; they are sent after the first answer instead
    session = f"t-max-start-{time.time_ns()}"
    cloud_factory(session=session, pause={0: 2.0})
    result = replay(READINGS[:20], options(broker_url, session, rate="max"))
    latency = {t["sequence"]: t["latency_ms"] for t in result.timings}
    assert result.answered == 20 and latency[0] >= 2000
    assert latency[1] < latency[0] / 2  # sent after the 2 s pause, not before it


def test_realtime_keeps_the_recording_pace(broker_url, cloud_factory):
    session = f"t-rt-{time.time_ns()}"
    cloud_factory(session=session)
    readings = READINGS[:12]
    span = readings[-1].stamp - readings[1].stamp  # from the first answer on
    start = time.monotonic()
    result = replay(readings, options(broker_url, session, rate="realtime"))
    assert time.monotonic() - start >= span
    assert result.answered == 12


def test_realtime_at_a_speed_keeps_that_multiple_of_the_pace(broker_url, cloud_factory):
    session = f"t-rt4-{time.time_ns()}"
    cloud_factory(session=session)
    readings = READINGS[:40]
    # the clock starts when the first scan is answered, with the second scan
    span = readings[-1].stamp - readings[1].stamp
    start = time.monotonic()
    result = replay(readings, options(broker_url, session, rate="realtime", speed=4.0))
    took = time.monotonic() - start
    # not before the pace allows (the upper side depends on the machine: not asserted)
    assert took >= span / 4
    assert result.answered == 40


def test_a_speed_that_is_not_positive_is_refused(broker_url):
    for speed in (0.0, -2.0, float("nan"), float("inf")):
        with pytest.raises(GatewayError, match="--speed"):
            replay(READINGS[:2], options(broker_url, "t-speed", rate="realtime", speed=speed))


def test_cloud_that_stops_answering_ends_the_run_with_what_was_answered(broker_url, cloud_factory):
    session = f"t-stop-{time.time_ns()}"
    cloud_factory(session=session, stop_after=5)
    start = time.monotonic()
    result = replay(READINGS, options(broker_url, session, rate="lossless", timeout=2.0))
    assert time.monotonic() - start < 10
    assert result.partial.startswith("the cloud stopped answering: no reply for 2 s")
    assert result.answered == 5 and result.last_answered == 4


def test_a_cloud_that_answers_nothing_is_an_error(broker_url, cloud_factory):
    session = f"t-none-{time.time_ns()}"
    cloud_factory(session=session, stop_after=0)
    with pytest.raises(GatewayError, match="the cloud stopped answering: no reply for 2 s"):
        replay(READINGS, options(broker_url, session, rate="lossless", timeout=2.0))


def test_a_run_that_ends_early_writes_what_was_answered_and_says_so(broker_url, cloud_factory,
                                                                     tmp_path):
    session = f"t-partial-{time.time_ns()}"
    cloud_factory(session=session, stop_after=7, map_every=3)
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "stormslam_gateway", "replay", str(ACES_300),
                           "--broker", broker_url, "--session", session, "--out", str(out),
                           "--timeout", "2", "--linger", "0.3", "--no-progress"],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1, proc.stderr
    assert "partial run (the cloud stopped answering" in proc.stderr
    run = json.loads((out / "run.json").read_text())
    assert run["partial"] and run["answered"] == 7 and run["session"] == session
    assert "guest" not in (out / "run.json").read_text()
    assert len((out / "trajectory.tum").read_text().splitlines()) == 7


def test_unreachable_broker():
    # tried again for --timeout seconds (a broker restarting), then one clear error
    t0 = time.monotonic()
    with pytest.raises(GatewayError, match="cannot reach the broker at amqp://127.0.0.1:1/.*; not reachable"
                                           " within --timeout 2 s"):
        replay(READINGS, ReplayOptions("amqp://guest:guest@127.0.0.1:1/%2F", "s", progress=False,
                                       connect_timeout=2, timeout=2))
    assert time.monotonic() - t0 >= 2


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
    # nothing refused: run.json says so, and the console names no refusal
    run = json.loads((tmp_path / "out" / "run.json").read_text())
    assert run["refused"] == {} and run["partial"] is False
    assert "cloud refused" not in proc.stderr and f"answered {n}, refused 0, dropped 0" in proc.stderr


def test_cli_replay_overloaded_says_what_was_dropped_and_processed(broker_url, cloud_factory, tmp_path):
    session = f"t-cli-max-{time.time_ns()}"
    cloud_factory(session=session, drop=lambda seq: seq % 5 == 2, map_every=5)
    clf = tmp_path / "in.clf"
    clf.write_text("".join(line for k, line in enumerate(open(ACES_300)) if k < 80))
    proc = subprocess.run([sys.executable, "-m", "stormslam_gateway", "replay", str(clf), "--broker", broker_url,
                           "--session", session, "--out", str(tmp_path / "out"), "--timeout", "3",
                           "--linger", "0.3", "--rate", "max"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    run = json.loads((tmp_path / "out" / "run.json").read_text())
    assert run["dropped"] > 0
    assert (f"stormslam: warning: overloaded: {run['dropped']} scans dropped unanswered" in proc.stderr
            and f"the filter processed {run['steps']} readings" in proc.stderr), proc.stderr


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
        map_odom = []
        for conn, _, raw in reader.messages([c for c in reader.connections if c.topic in ("/map", "/tf")]):
            msg = reader.deserialize(raw, conn.msgtype)
            if conn.topic == "/map":
                assert (msg.info.width, msg.info.height) == (4, 3) and msg.data.tolist() == result.map.cells.tolist()
            else:
                t = msg.transforms[0].transform.translation
                map_odom += [t.x, t.y]
    # the bag follows trajectory.tum: the fake cloud's smoothed pose, odometry ⊕ (0.5, -0.25, 0.125),
    # so map→odom = smoothed ⊕ odometry⁻¹
    want = [v for r in readings for v in oplus(smoothed(r.odometry), ominus((0.0, 0.0, 0.0), r.odometry))[:2]]
    assert map_odom == pytest.approx(want, abs=1e-9)


def tum_lines(tmp_path, readings, poses) -> list[str]:
    path = tmp_path / "expected.tum"
    write_tum(path, [r.stamp for r in readings], poses)
    return path.read_text().splitlines()


def test_trajectory_tum_is_the_trajectory_reply_covering_all(broker_url, cloud_factory, tmp_path):
    session = f"t-traj-all-{time.time_ns()}"
    cloud_factory(session=session, map_every=10)
    readings = READINGS[:30]
    result = replay(readings, options(broker_url, session, linger=10.0))
    assert result.trajectory.step == 30 and result.trajectory.sequences.tolist() == list(range(30))
    written = write_outputs(tmp_path / "out", readings, result)
    assert "trajectory_online.tum" in written
    out = tmp_path / "out"
    assert (out / "trajectory.tum").read_text().splitlines() == \
        tum_lines(tmp_path, readings, [smoothed(r.odometry) for r in readings])
    assert (out / "trajectory_online.tum").read_text().splitlines() == \
        tum_lines(tmp_path, readings, [r.odometry for r in readings])


def test_trajectory_reply_covering_a_prefix(broker_url, cloud_factory, tmp_path, caplog):
    session = f"t-traj-prefix-{time.time_ns()}"
    cloud_factory(session=session, map_every=10)
    readings = READINGS[:25]
    with caplog.at_level(logging.WARNING, logger="stormslam_gateway"):
        result = replay(readings, options(broker_url, session, linger=0.5))
    assert result.trajectory.step == 20 and result.trajectory.sequences.tolist() == list(range(20))
    write_outputs(tmp_path / "out", readings, result)
    want = [smoothed(r.odometry) for r in readings[:20]] + [r.odometry for r in readings[20:]]
    assert (tmp_path / "out" / "trajectory.tum").read_text().splitlines() == tum_lines(tmp_path, readings, want)
    # after the last pose (step 25) neither the map nor the trajectory of step 25 came
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert warnings == ["no map and no trajectory reply of step >= 25 (the last pose's) within --linger 0.5 s; "
                        "writing what arrived"]


def test_linger_returns_as_soon_as_map_and_trajectory_arrived(broker_url, cloud_factory, caplog):
    session = f"t-linger-{time.time_ns()}"
    cloud_factory(session=session, map_every=10)
    start = time.monotonic()
    with caplog.at_level(logging.WARNING, logger="stormslam_gateway"):
        result = replay(READINGS[:20], options(broker_url, session, linger=30.0))
    assert time.monotonic() - start < 5
    assert (result.map.step, result.trajectory.step, result.last_step) == (20, 20, 20)
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]


def test_the_replay_writes_the_trajectory_the_cloud_settled_when_its_steps_stopped(
        broker_url, cloud_factory, tmp_path, caplog):
    # provisional trajectories with the maps, and a settled one of the last step 0.5 s after the
    # last scan: the replay lingers for it and keeps it, though a provisional one of that step
    # came first
    session = f"t-settled-{time.time_ns()}"
    cloud_factory(session=session, map_every=10, settle_after=0.5)
    with caplog.at_level(logging.WARNING, logger="stormslam_gateway"):
        result = replay(READINGS[:20], options(broker_url, session, linger=10.0))
    assert (result.trajectory.step, result.trajectory.settled) == (20, True)
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]


def test_a_provisional_trajectory_is_written_with_a_warning_when_none_settled(
        broker_url, cloud_factory, caplog):
    session = f"t-unsettled-{time.time_ns()}"
    cloud_factory(session=session, map_every=10, settle_after=60.0)
    with caplog.at_level(logging.WARNING, logger="stormslam_gateway"):
        result = replay(READINGS[:20], options(broker_url, session, linger=1.0))
    assert (result.trajectory.step, result.trajectory.settled) == (20, False)
    assert [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING] == [
        "no settled trajectory reply of step >= 20 (the last pose's) within --linger 1 s; writing what arrived"]


def test_linger_warns_about_a_missing_trajectory(broker_url, cloud_factory, tmp_path, caplog):
    session = f"t-no-traj-{time.time_ns()}"
    cloud_factory(session=session, map_every=10, trajectories=False)
    readings = READINGS[:20]
    start = time.monotonic()
    with caplog.at_level(logging.WARNING, logger="stormslam_gateway"):
        result = replay(readings, options(broker_url, session, linger=1.0))
    assert time.monotonic() - start >= 1.0
    assert result.map.step == 20 and result.trajectory is None
    assert [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING] == [
        "no trajectory reply of step >= 20 (the last pose's) within --linger 1 s; writing what arrived"]
    write_outputs(tmp_path / "out", readings, result)
    out = tmp_path / "out"
    assert (out / "trajectory.tum").read_text() == (out / "trajectory_online.tum").read_text()


@pytest.mark.parametrize("fault,counter", [("malformed", "malformed"), ("foreign", "ignored"),
                                           ("unsent", "ignored")])
def test_bad_trajectory_replies_are_counted(broker_url, cloud_factory, fault, counter):
    session = f"t-bad-traj-{fault}-{time.time_ns()}"
    cloud_factory(session=session, map_every=5, trajectory_fault=fault)
    result = replay(READINGS[:20], options(broker_url, session, linger=0.3))
    assert result.trajectory is None and result.map.step == 20
    assert (result.malformed, result.ignored) == ((4, 0) if counter == "malformed" else (0, 4))


def test_smoothed_trajectory_fills_gaps_like_the_serial_core():
    readings = READINGS[:8]
    online = [r.odometry for r in readings]
    reply = wire.TrajectoryReply.of("s", 3, [(2, (1.0, 2.0, 0.5)), (5, (3.0, 1.0, -0.5))])
    poses = smoothed_trajectory(readings, online, reply)
    assert poses[:2] == online[:2] and poses[6:] == online[6:]  # outside the reply: online
    assert poses[2] == (1.0, 2.0, 0.5) and poses[5] == (3.0, 1.0, -0.5)
    for k in (3, 4):  # between covered readings: previous covered pose ⊕ odometry motion
        assert poses[k] == oplus((1.0, 2.0, 0.5), ominus(readings[k].odometry, readings[2].odometry))
    assert smoothed_trajectory(readings, online, None) == online


EXTENT = ("odometry (-0.136864, 1.00000e+07) lies outside the map's extent (maxMapExtent 2000.00 m: "
          "x -2000.00 .. 2000.00, y -2000.00 .. 2000.00)")
BEAMS = "361 beams, the session's first scan had 360 (θ −1.5708 … 1.5708 rad)"


def refusing(seq):
    """Scans 20-29 and 50-59 outside the map's extent, 40 and 41 of another beam count."""
    if 20 <= seq < 30 or 50 <= seq < 60:
        return wire.RefusalReason.MAP_EXTENT, EXTENT
    if seq in (40, 41):
        return wire.RefusalReason.BEAM_COUNT, BEAMS
    return None


def test_refused_scans_end_a_lossless_run_as_partial_without_a_pose_or_a_resend(broker_url, cloud_factory,
                                                                                 tmp_path):
    session = f"t-refused-{time.time_ns()}"
    # scan 19 is lost on the way and the cloud pauses at scan 30: the gateway sends its unanswered
    # scans again (--resend-after 0.3) while the refused 20-29 are in its window after 19
    cloud = cloud_factory(session=session, refuse=refusing, lose_once={19}, pause={30: 1.5}, map_every=2)
    clf = tmp_path / "in.clf"
    clf.write_text("".join(line for k, line in enumerate(open(ACES_300)) if k < 133))
    readings = read_carmen(clf)
    assert len(readings) == 60
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "stormslam_gateway", "replay", str(clf), "--broker", broker_url,
                           "--session", session, "--out", str(out), "--timeout", "20", "--resend-after", "0.3",
                           "--linger", "5", "--no-progress"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1, proc.stderr
    lines = proc.stderr.splitlines()
    assert [line for line in lines if "cloud refused scan" in line] == [
        f"stormslam: warning: cloud refused scan 20 (map_extent): {EXTENT}",
        f"stormslam: warning: cloud refused scan 40 (beam_count): {BEAMS}"]
    assert ("stormslam: warning: the cloud refused 22 scans: map_extent 20 (the first: scan 20), beam_count 2 "
            "(the first: scan 40); they have no pose in the outputs") in lines
    reason = f"22 scans refused by the cloud (map_extent, 20 scans: {EXTENT}; beam_count, 2 scans: {BEAMS})"
    assert f"stormslam: partial run ({reason}); the outputs in {out} cover the 38 scans answered" in lines
    run = json.loads((out / "run.json").read_text())
    assert run["refused"] == {"map_extent": {"count": 20, "first": 20, "detail": EXTENT},
                              "beam_count": {"count": 2, "first": 40, "detail": BEAMS}}
    assert (run["sent"], run["answered"], run["dropped"]) == (60, 38, 0)
    assert run["partial"] is True and run["reason"] == reason
    assert run["elapsed_s"] < 15  # it did not wait for --timeout 20 after the refused last scans
    assert run["resent"] > 0 and cloud.arrivals[19] > 1  # scans were sent again: never a refused one
    assert all(cloud.arrivals[seq] == 1 for seq in range(60) if refusing(seq))
    # the others' outputs as usual; a refused reading is in none of them
    kept = [i for i in range(50) if not refusing(i)]
    assert (out / "trajectory.tum").read_text().splitlines() == \
        tum_lines(tmp_path, [readings[i] for i in kept], [smoothed(readings[i].odometry) for i in kept])
    assert (out / "trajectory_online.tum").read_text().splitlines() == \
        tum_lines(tmp_path, [readings[i] for i in kept], [readings[i].odometry for i in kept])
    assert [int(row["reading"]) for row in csv.DictReader(open(out / "timings.csv"))] == kept


def test_refusals_at_max_rate_are_counted_and_end_the_run_at_once(broker_url, cloud_factory):
    session = f"t-refused-max-{time.time_ns()}"
    cloud_factory(session=session, refuse=lambda seq: (wire.RefusalReason.MAP_EXTENT, EXTENT) if seq >= 50 else None)
    result = replay(READINGS, options(broker_url, session, rate="max", timeout=10.0))
    assert result.elapsed < 8  # not --timeout after the last reply
    assert sorted(result.refusals) == list(range(50, 60)) and result.answered == 50
    assert result.refused == {"map_extent": {"count": 10, "first": 50, "detail": EXTENT}}
    assert result.dropped(final=True) == 0
    assert result.partial == f"10 scans refused by the cloud (map_extent: {EXTENT})"


def test_a_refusal_of_a_scan_answered_already_or_not_sent_is_ignored_and_counted(broker_url, cloud_factory):
    session = f"t-stray-refusal-{time.time_ns()}"
    # after answering scan 10 the cloud refuses scan 5 (answered), after 12 scan 50 (not sent yet)
    cloud_factory(session=session, stray_refusals={10: 5, 12: 50})
    result = replay(READINGS, options(broker_url, session, rate="lossless", window=1))
    assert (result.answered, result.ignored, result.refusals) == (60, 2, {})
    assert result.partial is None and 5 in result.poses and 50 in result.poses


def test_a_run_whose_every_scan_is_refused_is_an_error(broker_url, cloud_factory):
    session = f"t-all-refused-{time.time_ns()}"
    cloud_factory(session=session, refuse=lambda seq: (wire.RefusalReason.MAP_EXTENT, EXTENT))
    with pytest.raises(GatewayError, match=r"the cloud answered none of the 10 scans: 10 scans refused by the "
                                           r"cloud \(map_extent: odometry"):
        replay(READINGS[:10], options(broker_url, session, rate="lossless", timeout=10.0))
