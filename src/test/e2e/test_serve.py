"""`./stormslam serve`: one long-lived local topology maps the sessions that gateways register, one
after another and several at once — each session's outputs equal the serial core's, byte for
byte, also the second one (nothing of the first is left in the tasks), also when four gateways
come at once — and a SIGTERM stops it in order."""

import os
import signal
import socket
import subprocess
import time

import pytest

from test_end_to_end import LAUNCHER, ROOT, run

BROKER = "amqp://guest:guest@127.0.0.1:5672/%2F"  # the test RabbitMQ on loopback (tools/ci-services.sh)
ZK = "127.0.0.1:2181"
INPUT = "data/aces_300.clf"


def _listening(port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(1)
        return s.connect_ex(("127.0.0.1", port)) == 0


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    if not (_listening(5672) and _listening(2181)):
        why = "serve needs RabbitMQ on 127.0.0.1:5672 and ZooKeeper on 127.0.0.1:2181"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{why}; CI=true: tools/ci-services.sh starts them")
        pytest.skip(why)
    log = tmp_path_factory.mktemp("serve") / "serve.log"
    with open(log, "w") as out:
        server = subprocess.Popen([str(LAUNCHER), "serve", "--broker", BROKER, "--zk", ZK, "--particles", "10"],
                                  cwd=ROOT, stdout=out, stderr=subprocess.STDOUT)
    deadline = time.monotonic() + 300
    while "stormslam: serving" not in log.read_text():
        assert server.poll() is None and time.monotonic() < deadline, log.read_text()
        time.sleep(0.5)
    yield server, log
    if server.poll() is None:
        server.kill()
        server.wait(30)


def test_sessions_one_after_another_each_equal_the_serial_core(served, tmp_path):
    serial = tmp_path / "serial"
    r = run("map", INPUT, "--serial", "--particles", "10", "--no-progress", "--out", str(serial), timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    for k in (1, 2):
        out = tmp_path / f"session-{k}"
        r = run("replay", INPUT, "--broker", BROKER, "--zk", ZK, "--no-progress", "--out", str(out), timeout=600)
        assert r.returncode == 0, r.stdout + r.stderr
        for name in ("trajectory.tum", "map.pgm"):
            assert (out / name).read_bytes() == (serial / name).read_bytes(), f"session {k}: {name}"


def test_four_gateways_at_once_are_each_answered_with_their_own_sessions_map(served, tmp_path):
    # the topology serves the four at once (--sessions 4, the default), each with its own filter:
    # none waits for another, none sees another's data
    serial = tmp_path / "serial"
    r = run("map", INPUT, "--serial", "--particles", "10", "--no-progress", "--out", str(serial), timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    env = {k: v for k, v in os.environ.items() if k != "STORMSLAM_BROKER_URL"}
    gateways = [subprocess.Popen([str(LAUNCHER), "replay", INPUT, "--broker", BROKER, "--zk", ZK, "--no-progress",
                                  "--out", str(tmp_path / f"gateway-{k}")], cwd=ROOT, env=env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True) for k in range(4)]
    for k, g in enumerate(gateways):
        output, _ = g.communicate(timeout=600)
        assert g.returncode == 0, f"gateway {k}: {output}"
    for k in range(4):
        for name in ("trajectory.tum", "map.pgm"):
            assert (tmp_path / f"gateway-{k}" / name).read_bytes() == (serial / name).read_bytes(), f"gateway {k}: {name}"


def test_a_sigterm_stops_it_in_order(served):
    server, log = served
    server.send_signal(signal.SIGTERM)
    assert server.wait(90) in (0, 128 + signal.SIGTERM, -signal.SIGTERM)
    assert "stormslam: stopping" in log.read_text()
