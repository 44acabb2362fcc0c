"""The live page's server (live.py): the page, the event stream, a finished run's outputs."""

import json
import urllib.request

import numpy as np
import pytest

from stormslam_gateway import wire
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.live import LiveView, ellipse, parse_address, publish_outputs, thin
from stormslam_gateway.outputs import write_map, write_timings, write_tum


def events(url: str, n: int) -> list[tuple[str, dict]]:
    """The first n events of the stream at url."""
    got, kind = [], None
    with urllib.request.urlopen(url + "events", timeout=5) as stream:
        for raw in stream:
            line = raw.decode().rstrip("\n")
            if line.startswith("event: "):
                kind = line[7:]
            elif line.startswith("data: "):
                got.append((kind, json.loads(line[6:])))
                if len(got) == n:
                    return got
    return got


@pytest.fixture
def view():
    v = LiveView("127.0.0.1", 0)
    yield v
    v.close()


def test_the_page_is_served_on_the_loopback_by_default(view):
    assert view.address[0] == "127.0.0.1"
    with urllib.request.urlopen(view.url, timeout=5) as page:
        assert b"EventSource" in page.read()


def test_a_page_opened_late_gets_the_newest_event_of_each_kind(view):
    view.publish("status", {"answered": 1})
    view.publish("status", {"answered": 2})
    view.publish("trajectory", {"poses": [[0, 0]]})
    assert events(view.url, 2) == [("status", {"answered": 2}), ("trajectory", {"poses": [[0, 0]]})]


def test_a_finished_runs_outputs_become_events(view, tmp_path):
    cells = np.array([-1, 0, 100, 0, 0, 100], dtype=np.int8)
    write_map(tmp_path, wire.MapReply("s", 3, 3, 2, 0.5, -1.0, 2.0, cells))
    write_tum(tmp_path / "trajectory.tum", [1.0, 2.0], [(0.0, 0.0, 0.0), (1.0, 2.0, 0.5)])
    write_timings(tmp_path / "timings.csv", [
        {"sequence": 1, "stamp": 2.0, "latency_ms": 3.0, "trace": {"total_ms": 7.0, "io_ms": 1.0}}])
    assert publish_outputs(view, tmp_path) == 2
    got = dict(events(view.url, 3))
    assert got["map"]["width"] == 3 and got["map"]["origin"] == [-1.0, 2.0]
    assert got["trajectory"]["poses"] == [[0.0, 0.0], [1.0, 2.0]]
    assert got["status"]["answered"] == 1 and got["status"]["step_ms"] == [[1, 7.0, 1.0, 0.0]]


def test_not_an_output_folder(view, tmp_path):
    with pytest.raises(GatewayError, match="no trajectory.tum"):
        publish_outputs(view, tmp_path)


def test_addresses():
    assert parse_address("8080") == ("127.0.0.1", 8080)
    assert parse_address("0.0.0.0:9") == ("0.0.0.0", 9)
    assert parse_address("[::1]:9") == ("::1", 9)
    with pytest.raises(GatewayError):
        parse_address("localhost:http")


def test_covariance_ellipse_and_thinning():
    a, b, angle = ellipse([4.0, 0, 0, 0, 1.0, 0, 0, 0, 0.1])
    assert (a, b) == pytest.approx((2.0, 1.0)) and abs(np.sin(angle)) == pytest.approx(0.0, abs=1e-12)
    points = [[i, i] for i in range(10)]
    assert thin(points, 4) == [[0, 0], [3, 3], [6, 6], [9, 9]]
    assert thin(points, 20) == points
