"""The README's Python examples run as written."""
from __future__ import annotations

import os
import re
from pathlib import Path

README = Path(__file__).resolve().parents[2] / "README.md"


def test_readme_python_examples_run(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), re.S)
    assert len(blocks) >= 2
    monkeypatch.chdir(tmp_path)
    os.environ.setdefault("MPLBACKEND", "Agg")
    for block in blocks:
        exec(compile(block, str(README), "exec"), {"__name__": "readme"})
    assert Path("rotor.cylacc").exists()
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return
    assert Path("rotor_pressure.png").stat().st_size > 1000
