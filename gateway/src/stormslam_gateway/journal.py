"""The answers journal: every pose reply a replay accepts and every scan refusal, one JSON line
each, appended and flushed as it arrives, in `OUT/answers.jsonl` — so that a gateway killed or cut off mid-run can be started
again with `--resume SESSION` and go on from the last answered reading (docs/gateway-protocol.md,
"Resuming a session"). A complete replay deletes it. Floats are written as Python's repr: read back
they are the same doubles, so the resumed run's outputs equal an uninterrupted run's."""

import json
import logging
from pathlib import Path

from .errors import GatewayError

NAME = "answers.jsonl"
log = logging.getLogger(__name__)


class Journal:
    def __init__(self, directory: Path, session: str, append: bool):
        self.path = directory / NAME
        self.file = open(self.path, "a" if append else "w", encoding="utf-8")
        if not append:
            self._write({"session": session})

    def _write(self, entry: dict) -> None:
        self.file.write(json.dumps(entry, separators=(",", ":")) + "\n")
        self.file.flush()  # in the OS at once: a SIGKILL loses nothing written

    def answer(self, sequence: int, step: int, pose, covariance, timing: dict) -> None:
        self._write({"sequence": sequence, "step": step, "pose": list(pose), "covariance": list(covariance),
                     "latency_ms": timing["latency_ms"], "trace": list(timing["trace"].items())})

    def refusal(self, msg) -> None:
        """A scan refusal (wire.ScanRefusal): a resumed run must neither send that scan again nor
        give it a pose, as the uninterrupted run does not."""
        self._write({"refused": msg.sequence, "reason": msg.reason.value, "detail": msg.detail})

    def close(self, complete: bool) -> None:
        self.file.close()
        if complete:
            self.path.unlink(missing_ok=True)


def load(directory: Path, session: str) -> list[dict]:
    """The answers and refusals (entries with "refused") a previous replay of `session` into
    `directory` journaled, in arrival order; a
    GatewayError when there is none (or it is another session's). A last line cut short by a kill
    is left out."""
    path = directory / NAME
    if not path.is_file():
        raise GatewayError(f"--resume {session}: no {NAME} in {directory} (resume with the --out of the "
                           f"interrupted replay; a complete replay leaves nothing to resume)")
    lines = path.read_text(encoding="utf-8").split("\n")
    try:
        head = json.loads(lines[0])
    except json.JSONDecodeError:
        head = {}
    if head.get("session") != session:
        raise GatewayError(f"--resume {session}: {path} belongs to session {head.get('session')!r}")
    answers = []
    for n, line in enumerate(lines[1:], start=2):
        if not line:
            continue
        try:
            answers.append(json.loads(line))
        except json.JSONDecodeError:
            log.warning("%s:%d: cut short (the gateway was killed while writing it): left out", path, n)
    return answers
