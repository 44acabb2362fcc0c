"""The registry with digest credentials, against the real ZooKeeper on 127.0.0.1:2181: anyone reads the
gateway records, only a holder of the credentials registers, changes or deletes one.

Every test works inside a chroot of its own (`127.0.0.1:2181/stormslam-test-acl-<ns>`), so the shared
`/stormslam/gateways` that other tests and runs register in without credentials is never protected;
the chroot goes at the end of the test, also when it fails."""

import json
import logging
import os
import subprocess
import sys
import time

import pytest
from kazoo.client import KazooClient
from kazoo.exceptions import NoAuthError
from kazoo.security import OPEN_ACL_UNSAFE

from conftest import ACES_300
from stormslam_gateway.carmen import read_carmen
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.registry import Registration, record
from stormslam_gateway.session import ZK_ROOT, znode
from stormslam_gateway.zk_digest import ENV, Digest

GATEWAYS = Digest("stormslam", "t3st-only-s3cret")  # test fixture: a throwaway password
OTHERS = Digest("someone-else", "0ther-s3cret")  # test fixture


@pytest.fixture
def chroot(zk_connect):
    """A connect string whose root is a fresh znode of this test's."""
    root = f"/stormslam-test-acl-{time.time_ns()}"
    with _client(zk_connect) as zk:
        zk.create(root)
    yield zk_connect + root
    # the ACLs under the chroot are these credentials'
    with _client(zk_connect, GATEWAYS, OTHERS) as zk:
        zk.delete(root, recursive=True)


class _client:
    def __init__(self, connect, *digests):
        auth = [a for d in digests for a in d.auth_data()]
        self.zk = KazooClient(hosts=connect, auth_data=auth or None)

    def __enter__(self):
        self.zk.start(timeout=5)
        return self.zk

    def __exit__(self, *exc):
        self.zk.stop()
        self.zk.close()


def _register(connect, session, digest=None):
    return Registration(connect, record(session, "amqp://127.0.0.1:5672/%2F", f"stormslam.{session}.scans",
                                        f"stormslam.{session}.replies", "lossless"), digest=digest)


def test_with_credentials_anyone_reads_a_record_and_no_one_else_registers_changes_or_deletes(chroot):
    gateway = _register(chroot, "t-acl-gateway", GATEWAYS)
    try:
        with _client(chroot) as outsider:
            assert json.loads(outsider.get(gateway.path)[0])["session"] == "t-acl-gateway"
            assert outsider.get_children(ZK_ROOT) == ["t-acl-gateway"]
            with pytest.raises(NoAuthError):
                outsider.create(znode("t-acl-intruder"), b"{}", ephemeral=True)
            with pytest.raises(NoAuthError):
                outsider.delete(gateway.path)
            with pytest.raises(NoAuthError):
                outsider.set(gateway.path, b"{}")
            with pytest.raises(NoAuthError):
                outsider.set_acls(ZK_ROOT, OPEN_ACL_UNSAFE)
            with pytest.raises(GatewayError, match=f"is protected by a digest ACL: set {ENV}"):
                _register(chroot, "t-acl-intruder")
            with pytest.raises(GatewayError, match="protected by credentials other than"):
                _register(chroot, "t-acl-intruder", Digest(GATEWAYS.user, "a-wrong-password"))
            # a second gateway with the credentials registers, and its close() deletes its record
            second = _register(chroot, "t-acl-second", GATEWAYS)
            assert sorted(outsider.get_children(ZK_ROOT)) == ["t-acl-gateway", "t-acl-second"]
            second.close()
            assert outsider.get_children(ZK_ROOT) == ["t-acl-gateway"]
    finally:
        gateway.close()
    with _client(chroot) as outsider:
        assert outsider.get_children(ZK_ROOT) == []
        with pytest.raises(NoAuthError):  # nor can the empty parent be replaced by an open one
            outsider.delete(ZK_ROOT)


def test_a_parent_left_open_by_a_run_without_credentials_is_protected(chroot, caplog):
    _register(chroot, "t-acl-open").close()  # /stormslam/gateways stays, open to anyone
    with _client(chroot) as outsider:
        outsider.create(znode("t-acl-before"), b"{}", ephemeral=True)  # allowed, so far
        with caplog.at_level(logging.WARNING, logger="stormslam_gateway"):
            gateway = _register(chroot, "t-acl-gateway", GATEWAYS)
        try:
            assert [r.getMessage() for r in caplog.records] == [
                f"{p} in ZooKeeper was open to anyone (made by a run without credentials): it now carries "
                f"the digest ACL of user {GATEWAYS.user}" for p in ("/stormslam", ZK_ROOT)]
            with pytest.raises(NoAuthError):
                outsider.create(znode("t-acl-after"), b"{}", ephemeral=True)
        finally:
            gateway.close()


def test_a_parent_protected_by_other_credentials_is_refused(chroot):
    _register(chroot, "t-acl-theirs", OTHERS).close()
    with pytest.raises(GatewayError) as e:
        _register(chroot, "t-acl-gateway", GATEWAYS)
    assert str(e.value) == (f"/stormslam in ZooKeeper is protected by credentials other than {ENV}'s "
                            f"(user {GATEWAYS.user}): cannot register there")


def test_a_replay_with_credentials_is_discovered_by_a_reader_without_and_logs_no_secret(
        chroot, broker_url, cloud_factory, tmp_path):
    session = f"t-acl-replay-{time.time_ns()}"
    cloud = cloud_factory(zk=chroot, session=session)  # discovers without credentials
    env = dict(os.environ, **{ENV: f"{GATEWAYS.user}:{GATEWAYS.password}"})
    proc = subprocess.run([sys.executable, "-m", "stormslam_gateway", "replay", str(ACES_300), "--broker",
                           broker_url, "--zk", chroot, "--session", session, "--out", str(tmp_path / "out"),
                           "--no-progress"], capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr
    assert cloud.discovered["session"] == session
    run = json.loads((tmp_path / "out" / "run.json").read_text())
    assert run["answered"] == run["sent"] == len(read_carmen(ACES_300)) and not run.get("partial")
    written = [p.read_bytes() for p in (tmp_path / "out").iterdir() if p.is_file()]
    for output in (proc.stdout.encode(), proc.stderr.encode(), *written):
        assert GATEWAYS.password.encode() not in output
