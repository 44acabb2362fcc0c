"""What the text readers (CARMEN, Simbad) share: the number grammar, float32 parsing and the
error type. The rules are those of docs/input-formats.md and testdata/readers/README.md."""

import re
from fractions import Fraction

import numpy as np

from .errors import GatewayError
from .wire import MAX_BEAMS

# Decimal numbers, optionally signed, with optional exponent, plus nan/inf/infinity in any case.
# Deliberately narrower than Python's float() and Java's Double.parseDouble (no "1_0", "1f", hex).
_NUM = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?(?:nan|inf|infinity)"
NUMBER = re.compile(_NUM, re.IGNORECASE)
# Line-joined, checked at once: no token holds a line break (a Simbad field may hold a blank,
# so a blank as the separator let "1 2" pass as two numbers; found by test_fuzz_readers.py).
_NUMBERS = re.compile(rf"(?:{_NUM})(?:\n(?:{_NUM}))*", re.IGNORECASE)


class LogFormatError(GatewayError):
    """A malformed line of a text log: the message is `file:line: reason`."""

    def __init__(self, path, line: int | None, reason: str):
        super().__init__(f"{path}:{line}: {reason}" if line else f"{path}: {reason}")


# Where float32 rounding overflows: FLT_MAX + half an ulp (a double). Below it: FLT_MAX.
_OVERFLOW = 2.0**128 - 2.0**103


def parse_float32(tokens: list[str]) -> np.ndarray:
    """Each decimal rounded once, straight to the nearest float32 (ties to even), as Java's
    Float.parseFloat does. Going through a double rounds twice; that differs only when the
    double lands exactly on a float32 midpoint (or on the overflow threshold), and those
    cases are redone exactly."""
    d = np.array([float(t) for t in tokens], dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        f = d.astype(np.float32)
        back = f.astype(np.float64)
        toward = np.nextafter(f, np.where(d > back, np.float32(np.inf), np.float32(-np.inf)).astype(np.float32))
        midpoint = (back + toward.astype(np.float64)) / 2
    for i in np.flatnonzero(np.isfinite(d) & (d != back) & (midpoint == d)):
        exact = Fraction(tokens[i])
        lo, hi = sorted((float(f[i]), float(toward[i])))
        m = Fraction(midpoint[i])
        if exact != m:
            f[i] = np.float32(hi if exact > m else lo)
    for i in np.flatnonzero(np.abs(d) == _OVERFLOW):
        if abs(Fraction(tokens[i])) < Fraction(_OVERFLOW):
            f[i] = np.float32(np.copysign(np.finfo(np.float32).max, d[i]))
    return f


class Line:
    """The fields of one line, with numeric accessors that raise LogFormatError."""

    def __init__(self, path, number: int, fields: list[str]):
        self.path, self.number, self.fields = path, number, fields

    def error(self, reason: str) -> LogFormatError:
        return LogFormatError(self.path, self.number, reason)

    def _token(self, i: int, what: str) -> str:
        token = self.fields[i]
        if not NUMBER.fullmatch(token):
            raise self.error(f"{what} is not a number: {token!r}")
        return token

    def number_at(self, i: int, what: str) -> float:
        return float(self._token(i, what))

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
        tokens = self.fields[start:start + n]
        if not _NUMBERS.fullmatch("\n".join(tokens)):
            for k in range(n):
                self._token(start + k, f"range {k}")  # raises, naming the first bad one
        return parse_float32(tokens)


def check_count(line: Line, n: int, what: str = "beam count", minimum: int = 1) -> None:
    if not minimum <= n <= MAX_BEAMS:
        raise line.error(f"{what} {n} outside [{minimum}, {MAX_BEAMS}]")
