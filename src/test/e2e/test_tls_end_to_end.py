"""TLS to the broker end to end: `./stormslam map --broker amqps://…?cacertfile=CA.pem` through a
RabbitMQ node that speaks only TLS (tools/faults/rabbit-node.sh start-tls: its certificate signed
by a CA made as it starts) — the gateway (pika) and every topology connection (the Java client)
verify the broker, and the outputs equal the serial core's byte for byte. Trusting another CA,
the run stops with one line saying TLS failed."""

import os
import subprocess
from pathlib import Path

import pytest

from test_end_to_end import ROOT, run

PORT = 5678
NODE = ROOT / "tools" / "faults" / "rabbit-node.sh"
TLS = Path(f"/tmp/stormslam-rabbit-{PORT}/tls")
INPUT = "data/aces_300.clf"


@pytest.fixture(scope="module")
def tls_broker():
    r = subprocess.run([str(NODE), "start-tls", str(PORT)], capture_output=True, text=True, timeout=120)
    if r.returncode != 0:
        why = f"no RabbitMQ TLS node (rabbit-node.sh start-tls: exit {r.returncode}) {r.stderr.strip()}"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{why}; CI=true: tools/ci-services.sh installs rabbitmq-server")
        pytest.skip(why)
    yield lambda ca: f"amqps://guest:guest@127.0.0.1:{PORT}/%2F?cacertfile={ca}"
    subprocess.run([str(NODE), "stop", str(PORT)], capture_output=True, timeout=120)


def test_a_run_over_tls_equals_the_serial_core(tls_broker, tmp_path):
    tls, serial = tmp_path / "tls", tmp_path / "serial"
    r = run("map", INPUT, "--broker", tls_broker(TLS / "ca.pem"), "--particles", "10",
            "--no-progress", "--out", str(tls), timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "guest" not in r.stdout + r.stderr, "the credentials are never printed"
    r = run("map", INPUT, "--serial", "--particles", "10", "--no-progress", "--out", str(serial), timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    for name in ("trajectory.tum", "map.pgm"):
        assert (tls / name).read_bytes() == (serial / name).read_bytes(), name


def test_a_broker_certificate_from_another_ca_stops_the_run(tls_broker, tmp_path):
    r = run("map", INPUT, "--broker", tls_broker(TLS / "other-ca.pem"), "--particles", "10",
            "--no-progress", "--out", str(tmp_path / "out"), timeout=300)
    assert r.returncode == 2, r.stdout + r.stderr
    errors = [line for line in r.stderr.splitlines() if line.startswith("stormslam: error: ")]
    assert len(errors) == 1 and "TLS to the broker at amqps://127.0.0.1:5678/%2F failed" in errors[0], r.stderr
    assert "CERTIFICATE_VERIFY_FAILED" in errors[0]
    assert "Traceback" not in r.stderr and "guest" not in r.stderr
    assert not (tmp_path / "out" / "map.pgm").exists()
