"""Shared fixtures: the repository root, the shipped data, and the real servers for replay tests.

Replay tests need RabbitMQ on 127.0.0.1:5672 and ZooKeeper on 127.0.0.1:2181. Without them the
tests are skipped, unless CI=true, where a missing server is a failure (tools/ci-services.sh
starts both there). Broker-restart tests get a RabbitMQ node of their own (`rabbit_node`,
tools/faults/rabbit-node.sh on port 5675), never the shared one.
"""

import os
import socket
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data"
ACES_BAG = DATA / "aces.orig.bag"
ACES_300 = DATA / "aces_300.clf"
BROKER_URL = "amqp://guest:guest@127.0.0.1:5672/%2F"  # test fixture: loopback, default guest
ZK_CONNECT = "127.0.0.1:2181"


def _reachable(port: int) -> bool:
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=1):
            return True
    except OSError:
        return False


def _require(port: int, what: str) -> None:
    if _reachable(port):
        return
    if os.environ.get("CI") == "true":
        pytest.fail(f"{what} is not reachable on 127.0.0.1:{port} (CI=true: tools/ci-services.sh should start it)")
    pytest.skip(f"{what} not reachable on 127.0.0.1:{port}; start it with tools/ci-services.sh")


@pytest.fixture
def broker_url() -> str:
    _require(5672, "RabbitMQ")
    return BROKER_URL


@pytest.fixture
def zk_connect() -> str:
    _require(2181, "ZooKeeper")
    return ZK_CONNECT


class RabbitNode:
    """A private RabbitMQ node that a test may restart as an operator would."""

    SCRIPT = REPO / "tools" / "faults" / "rabbit-node.sh"

    def __init__(self, port: int):
        self.port = port
        self.url = f"amqp://guest:guest@127.0.0.1:{port}/%2F"  # test fixture: loopback, default guest

    def run(self, command: str) -> int:
        return subprocess.run([str(self.SCRIPT), command, str(self.port)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, timeout=120).returncode

    def stop_app(self) -> None:
        assert self.run("stop-app") == 0

    def start_app(self) -> None:
        assert self.run("start-app") == 0


@pytest.fixture(scope="session")
def rabbit_node():
    node = RabbitNode(5675)
    rc = node.run("start")
    if rc != 0:
        why = f"no private RabbitMQ node on port 5675 (rabbit-node.sh start: exit {rc})"
        if os.environ.get("CI") == "true":
            pytest.fail(why + "; CI=true: tools/ci-services.sh installs rabbitmq-server")
        pytest.skip(why)
    yield node
    node.run("stop")


class ZkNode:
    """A private ZooKeeper that a test may restart, or restart with its data lost."""

    SCRIPT = REPO / "tools" / "faults" / "zk-node.sh"

    def __init__(self, port: int):
        self.port, self.connect = port, f"127.0.0.1:{port}"

    def run(self, command: str) -> int:
        return subprocess.run([str(self.SCRIPT), command, str(self.port)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, timeout=120).returncode

    def restart(self, lose_sessions: bool = False) -> None:
        assert self.run("stop") == 0
        if lose_sessions:
            assert self.run("wipe") == 0
        assert self.run("start") == 0


@pytest.fixture(scope="session")
def zk_node():
    node = ZkNode(2184)
    rc = node.run("start")
    if rc != 0:
        why = f"no private ZooKeeper on port 2184 (zk-node.sh start: exit {rc})"
        if os.environ.get("CI") == "true":
            pytest.fail(why + "; CI=true: tools/ci-services.sh installs zookeeper")
        pytest.skip(why)
    yield node
    node.run("stop")


@pytest.fixture
def cloud_factory(broker_url):
    """Starts fake clouds (fake_cloud.py) on the test broker; stops them after the test."""
    from fake_cloud import FakeCloud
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
