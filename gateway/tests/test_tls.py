"""amqps:// against a RabbitMQ node that speaks only TLS (its certificate, for 127.0.0.1, signed by
a CA made as the node started): the CA the URL names is trusted; any other is refused with one
clear error, as is a URL naming none (the system's CAs decide, never "trust anything") and a host
name the certificate does not carry."""

import socket
import time

import pytest

from stormslam_gateway.broker import Broker, parameters
from stormslam_gateway.errors import GatewayError


def _queues() -> tuple[str, str]:
    stamp = time.time_ns()
    return f"t-tls-a-{stamp}", f"t-tls-b-{stamp}"


def test_a_certificate_signed_by_the_named_ca_carries_frames(tls_rabbit_node):
    a, b = _queues()
    url = tls_rabbit_node.amqps_url(tls_rabbit_node.ca)
    sender = Broker(url, a, b)  # publishes to a, consumes b
    receiver = Broker(url, b, a)  # publishes to b, consumes a
    try:
        sender.publish(b"frame over TLS", 1)
        got = []
        deadline = time.monotonic() + 10
        while not got and time.monotonic() < deadline:
            got = receiver.poll(0.2)
        assert [frame for _, frame in got] == [b"frame over TLS"]
    finally:
        receiver.close()
        sender.close()


def test_a_certificate_from_another_ca_is_refused(tls_rabbit_node):
    with pytest.raises(GatewayError) as e:
        Broker(tls_rabbit_node.amqps_url(tls_rabbit_node.other_ca), *_queues())
    message = str(e.value)
    assert message.startswith(f"TLS to the broker at amqps://127.0.0.1:{tls_rabbit_node.port}/%2F failed")
    assert "CERTIFICATE_VERIFY_FAILED" in message
    assert "guest" not in message  # the credentials are never in a message


def test_without_a_ca_file_the_system_cas_decide(tls_rabbit_node):
    with pytest.raises(GatewayError, match="CERTIFICATE_VERIFY_FAILED"):
        Broker(tls_rabbit_node.amqps_url(None), *_queues())


def test_a_host_the_certificate_does_not_name_is_refused(tls_rabbit_node):
    if socket.gethostbyname("localhost") != "127.0.0.1":
        pytest.skip("localhost is not 127.0.0.1 here")
    with pytest.raises(GatewayError, match="TLS to the broker .* failed.*(match|mismatch)"):
        Broker(tls_rabbit_node.amqps_url(tls_rabbit_node.ca, host="localhost"), *_queues())


@pytest.mark.parametrize("url, message", [
    ("amqp://u:secret@127.0.0.1:5672/%2F?cacertfile=/ca.pem", "a cacertfile is for an amqps:// URL"),
    ("amqps://u:secret@127.0.0.1:5671/%2F?ssl_options=None", "may only name a cacertfile=FILE, not ssl_options"),
    ("amqps://u:secret@127.0.0.1:5671/%2F?cacertfile=/no/such.pem", "cannot use the broker's CA file /no/such.pem"),
])
def test_a_url_asking_for_what_the_gateway_does_not_do_is_refused(url, message):
    with pytest.raises(GatewayError, match=message) as e:
        parameters(url)
    assert "secret" not in str(e.value)


def test_an_amqps_url_verifies_by_default():
    import ssl
    context = parameters("amqps://127.0.0.1/%2F").ssl_options.context
    assert context.verify_mode == ssl.CERT_REQUIRED and context.check_hostname
    assert parameters("amqps://127.0.0.1/%2F").port == 5671
