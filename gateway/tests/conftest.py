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
from hypothesis import HealthCheck, settings

# The property tests (test_fuzz_*.py): few examples and derandomized (the same examples every
# run, so never flaky) by default and in CI; tools/fuzz.sh selects "fuzz": random, and
# STORMSLAM_FUZZ_EXAMPLES examples per property. The deadline is a hang guard, not a speed check:
# 60 s per example, as the Java targets' per-input timeout. (At 5 s, an example that takes 0.7 ms
# took 7.9 s in a budget run at nice 19 while a cluster run held both cores, and was reported.)
HANG_GUARD_MS = 60_000
settings.register_profile("ci", max_examples=100, derandomize=True, database=None,
                          deadline=HANG_GUARD_MS, suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("fuzz", max_examples=int(os.environ.get("STORMSLAM_FUZZ_EXAMPLES", "20000")),
                          deadline=HANG_GUARD_MS, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data"
ACES_BAG = DATA / "aces.orig.bag"
ACES_300 = DATA / "aces_300.clf"
BROKER_URL = "amqp://guest:guest@127.0.0.1:5672/%2F"  # test fixture: loopback, default guest
ZK_CONNECT = "127.0.0.1:2181"

# a caller's registry credentials would protect the shared /stormslam/gateways in the replays
# below: tests that want credentials set them themselves (test_registry_acl.py, in a chroot)
for _name in ("STORMSLAM_ZK_DIGEST", "STORMSLAM_ZK_DIGEST_FILE"):
    os.environ.pop(_name, None)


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


class PrivateServer:
    """A server of the test's own (tools/faults/NAME.sh on its own port) that a test may stop and
    start as an operator would, never the shared one."""

    def __init__(self, script: str, port: int):
        self.script, self.port = REPO / "tools" / "faults" / script, port

    def run(self, command: str) -> int:
        return subprocess.run([str(self.script), command, str(self.port)], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL, timeout=120).returncode

    def must(self, *commands: str) -> None:
        for c in commands:
            assert self.run(c) == 0, f"{self.script.name} {c} {self.port} failed"


class RabbitNode(PrivateServer):
    def __init__(self, port: int):
        super().__init__("rabbit-node.sh", port)
        self.url = f"amqp://guest:guest@127.0.0.1:{port}/%2F"  # test fixture: loopback, default guest

    def stop_app(self) -> None:
        self.must("stop-app")  # connections closed, non-durable queues deleted

    def start_app(self) -> None:
        self.must("start-app")


class TlsRabbitNode(RabbitNode):
    """A RabbitMQ node speaking only AMQP over TLS, its certificate (for 127.0.0.1) signed by a CA
    made as it started (`ca`); `other_ca` signed nothing of it."""

    def __init__(self, port: int):
        super().__init__(port)
        tls = Path(f"/tmp/stormslam-rabbit-{port}/tls")
        self.ca, self.other_ca = tls / "ca.pem", tls / "other-ca.pem"

    def amqps_url(self, ca: Path | None, host: str = "127.0.0.1") -> str:
        url = f"amqps://guest:guest@{host}:{self.port}/%2F"
        return url if ca is None else f"{url}?cacertfile={ca}"


class ZkNode(PrivateServer):
    def __init__(self, port: int):
        super().__init__("zk-node.sh", port)
        self.connect = f"127.0.0.1:{port}"

    def restart(self) -> None:
        self.must("stop", "start")  # the sessions survive (clients back within their timeout)


def _started(server: PrivateServer, what: str, package: str, command: str = "start"):
    rc = server.run(command)
    if rc != 0:
        why = f"no private {what} on port {server.port} ({server.script.name} {command}: exit {rc})"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{why}; CI=true: tools/ci-services.sh installs {package}")
        pytest.skip(why)
    return server


@pytest.fixture(scope="session")
def rabbit_node():
    yield _started(RabbitNode(5675), "RabbitMQ node", "rabbitmq-server")
    RabbitNode(5675).run("stop")


@pytest.fixture(scope="session")
def tls_rabbit_node():
    yield _started(TlsRabbitNode(5677), "RabbitMQ TLS node", "rabbitmq-server", "start-tls")
    TlsRabbitNode(5677).run("stop")


@pytest.fixture(scope="session")
def zk_node():
    yield _started(ZkNode(2184), "ZooKeeper", "zookeeper")
    ZkNode(2184).run("stop")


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
