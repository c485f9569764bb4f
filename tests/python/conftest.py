"""Shared fixtures of the Python suite: the tools of the build tree and small archives baked once
(``python conftest.py`` bakes them; ctest runs that first)."""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import numpy as np

BUILD = Path(os.environ.get("CYLACC_BUILD_DIR", Path(__file__).resolve().parents[2] / "build"))
DATA = Path(os.environ.get("CYLACC_TEST_DATA", BUILD / "tests" / "python" / "data"))
TOOLS = {"bake": BUILD / "preprocess" / "cylacc-bake", "validate": BUILD / "preprocess" / "cylacc-validate",
         "render": BUILD / "runtime" / "cylacc-render", "probe": BUILD / "runtime" / "cylacc-probe"}
ROTOR = DATA / "rotor.cylacc"  # synthetic rotor, 1% of the paper's cells, frames 0-3, all structures
# OpenFOAM's foamToVTK output with cell data p and U only (tests/mesh/data/make_openfoam_cavity_cells.sh)
CAVITY_VTU = Path(__file__).resolve().parents[1] / "mesh" / "data" / "openfoam_cavity_cells.vtu"
CAVITY = DATA / "cavity.cylacc"


def bake_archives() -> None:
    DATA.mkdir(parents=True, exist_ok=True)
    if not ROTOR.exists():
        subprocess.run([str(TOOLS["bake"]), "synthetic:rotor:0.01", "-o", str(ROTOR), "--frames", "0-3", "--quiet"],
                       check=True)
    if not CAVITY.exists():
        subprocess.run([str(TOOLS["bake"]), str(CAVITY_VTU), "-o", str(CAVITY), "--quiet"], check=True)


def run_tool(tool: str, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run([str(TOOLS[tool]), *map(str, args)], capture_output=True, text=True, check=check)


def radial_line(n: int = 400, z: float = 0.036, angle: float = 0.3) -> np.ndarray:
    r = np.linspace(0.0, 0.2, n)
    return np.column_stack([r * np.cos(angle), r * np.sin(angle), np.full(n, z)])


try:
    import pytest

    @pytest.fixture(scope="session")
    def rotor_path() -> Path:
        bake_archives()
        return ROTOR

    @pytest.fixture(scope="session")
    def rotor(rotor_path):
        import cylacc

        return cylacc.open(rotor_path)

    @pytest.fixture(scope="session")
    def cavity():
        import cylacc

        bake_archives()
        return cylacc.open(CAVITY)
except ImportError:  # run as a script without pytest
    pass

if __name__ == "__main__":
    bake_archives()
