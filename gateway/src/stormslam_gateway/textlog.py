"""What the text readers (CARMEN, Simbad) share: the number grammar and the error type."""

import re

import numpy as np

from .errors import GatewayError
from .wire import MAX_BEAMS

# Decimal numbers, optionally signed, with optional exponent, plus nan/inf/infinity in any case.
# Deliberately narrower than Python's float() and Java's Double.parseDouble (no "1_0", "1f", hex).
_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?|[+-]?(nan|inf|infinity)", re.IGNORECASE)


class LogFormatError(GatewayError):
    """A malformed line of a text log: the message is `file:line: reason`."""

    def __init__(self, path, line: int | None, reason: str):
        super().__init__(f"{path}:{line}: {reason}" if line else f"{path}: {reason}")


class Line:
    """The fields of one line, with numeric accessors that raise LogFormatError."""

    def __init__(self, path, number: int, fields: list[str]):
        self.path, self.number, self.fields = path, number, fields

    def error(self, reason: str) -> LogFormatError:
        return LogFormatError(self.path, self.number, reason)

    def number_at(self, i: int, what: str) -> float:
        token = self.fields[i]
        if not _NUMBER.fullmatch(token):
            raise self.error(f"{what} is not a number: {token!r}")
        return float(token)

    def finite_at(self, i: int, what: str) -> float:
        v = self.number_at(i, what)
        if not np.isfinite(v):
            raise self.error(f"{what} is not finite: {self.fields[i]!r}")
        return v

    def int_at(self, i: int, what: str) -> int:
        token = self.fields[i]
        if not token.isdigit():
            raise self.error(f"{what} is not a count: {token!r}")
        return int(token)

    def ranges(self, start: int, n: int) -> np.ndarray:
        return np.array([self.number_at(start + k, f"range {k}") for k in range(n)], dtype=np.float32)


def check_beam_count(line: Line, n: int, minimum: int = 1) -> None:
    if not minimum <= n <= MAX_BEAMS:
        raise line.error(f"beam count {n} outside [{minimum}, {MAX_BEAMS}]")
