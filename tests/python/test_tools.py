"""bake, validate and render from Python, against the tools."""
from __future__ import annotations

import json

import numpy as np
import pytest

import cylacc
from conftest import ROTOR, run_tool


def test_bake_returns_the_report_and_validate_passes_with_the_oracles(tmp_path):
    out = tmp_path / "inlet.cylacc"
    report = cylacc.bake("synthetic:inlet:0.01", out, structures=["cyl-bvh", "cart-grid"], fields="pressure",
                         frames="0", leaf_size=4)
    assert report["cells"] > 0 and out.exists()
    archive = cylacc.open(out)
    assert archive.structures == ["cart-grid", "cyl-bvh"] and archive.fields == {"pressure": [0]}
    result = cylacc.validate(out, exact=True, oracle=2000)
    assert result["ok"] is True
    tool = json.loads(run_tool("validate", out, "--json").stdout)
    assert tool["ok"] is True and tool["summary"] == cylacc.validate(out)["summary"]


def test_bake_and_render_refuse_bad_options_with_the_tools_messages(rotor, tmp_path):
    with pytest.raises(cylacc.UsageError, match="unknown option --leafsize"):
        cylacc.bake("synthetic:rotor:0.01", tmp_path / "x.cylacc", leafsize=4)
    with pytest.raises(cylacc.Error, match="--leaf-size"):
        cylacc.bake("synthetic:rotor:0.01", tmp_path / "x.cylacc", leaf_size=0)
    with pytest.raises(cylacc.Error, match="synthetic:propeller"):
        cylacc.bake("synthetic:propeller", tmp_path / "x.cylacc")
    with pytest.raises(cylacc.Error, match="--step"):
        rotor.render(device="cpu", step=-1.0)
    with pytest.raises(cylacc.UsageError, match="--png"):
        rotor.render(png="x.png")
    with pytest.raises(cylacc.Error, match="no field 'temperature'"):
        rotor.render(device="cpu", field="temperature")
    assert not (tmp_path / "x.cylacc").exists()


def test_render_returns_the_image_and_the_statistics_cylacc_render_reports(rotor, tmp_path):
    options = dict(device="cpu", size=(48, 32), structure="cyl-grid", field="velocity", frame=2,
                   camera="azimuth=10:elevation=40", tf="inferno", threads=2)
    image, stats = rotor.render(**options)
    assert image.shape == (32, 48, 4) and image.dtype == np.float32
    assert image[..., 3].max() > 0.05 and np.isfinite(image).all()
    run_tool("render", ROTOR, "-o", tmp_path / "r.exr", "--json", tmp_path / "r.json", "--device", "cpu",
             "--size", "48x32", "--structure", "cyl-grid", "--field", "velocity", "--frame", "2",
             "--camera", "azimuth=10:elevation=40", "--tf", "inferno", "--threads", "2")
    tool = json.loads((tmp_path / "r.json").read_text())
    assert stats["counters"] == tool["counters"] and stats["counters"]["samples_found"] > 0
    for key in ("structure", "field", "frame", "size", "step", "range", "camera", "device"):
        assert stats[key] == tool[key], key
