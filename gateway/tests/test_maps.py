"""Assembling maps from whole replies and changes (maps.py), against the wire codec."""

import numpy as np

from stormslam_gateway import wire
from stormslam_gateway.maps import KEPT, MapAssembler, apply_changes


def whole(step, w=6, h=4, ox=0.0, oy=0.0, salt=0):
    cells = ((np.arange(w * h) * 7 + salt) % 102 - 1).astype(np.int8)
    return wire.MapReply("s", step, w, h, 0.05, ox, oy, cells)


def patch(column, row, w, h, cells):
    return wire.MapPatch(column, row, w, h, np.array(cells, dtype=np.int8))


def test_changes_on_a_grown_map_move_the_base_and_write_the_patches():
    base = whole(1, w=3, h=2)
    # two more columns on the left, one more row at the bottom: base cell (0, 0) lands at (2, 1)
    changes = wire.MapChanges("s", 2, 1, 5, 3, 0.05, -0.1, -0.05, 2, 1, (patch(0, 0, 2, 1, [100, 0]),))
    got = apply_changes(base, changes).cells.reshape(3, 5)
    expected = np.full((3, 5), -1, dtype=np.int8)
    expected[1:3, 2:5] = base.cells.reshape(2, 3)
    expected[0, 0:2] = [100, 0]
    assert got.tolist() == expected.tolist()


def test_a_base_that_leaves_the_new_grid_is_cut():
    base = whole(1, w=4, h=4)
    got = apply_changes(base, wire.MapChanges("s", 2, 1, 2, 2, 0.05, 0.0, 0.0, -3, -3, ()))
    assert got.cells.reshape(2, 2).tolist() == [[base.cells[15], -1], [-1, -1]]


def test_every_map_is_acknowledged_and_changes_apply_to_their_base():
    maps = MapAssembler("s")
    first, ack = maps.accept(whole(3))
    assert first.step == 3 and ack == wire.MapAck("s", 3)
    second, ack = maps.accept(wire.MapChanges("s", 5, 3, 6, 4, 0.05, 0.0, 0.0, 0, 0,
                                              (patch(5, 3, 1, 1, [100]),)))
    assert ack == wire.MapAck("s", 5)
    assert second.cells[-1] == 100 and second.cells[:-1].tolist() == first.cells[:-1].tolist()


def test_changes_on_a_base_not_held_ask_for_a_whole_map():
    maps = MapAssembler("s")
    got, ack = maps.accept(wire.MapChanges("s", 5, 3, 6, 4, 0.05, 0.0, 0.0, 0, 0, ()))
    assert got is None and ack == wire.MapAck("s", 5, whole_requested=True) and maps.gaps == 1
    got, ack = maps.accept(whole(6))
    assert got.step == 6 and not ack.whole_requested


def test_only_the_newest_maps_are_kept_as_bases():
    maps = MapAssembler("s")
    for step in range(KEPT + 2):
        maps.accept(whole(step))
    assert sorted(maps.maps) == list(range(2, KEPT + 2))
