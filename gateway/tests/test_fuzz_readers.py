"""Properties of the text readers and of format recognition (Hypothesis; tools/fuzz.sh runs
them with many examples): any file is read, to readings the wire format accepts, or refused with
the documented error naming the file (LogFormatError for a CARMEN or Simbad line, GatewayError
for recognition and loading) — never another exception."""

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from conftest import REPO
from stormslam_gateway import wire
from stormslam_gateway.carmen import read_carmen, write_carmen
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.inputs import input_kind, load_readings
from stormslam_gateway.reading import LaserReading
from stormslam_gateway.simbad import read_simbad
from stormslam_gateway.textlog import LogFormatError

READERS = REPO / "testdata" / "readers"
SEEDS = sorted(p.read_bytes() for p in READERS.iterdir()
               if p.is_file() and p.suffix in (".clf", ".txt", ".log", ".dat", ".bag", ".db3", ".mcap"))


@pytest.fixture(scope="module")
def scratch(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("fuzz") / "input"


# ---------------------------------------------------------------- inputs

number_tokens = st.one_of(
    st.floats().map(repr), st.integers(-10**6, 10**6).map(str), st.integers(0, 9000).map(str),
    st.sampled_from(["nan", "-inf", "Infinity", "1e309", "-0", "1e-400", "0x10", "1_0", "", "."]))
tokens = st.one_of(number_tokens, st.text(max_size=6),
                   st.sampled_from(["FLASER", "ROBOTLASER1", "ODOM", "PARAM", "robot_front_laser_max",
                                    "laser_front_laser_max_range", "robot_frontlaser_offset", "nohost", "#"]))


@st.composite
def log_lines(draw, separator: str):
    """Lines of tokens: the shapes of real lines (message names, counts, numbers) with damage."""
    lines = draw(st.lists(st.lists(tokens, max_size=30).map(separator.join), max_size=8))
    ending = draw(st.sampled_from(["\n", "\r\n", "\r"]))
    return ending.join(lines).encode("utf-8", errors="surrogatepass")


@st.composite
def damaged_seeds(draw):
    """A file of testdata/readers with a few bytes changed, cut or inserted."""
    data = bytearray(draw(st.sampled_from(SEEDS)))
    for _ in range(draw(st.integers(0, 6))):
        at = draw(st.integers(0, len(data)))
        edit = draw(st.sampled_from(["byte", "cut", "insert"]))
        if edit == "byte" and at < len(data):
            data[at] = draw(st.integers(0, 255))
        elif edit == "cut":
            del data[at:at + draw(st.integers(1, 64))]
        else:
            data[at:at] = draw(st.binary(min_size=1, max_size=16))
    return bytes(data)


def files(separator: str):
    return st.one_of(st.binary(max_size=2048), log_lines(separator), damaged_seeds())


def reads_or_refuses(path: Path, data: bytes, read, refusal=LogFormatError) -> None:
    """`read` either returns readings the wire format accepts (a read file can always be sent)
    or raises `refusal` with a message naming the file; any other exception fails."""
    path.write_bytes(data)
    try:
        readings = read(path)
    except refusal as e:
        assert str(e).startswith(f"{path}:"), str(e)
        return
    for r in readings:
        wire.ScanFrame("s", 0, r)  # raises WireFormatError for a reading that cannot be sent


def load(path: Path) -> list[LaserReading]:
    assert input_kind(path) in ("bag", "wire", "carmen", "simbad")
    return load_readings(path)


# ---------------------------------------------------------------- properties

@given(files(" "))
def test_any_carmen_file_is_read_or_refused(scratch, data):
    reads_or_refuses(scratch, data, read_carmen)


@given(files(","))
# a range field holding a blank passed the all-numbers check and failed float() (a ValueError)
@example(b"100.0, 0.1, -1.0, 1.0, 0.5, 0.0, 0.0, 0.0, 1 1.50, 2.00, 2.50, 3.00\n")
def test_any_simbad_file_is_read_or_refused(scratch, data):
    reads_or_refuses(scratch, data, read_simbad)


@given(st.one_of(files(" "), files(",")))
def test_any_file_is_recognised_and_loaded_or_refused(scratch, data):
    reads_or_refuses(scratch, data, load, GatewayError)


finite = st.floats(-1e6, 1e6, allow_nan=False)


@st.composite
def flaser_logs(draw):
    """Readings that FLASER can carry: implied beam angles, one range limit and mounting."""
    from stormslam_gateway.carmen import flaser_angles
    n = draw(st.integers(1, 361))
    angle_min, increment = flaser_angles(n)
    range_max = draw(st.floats(0.5, 1e4))
    mounting = (draw(finite), 0.0, 0.0)
    out = []
    for k in range(draw(st.integers(1, 4))):
        ranges = np.array(draw(st.lists(st.floats(0, 1e4, width=32), min_size=n, max_size=n)), dtype=np.float32)
        out.append(LaserReading(float(k), (draw(finite), draw(finite), draw(st.floats(-math.pi, math.pi))),
                                mounting, angle_min, increment, 0.0, range_max, ranges))
    return out


@given(flaser_logs())
def test_a_written_carmen_log_reads_back(scratch, readings):
    assert write_carmen(scratch, readings) == "FLASER"
    back = read_carmen(scratch)
    assert len(back) == len(readings)
    assert all(b.same_as(r) for b, r in zip(back, readings))
