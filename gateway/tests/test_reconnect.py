"""A broker restart and lost scans cost the replay a pause, not the session: the gateway reconnects,
declares its queues again and sends its unanswered scans again (the cloud discards repeats)."""

import json
import socket
import subprocess
import sys
import threading
import time

from conftest import ACES_300
from fake_cloud import FakeCloud
from stormslam_gateway import wire
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.replay import ReplayOptions, replay

READINGS = read_carmen(ACES_300)[:80]


def start_cloud(url, session, **kw):
    cloud = FakeCloud(url, session=session, **kw)
    cloud.start()
    assert cloud.ready.wait(10), "fake cloud did not start"
    return cloud


def test_a_broker_restart_mid_replay_loses_no_scan(rabbit_node):
    session = f"t-restart-{time.time_ns()}"
    cloud = start_cloud(rabbit_node.url, session, delay=0.03, reconnect=True, map_every=0)
    outage = {}

    def restart():
        time.sleep(1.0)
        rabbit_node.stop_app()  # connections closed, non-durable queues (and the scans in them) gone
        outage["stopped"] = time.monotonic()
        time.sleep(2.0)
        rabbit_node.start_app()
        outage["started"] = time.monotonic()

    t = threading.Thread(target=restart)
    t.start()
    try:
        result = replay(READINGS, ReplayOptions(broker_url=rabbit_node.url, session=session, progress=False,
                                                timeout=20.0, resend_after=2.0, linger=0.1))
    finally:
        t.join()
        cloud.stop()
    assert "started" in outage, "the restart happened during the replay"
    assert result.partial is None
    assert (result.sent, result.answered, result.dropped(final=True)) == (80, 80, 0)
    assert result.reconnects == 1 and cloud.reconnects >= 1
    assert sorted(result.poses) == list(range(80))


def test_a_replay_started_while_the_broker_restarts_waits_for_it(rabbit_node):
    session = f"t-start-{time.time_ns()}"
    cloud = start_cloud(rabbit_node.url, session, delay=0.01, reconnect=True, map_every=0)
    rabbit_node.stop_app()
    t = threading.Timer(2.0, rabbit_node.start_app)
    t.start()
    try:
        result = replay(READINGS[:20], ReplayOptions(broker_url=rabbit_node.url, session=session, progress=False,
                                                     timeout=20.0, linger=0.1))
    finally:
        t.join()
        cloud.stop()
    assert result.partial is None and result.answered == 20


def test_a_lost_scan_is_sent_again_after_resend_after(broker_url):
    session = f"t-resend-{time.time_ns()}"
    cloud = start_cloud(broker_url, session, lose_once={7}, map_every=0)
    try:
        t0 = time.monotonic()
        result = replay(READINGS[:20], ReplayOptions(broker_url=broker_url, session=session, progress=False,
                                                     window=1, timeout=10.0, resend_after=0.5, linger=0.1))
    finally:
        cloud.stop()
    assert (result.answered, result.reconnects) == (20, 0)
    assert result.resent == 1 and cloud.duplicates == 0
    assert time.monotonic() - t0 < 10.0


def test_a_broker_that_stays_away_ends_the_run_partial_within_the_timeout(rabbit_node, tmp_path):
    session = f"t-away-{time.time_ns()}"
    cloud = start_cloud(rabbit_node.url, session, delay=0.02, map_every=5)
    out = tmp_path / "out"
    wire_file = tmp_path / "in.clf"
    wire_file.write_text("".join(line for line in ACES_300.read_text().splitlines(keepends=True)[:200]))

    def stop_soon():
        _wait_for(lambda: cloud.received >= 5, 30)  # the replay is under way
        rabbit_node.stop_app()

    t = threading.Thread(target=stop_soon)
    t.start()
    try:
        t0 = time.monotonic()
        p = subprocess.run([sys.executable, "-m", "stormslam_gateway", "replay", str(wire_file), "--broker",
                            rabbit_node.url, "--session", session, "--out", str(out), "--timeout", "4",
                            "--linger", "0.1", "--no-progress"], capture_output=True, text=True, timeout=60)
        took = time.monotonic() - t0
    finally:
        t.join()
        cloud.stop()
        rabbit_node.start_app()
    assert p.returncode == 1, p.stderr  # partial: what was answered is written
    assert "reconnecting (for up to 4 s)" in p.stderr
    assert "did not come back within --timeout 4 s" in p.stderr
    assert took < 30
    run = json.loads((out / "run.json").read_text())
    assert run["partial"] is True and run["reconnects"] == 0 and run["answered"] > 0


def _wait_for(predicate, seconds: float) -> bool:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.1)
    return False


class Forwarder(threading.Thread):
    """TEST FIXTURE — a loopback TCP forwarder to a port that a test can cut, as a network would."""

    def __init__(self, port: int):
        super().__init__(daemon=True)
        self.target, self.pairs, self.cut_until = port, [], 0.0
        self.server = socket.create_server(("127.0.0.1", 0))
        self.port = self.server.getsockname()[1]

    def run(self):
        while True:
            try:
                client, _ = self.server.accept()
            except OSError:
                return
            if time.monotonic() < self.cut_until:
                client.close()
                continue
            try:
                upstream = socket.create_connection(("127.0.0.1", self.target))
            except OSError:  # the server is restarting
                client.close()
                continue
            self.pairs.append((client, upstream))
            for a, b in ((client, upstream), (upstream, client)):
                threading.Thread(target=self._pipe, args=(a, b), daemon=True).start()

    @staticmethod
    def _pipe(a, b):
        try:
            while data := a.recv(65536):
                b.sendall(data)
        except OSError:
            pass
        finally:
            for s in (a, b):
                try:
                    s.close()
                except OSError:
                    pass

    def cut(self, seconds: float) -> None:
        self.cut_until = time.monotonic() + seconds
        for pair in self.pairs:
            for s in pair:
                try:
                    s.shutdown(socket.SHUT_RDWR)
                except OSError:
                    pass
        self.pairs = []

    def close(self):
        self.server.close()


def test_the_registration_comes_back_after_its_zookeeper_session_expired(zk_node):
    from kazoo.client import KazooClient
    from stormslam_gateway.registry import Registration, record
    session = f"t-zk-{time.time_ns()}"
    path = f"/stormslam/gateways/{session}"
    link = Forwarder(zk_node.port)
    link.start()
    reg = Registration(f"127.0.0.1:{link.port}", record(session, "amqp://127.0.0.1:5672/%2F", "s", "r",
                                                         "lossless"), session_timeout=2.0)
    watcher = KazooClient(hosts=zk_node.connect, timeout=10.0)
    watcher.start(timeout=10)
    try:
        assert watcher.exists(path) is not None
        link.cut(5.0)  # ZooKeeper unreachable for longer than the session: it expires, the znode goes
        assert _wait_for(lambda: watcher.exists(path) is None, 10), "the expired session's znode went"
        assert _wait_for(lambda: watcher.exists(path) is not None, 15), "registered again"
        # the watcher sees the znode a moment before create() returns to the gateway
        assert _wait_for(lambda: reg.reregistered == 1, 5)
        assert json.loads(watcher.get(path)[0])["session"] == session
        zk_node.restart()  # a plain restart: the session survives, or (2 s is short) is made again
        assert _wait_for(lambda: reg.zk.connected and watcher.exists(path) is not None, 15)
    finally:
        reg.close()
        watcher.stop()
        watcher.close()
        link.close()


def _replay_command(input_file, url, out, *extra):
    return [sys.executable, "-m", "stormslam_gateway", "replay", str(input_file), "--broker", url, "--out",
            str(out), "--timeout", "10", "--resend-after", "1", "--linger", "2", "--no-progress", *extra]


def _journaled(out) -> int:
    path = out / "answers.jsonl"
    return len(path.read_text().splitlines()) - 1 if path.exists() else 0


def _whole_and_resumed(broker_url, tmp_path, kill_after, **cloud):
    """The first 260 lines of ACES_300 replayed whole, and replayed again killed (SIGKILL) once
    `kill_after` journal entries are written and resumed: per run, (exit status, run.json, the
    outputs' bytes), and the log."""
    log = tmp_path / "in.clf"
    log.write_text("".join(ACES_300.read_text().splitlines(keepends=True)[:260]))
    runs = {}
    for name, kill in (("whole", None), ("resumed", kill_after)):
        session = f"t-resume-{name}-{time.time_ns()}"
        out = tmp_path / name
        fake = start_cloud(broker_url, session, delay=0.01, map_every=10, **cloud)
        try:
            if kill is not None:
                first = subprocess.Popen(_replay_command(log, broker_url, out, "--session", session),
                                         stderr=subprocess.DEVNULL)
                assert _wait_for(lambda: _journaled(out) >= kill, 60), "answers journaled"
                first.kill()  # SIGKILL: no outputs, no goodbye; its queues stay on the broker
                first.wait(10)
                assert not (out / "run.json").exists()
                p = subprocess.run(_replay_command(log, broker_url, out, "--resume", session), timeout=120,
                                   capture_output=True, text=True)
                assert f"resuming session {session} after its" in p.stderr
            else:
                p = subprocess.run(_replay_command(log, broker_url, out, "--session", session),
                                   timeout=120, capture_output=True, text=True)
        finally:
            fake.stop()
        runs[name] = (p.returncode, json.loads((out / "run.json").read_text()),
                      {f: (out / f).read_bytes() for f in ("trajectory.tum", "trajectory_online.tum", "map.pgm")},
                      fake, out)
    return runs, log


def test_a_killed_gateway_resumed_ends_with_the_outputs_of_an_uninterrupted_run(broker_url, tmp_path):
    runs, log = _whole_and_resumed(broker_url, tmp_path, kill_after=25)
    for name, (rc, run, _, _, out) in runs.items():
        assert rc == 0 and run["partial"] is False, name
        assert not (out / "answers.jsonl").exists(), "a complete run leaves no journal"
    for f, whole in runs["whole"][2].items():
        assert runs["resumed"][2][f] == whole, f"{f} of the resumed run differs"
    assert len(runs["whole"][2]["trajectory.tum"].splitlines()) == len(read_carmen(log))


def test_a_resumed_gateway_keeps_the_refusals_of_the_run_it_resumes(broker_url, tmp_path):
    # scans 20-29 refused, the gateway killed after 40 journal entries (answers and refusals):
    # the resumed run sends none of them again and ends as the uninterrupted run does
    runs, _ = _whole_and_resumed(broker_url, tmp_path, kill_after=40,
                                 refuse=lambda seq: (wire.RefusalReason.MAP_EXTENT, "outside") if 20 <= seq < 30
                                 else None)
    (rc_whole, whole, whole_out, _, _), (rc, resumed, resumed_out, cloud, _) = runs["whole"], runs["resumed"]
    assert rc_whole == rc == 1  # partial: scans refused
    assert resumed["refused"] == whole["refused"] == {"map_extent": {"count": 10, "first": 20, "detail": "outside"}}
    assert resumed["reason"] == whole["reason"]
    assert resumed_out == whole_out
    assert all(cloud.arrivals[seq] == 1 for seq in range(20, 30))


def test_resume_needs_the_interrupted_runs_journal(broker_url, tmp_path):
    p = subprocess.run(_replay_command(ACES_300, broker_url, tmp_path / "empty", "--resume", "no-such-session"),
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2
    assert "--resume no-such-session: no answers.jsonl in" in p.stderr


def test_a_gateway_cut_off_from_the_broker_for_12_s_loses_no_scan(broker_url):
    # a robot on bad Wi-Fi: its link to the broker drops (the cloud's stays up) and comes back
    session = f"t-cut-{time.time_ns()}"
    cloud = start_cloud(broker_url, session, delay=0.02, map_every=0)
    link = Forwarder(5672)
    link.start()
    via_link = broker_url.replace("127.0.0.1:5672", f"127.0.0.1:{link.port}")

    def cut_soon():
        _wait_for(lambda: cloud.received >= 10, 30)
        link.cut(12.0)

    t = threading.Thread(target=cut_soon)
    t.start()
    try:
        result = replay(READINGS, ReplayOptions(broker_url=via_link, session=session, progress=False,
                                                timeout=30.0, resend_after=2.0, linger=0.1))
    finally:
        t.join()
        cloud.stop()
        link.close()
    assert result.partial is None and result.reconnects == 1
    assert (result.sent, result.answered, result.dropped(final=True)) == (80, 80, 0)
