"""The gateway's side of "maps as changes" (docs/gateway-protocol.md): assembles each map reply
(whole, or the changes since a map it holds) into a whole map, and says what to acknowledge."""

import numpy as np

from .wire import MapAck, MapChanges, MapReply

KEPT = 8  # assembled maps kept as possible bases (the cloud's base only moves forward)


def apply_changes(base: MapReply, changes: MapChanges) -> MapReply:
    """The map `changes` describe: `base` laid into the new grid at (base_column, base_row)
    (cells it does not cover unknown, cells outside dropped), then the patches in order."""
    w, h = changes.width, changes.height
    grid = np.full((h, w), -1, dtype=np.int8)
    src = base.cells.reshape(base.height, base.width)
    c, r = changes.base_column, changes.base_row
    i0, i1 = max(0, c), min(w, c + base.width)
    j0, j1 = max(0, r), min(h, r + base.height)
    if i1 > i0 and j1 > j0:
        grid[j0:j1, i0:i1] = src[j0 - r:j1 - r, i0 - c:i1 - c]
    for p in changes.patches:
        grid[p.row:p.row + p.height, p.column:p.column + p.width] = p.cells.reshape(p.height, p.width)
    return MapReply(changes.session, changes.step, w, h, changes.resolution, changes.origin_x,
                    changes.origin_y, grid.reshape(-1))


class MapAssembler:
    """Map replies in, whole maps out. Every map assembled is acknowledged, so the cloud can send
    the next one as the changes since it; changes on a base no longer held (a gap: a lost reply,
    a restarted gateway) ask for a whole map instead."""

    def __init__(self, session: str):
        self.session = session
        self.maps: dict[int, MapReply] = {}  # step -> assembled map
        self.gaps = 0

    def accept(self, reply: MapReply | MapChanges) -> tuple[MapReply | None, MapAck]:
        """The assembled map (None after a gap) and the acknowledgement to send back."""
        if isinstance(reply, MapChanges):
            base = self.maps.get(reply.base_step)
            if base is None:
                self.gaps += 1
                return None, MapAck(self.session, reply.step, whole_requested=True)
            # the cloud acknowledged-base never moves back: older maps will not be asked for
            self.maps = {s: m for s, m in self.maps.items() if s >= reply.base_step}
            reply = apply_changes(base, reply)
        self.maps[reply.step] = reply
        for step in sorted(self.maps)[:-KEPT]:
            del self.maps[step]
        return reply, MapAck(self.session, reply.step)
