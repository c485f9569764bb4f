"""Archive.probe against cylacc-probe (bit for bit) and against the trilinear interpolation of
the located cell's corner values; cylacc-probe's errors for bad points."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROTOR, radial_line, run_tool


def test_probe_equals_cylacc_probe_bit_for_bit(rotor, tmp_path):
    points = radial_line(1000)
    np.save(tmp_path / "line.npy", points)
    for frames in ("2", "0,3"):
        for interpolation in ("trilinear", "idw"):
            out = tmp_path / "values.npy"
            run_tool("probe", ROTOR, tmp_path / "line.npy", "-o", out, "--fields", "pressure,velocity",
                     "--frames", frames, "--interpolation", interpolation, "--quiet")
            table = np.load(out)
            found = rotor.locate(points)
            np.testing.assert_array_equal(table["cell"], found.cells)
            np.testing.assert_array_equal(table["found"], found.cells >= 0)
            assert 0 < table["found"].sum() < len(points)
            for frame in map(int, frames.split(",")):
                values = rotor.probe(points, ["pressure", "velocity"], frame=frame, interpolation=interpolation)
                suffix = f"@{frame}" if "," in frames else ""
                for k, name in enumerate(("pressure", "velocity")):
                    column = table[name + suffix]
                    assert np.array_equal(column, values[:, k], equal_nan=True), (name, frame, interpolation)
                    assert column.tobytes() == values[:, k].tobytes()


def test_cylacc_probe_csv_reads_back_the_same_doubles(rotor, tmp_path):
    points = radial_line(300, angle=1.1)
    with open(tmp_path / "line.csv", "w") as f:
        f.write("x,y,z\n")
        for p in points:
            f.write(",".join(repr(float(c)) for c in p) + "\n")
    run_tool("probe", ROTOR, tmp_path / "line.csv", "-o", tmp_path / "out.csv", "--fields", "pressure", "--quiet")
    table = np.genfromtxt(tmp_path / "out.csv", delimiter=",", names=True)
    values = rotor.probe(points, "pressure")
    assert np.array_equal(table["pressure"], values, equal_nan=True)
    np.testing.assert_array_equal(table["cell"], rotor.locate(points).cells)


def test_probe_is_the_trilinear_interpolation_of_the_cell_corners(rotor):
    points = radial_line(500, angle=2.0)
    found = rotor.locate(points)
    values = rotor.probe(points, "pressure", frame=1)
    inside = found.cells >= 0
    assert inside.sum() > 50 and np.isnan(values[~inside]).all()
    corner_values = rotor.field("pressure", 1)[rotor.hexahedra[found.cells[inside]]].astype(np.float64)
    u, v, w = (np.clip(found.uvw[inside, k].astype(np.float64), 0, 1) for k in range(3))
    n = np.stack([(1 - u) * (1 - v) * (1 - w), u * (1 - v) * (1 - w), u * v * (1 - w), (1 - u) * v * (1 - w),
                  (1 - u) * (1 - v) * w, u * (1 - v) * w, u * v * w, (1 - u) * v * w], axis=1)
    np.testing.assert_allclose(values[inside], (n * corner_values).sum(axis=1), rtol=1e-12)
    assert rotor.probe(points, ("pressure", "velocity")).shape == (500, 2)


def test_cylacc_probe_refuses_bad_points_with_one_line(tmp_path):
    cases = {
        "short.csv": "x,y,z\n0.1,0.0,0.03\n0.1,0.0\n",
        "nan.csv": "0.1,nan,0.03\n",
        "words.csv": "x,y,z\n0.1,zero,0.03\n",
    }
    for name, text in cases.items():
        (tmp_path / name).write_text(text)
    np.save(tmp_path / "shape.npy", np.zeros((5, 2)))
    np.save(tmp_path / "ints.npy", np.zeros((5, 3), dtype=np.int32))
    np.save(tmp_path / "inf.npy", np.array([[0.0, 0.0, np.inf]]))
    (tmp_path / "points.txt").write_text("0,0,0\n")
    expected = {"short.csv": "line 3", "nan.csv": "not a finite number", "words.csv": "line 2",
                "shape.npy": "shape (N, 3)", "ints.npy": "float64 or float32", "inf.npy": "point 0",
                "points.txt": ".csv or .npy"}
    for name, needle in expected.items():
        result = run_tool("probe", ROTOR, tmp_path / name, "-o", tmp_path / "o.csv", check=False)
        assert result.returncode == 1, (name, result.stderr)
        lines = result.stderr.strip().splitlines()
        assert len(lines) == 1 and needle in lines[0] and name in lines[0], (name, result.stderr)
        assert not (tmp_path / "o.csv").exists()


def test_cylacc_probe_names_the_fields_and_frames_an_archive_holds(tmp_path):
    np.save(tmp_path / "p.npy", radial_line(10))
    result = run_tool("probe", ROTOR, tmp_path / "p.npy", "-o", tmp_path / "o.csv", "--fields", "temperature",
                      check=False)
    assert result.returncode == 1 and "temperature" in result.stderr and "pressure" in result.stderr
    result = run_tool("probe", ROTOR, tmp_path / "p.npy", "-o", tmp_path / "o.csv", "--frames", "9", check=False)
    assert result.returncode == 1 and "frame 9" in result.stderr and "frames 0, 1, 2, 3" in result.stderr, result.stderr
    run_tool("probe", ROTOR, tmp_path / "p.npy", "-o", tmp_path / "o.csv", "--frames", "all", "--quiet")
    header = (tmp_path / "o.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["x", "y", "z", "cell", "found"] and "velocity@3" in header and len(header) == 13
