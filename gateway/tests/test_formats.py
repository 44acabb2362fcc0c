"""inputs.input_kind against the shared format vectors of testdata/readers/formats.json (also run by
slam-core's SharedFormatVectorsTest): each input is recognised as the listed format, or fails with
a message that starts `file[:line]: reason`."""

import json

import pytest

from conftest import REPO
from stormslam_gateway.errors import GatewayError
from stormslam_gateway.inputs import input_kind

VECTORS = REPO / "testdata" / "readers"
FORMATS = json.loads((VECTORS / "formats.json").read_text())["formats"]


@pytest.mark.parametrize("vector", FORMATS, ids=lambda v: v["input"])
def test_shared_format_vector(vector):
    path = VECTORS / vector["input"]
    if "format" in vector:
        assert input_kind(path) == vector["format"]
        return
    where = f"{path}:{vector['error_line']}" if "error_line" in vector else str(path)
    with pytest.raises(GatewayError) as e:
        input_kind(path)
    assert str(e.value).startswith(f"{where}: {vector['error']}"), str(e.value)


def test_a_carmen_log_with_bad_bytes_further_on_is_still_a_carmen_log(tmp_path):
    log = tmp_path / "log"
    log.write_bytes(b"# x\nFL\xc3\x28\n")
    assert input_kind(log) == "carmen"
