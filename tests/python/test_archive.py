"""cylacc.open: what an archive exposes, zero-copy views of the mapping, hostile files."""
from __future__ import annotations

import numpy as np
import pytest

import cylacc
from conftest import ROTOR


def test_open_exposes_structures_fields_frames_axis_frame_and_statistics(rotor):
    assert rotor.structures == ["cart-grid", "cyl-grid", "cart-bvh", "cyl-bvh"]
    assert rotor.fields == {"pressure": [0, 1, 2, 3], "velocity": [0, 1, 2, 3]}
    assert all(f["mapped"] for f in rotor.frames["pressure"])
    np.testing.assert_array_equal(rotor.axis_frame["e3"], [0.0, 0.0, 1.0])
    stats = rotor.statistics
    assert stats["cells"] == rotor.cell_count == len(rotor.hexahedra) == 21560
    assert stats["vertices"] == rotor.vertex_count == len(rotor.positions)
    assert stats["file_size"] == ROTOR.stat().st_size
    assert set(stats["structures"]) == set(rotor.structures)
    assert "Memory-maps" in cylacc.open.__doc__ and "Archive" in cylacc.open.__doc__


def _inside_mapping(archive, array: np.ndarray) -> bool:
    base, size = archive._core.mapping()
    start = array.__array_interface__["data"][0]
    return base <= start and start + array.nbytes <= base + size


def test_views_are_read_only_views_of_the_mapped_sections(rotor):
    raw = np.fromfile(ROTOR, dtype=np.uint8)
    base, size = rotor._core.mapping()
    assert size == raw.size
    for view in (rotor.positions, rotor.hexahedra, rotor.field("pressure", 2)):
        assert _inside_mapping(rotor, view), "the view must point into the mapped file, not a copy"
        assert not view.flags.writeable and not view.flags.owndata
        with pytest.raises(ValueError):
            view.setflags(write=True)
        with pytest.raises(ValueError):
            view[0] = 0
        offset = view.__array_interface__["data"][0] - base
        np.testing.assert_array_equal(raw[offset:offset + view.nbytes].view(view.dtype).reshape(view.shape), view)
    assert rotor.positions.dtype == np.float32 and rotor.hexahedra.dtype == np.uint32
    assert rotor.hexahedra.max() < rotor.vertex_count


def test_views_keep_the_archive_alive():
    view = cylacc.open(ROTOR).field("velocity", 1)
    import gc

    gc.collect()
    assert np.isfinite(view).all() and view.size > 0


def test_hostile_archives_raise_the_tools_message_without_crashing(tmp_path):
    raw = ROTOR.read_bytes()
    cases = {
        "empty.cylacc": b"",
        "garbage.cylacc": bytes(range(256)) * 64,
        "truncated.cylacc": raw[: len(raw) // 3],
        "flipped.cylacc": raw[:200000] + bytes([raw[200000] ^ 0xFF]) + raw[200001:],
        "header.cylacc": raw[:40] + b"\xff" * 24 + raw[64:],
    }
    for name, data in cases.items():
        path = tmp_path / name
        path.write_bytes(data)
        with pytest.raises(cylacc.Error) as error:
            cylacc.open(path)
        message = str(error.value)
        assert str(path) in message and "\n" not in message, message
    with pytest.raises(cylacc.Error, match="missing.cylacc"):
        cylacc.open(tmp_path / "missing.cylacc")
