"""The registry's credentials come from the environment or a secret file, and errors never show them."""

import pytest

from stormslam_gateway.errors import GatewayError
from stormslam_gateway.zk_digest import ENV, FILE_ENV, Digest, from_environment


def test_no_credentials_means_an_open_registry():
    assert from_environment({}) is None
    assert from_environment({ENV: "  ", FILE_ENV: ""}) is None


def test_credentials_from_the_environment():
    assert from_environment({ENV: "robots:s3cr:et"}) == Digest("robots", "s3cr:et")


def test_credentials_from_a_secret_file_without_its_line_end(tmp_path):
    secret = tmp_path / "zk-digest"
    secret.write_text("robots:s3cret\n")
    assert from_environment({FILE_ENV: str(secret)}) == Digest("robots", "s3cret")


@pytest.mark.parametrize("value", ["no-colon-s3cret", ":s3cret", "robots:", "ro bots:s3cret", "robots:s3\ncret"])
def test_a_malformed_value_is_refused_without_showing_it(value):
    with pytest.raises(GatewayError, match=f"{ENV} is not USER:PASSWORD") as e:
        from_environment({ENV: value})
    assert "s3" not in str(e.value)


def test_an_empty_or_missing_secret_file_is_refused(tmp_path):
    empty = tmp_path / "empty"
    empty.write_text("\n")
    with pytest.raises(GatewayError, match="is empty"):
        from_environment({FILE_ENV: str(empty)})
    with pytest.raises(GatewayError, match=f"{FILE_ENV}: cannot read .*missing: FileNotFoundError"):
        from_environment({FILE_ENV: str(tmp_path / "missing")})


def test_both_sources_at_once_are_refused(tmp_path):
    with pytest.raises(GatewayError, match="set one"):
        from_environment({ENV: "robots:s3cret", FILE_ENV: str(tmp_path / "zk-digest")})


def test_the_password_is_not_in_the_repr():
    assert "s3cret" not in repr(Digest("robots", "s3cret"))
