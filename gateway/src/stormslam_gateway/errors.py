"""The one exception type users see: a clear, one-line message, no traceback."""


class GatewayError(Exception):
    """A problem with the input, the servers or the command line, described for the user."""


class PartialRun(GatewayError):
    """The run ended early (the cloud stopped answering, Ctrl-C): the outputs of what was answered
    are written and marked partial; the command exits with 1."""
