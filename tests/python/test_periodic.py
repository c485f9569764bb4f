"""A folded blade passage from Python: Archive.locate and probe fold as cylacc-probe does (bit for
bit), name wheel cells k·M + c, and find the points the whole rotor finds, which the passage is
one pitch of (tests/synthetic/pump_passage_test.cpp)."""
from __future__ import annotations

import numpy as np

import cylacc
from conftest import DATA, ROTOR, bake_archives, run_tool


def test_folded_passage_locates_and_probes_the_whole_rotor(tmp_path):
    bake_archives()
    passage_path = DATA / "rotor-passage.cylacc"
    if not passage_path.exists():
        run_tool("bake", "synthetic:rotor-passage:0.01", "-o", passage_path, "--frames", "0-3", "--quiet")
    passage, rotor = cylacc.open(passage_path), cylacc.open(ROTOR)
    assert passage.statistics["periodic_copies"] == 7
    assert rotor.statistics["periodic_copies"] == 1
    cells = passage.statistics["cells"]
    assert 7 * cells == rotor.statistics["cells"]

    rng = np.random.default_rng(7)
    r, theta, z = rng.uniform(0.03, 0.2, 20000), rng.uniform(0, 2 * np.pi, 20000), rng.uniform(0, 0.075, 20000)
    points = np.column_stack([r * np.cos(theta), r * np.sin(theta), z])
    folded, whole = passage.locate(points), rotor.locate(points)
    found = folded.cells >= 0
    # the same points are inside the wheel; every copy is reached; ids name wheel cells
    assert np.array_equal(found, whole.cells >= 0)
    assert 0.3 * len(points) < found.sum() < len(points)
    copies = folded.cells[found] // cells
    assert set(copies.tolist()) == set(range(7))
    assert folded.cells.max() < 7 * cells

    values = passage.probe(points, ["pressure", "velocity"], frame=2)
    expected = rotor.probe(points, ["pressure", "velocity"], frame=2)
    assert np.array_equal(np.isnan(values), np.isnan(expected))
    # In copy 0 the passage's nodes are the rotor's own, with the same values: the same field there.
    # (Elsewhere the folded wheel repeats the passage's values, while the synthetic rotor's flow
    # differs from pitch to pitch where the diffuser's vanes stand still.)
    copy0 = found & (folded.cells < cells)
    # The two archives store positions in frames turned apart, rounded to float32 each way, and a
    # probe interpolates at the float predicate's (u, v, w): in the 30 µm wall cells that moves
    # (u, v, w) by up to ~3e-4, hence the tolerance.
    assert copy0.sum() > 1000
    np.testing.assert_allclose(values[copy0], expected[copy0], rtol=1e-3)
    assert np.isfinite(values[found]).all()

    np.save(tmp_path / "points.npy", points)
    run_tool("probe", passage_path, tmp_path / "points.npy", "-o", tmp_path / "out.npy", "--fields", "pressure",
             "--frames", "2", "--quiet")
    table = np.load(tmp_path / "out.npy")
    np.testing.assert_array_equal(table["cell"], folded.cells)
    assert table["pressure"].tobytes() == values[:, 0].tobytes()
