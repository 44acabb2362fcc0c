"""The one exception type users see: a clear, one-line message, no traceback."""


class GatewayError(Exception):
    """A problem with the input, the servers or the command line, described for the user."""
