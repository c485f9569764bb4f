"""cylacc from Python: point location, probes and volume rendering of hexahedral CFD meshes.

An archive (``.cylacc``, written by :func:`bake` or ``cylacc-bake``) is memory-mapped by
:func:`open`; its mesh and fields are read-only numpy views of the mapped file. Points are
located through its cylindrical or Cartesian acceleration structures on all cores, with the GIL
released::

    import numpy as np, cylacc
    cylacc.bake("synthetic:rotor:0.05", "rotor.cylacc", frames="0-3")
    rotor = cylacc.open("rotor.cylacc")
    r = np.linspace(0.0, 0.2, 200)
    line = np.column_stack([r, np.zeros_like(r), np.full_like(r, 0.036)])
    pressure = rotor.probe(line, "pressure")          # NaN outside the mesh
    image, stats = rotor.render(size=(256, 256), device="cpu")

Points are world coordinates (the mesh's own); errors raise :class:`Error` (bad input, a
``ValueError``) or :class:`UsageError` (an option the tools do not know, a ``TypeError``) with
the tools' one-line messages.
"""
from __future__ import annotations

import json
import os
from typing import Any, NamedTuple, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import Error, UsageError

__all__ = ["Archive", "Error", "Location", "UsageError", "bake", "open", "validate", "from_pyvista"]

PathLike = Union[str, "os.PathLike[str]"]


def _option_words(options: dict[str, Any]) -> list[str]:
    """Keyword arguments as the tools' command-line words: ``leaf_size=4`` → ``--leaf-size 4``,
    ``boundary=True`` → ``--boundary``, ``fields=["a", "b"]`` → ``--fields a,b``,
    ``size=(256, 128)`` → ``--size 256x128``."""
    words: list[str] = []
    for key, value in options.items():
        name = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            words.append(name)
            continue
        if key == "size" and isinstance(value, (tuple, list)):
            value = "x".join(str(int(v)) for v in value)
        elif isinstance(value, (tuple, list)):
            value = ",".join(repr(v) if isinstance(v, float) else str(v) for v in value)
        elif isinstance(value, float):
            value = repr(value)
        words += [name, str(value)]
    return words


class Location(NamedTuple):
    """What :meth:`Archive.locate` returns."""

    cells: np.ndarray  #: (n,) int32 (int64 from 2**31 cells): the cell containing each point, -1 where none does
    uvw: np.ndarray  #: (n, 3) float32: the point's parametric coordinates in its cell, NaN outside
    structure: str  #: the acceleration structure that answered


class Archive:
    """A memory-mapped ``.cylacc`` archive, checked when opened (container, checksums, content).

    Arrays are read-only views of the mapped file, no copy: :attr:`positions` (float32, the axis
    frame), :attr:`hexahedra` (uint32, VTK_HEXAHEDRON order) and :meth:`field` values.
    """

    def __init__(self, core: "_core.Archive"):
        self._core = core

    @property
    def path(self) -> str:
        """The file the archive was opened from."""
        return self._core.path

    @property
    def cell_count(self) -> int:
        return self._core.cell_count

    @property
    def vertex_count(self) -> int:
        return self._core.vertex_count

    @property
    def structures(self) -> list[str]:
        """The acceleration structures stored: ``cart-grid``, ``cyl-grid``, ``cart-bvh``, ``cyl-bvh``."""
        return self._core.structures()

    @property
    def fields(self) -> dict[str, list[int]]:
        """Each field's stored frame ids, ``{"pressure": [0, 1, 2, 3], ...}``."""
        return {f["name"]: [fr["id"] for fr in f["frames"]] for f in json.loads(self._core.fields_json())}

    @property
    def field_info(self) -> dict[str, dict[str, Any]]:
        """Each field's ``association`` (``"point"``: one value per vertex, ``"cell"``: one per cell,
        as finite-volume solvers store them) and ``components`` (1, or 3 for a vector, 6 or 9 for
        a tensor)."""
        return {f["name"]: {"association": f["association"], "components": f["components"]}
                for f in json.loads(self._core.fields_json())}

    @property
    def frames(self) -> dict[str, list[dict[str, Any]]]:
        """Each field's frames: id, time and whether the values are mapped in place (not zstd)."""
        return {f["name"]: f["frames"] for f in json.loads(self._core.fields_json())}

    @property
    def axis_frame(self) -> dict[str, np.ndarray]:
        """The axis frame positions are stored in: ``origin``, ``e1``, ``e2``, ``e3`` (``e3`` the axis)."""
        return {k: np.asarray(v) for k, v in json.loads(self._core.axis_frame_json()).items()}

    @property
    def statistics(self) -> dict[str, Any]:
        """Counts, sizes, the structures' bytes, the archive's metadata and the bake's."""
        return json.loads(self._core.statistics_json())

    @property
    def positions(self) -> np.ndarray:
        """(vertex_count, 3) float32 vertex positions in the axis frame; a read-only view of the map."""
        return self._core.positions()

    @property
    def hexahedra(self) -> np.ndarray:
        """(cell_count, 8) uint32 vertex indices, VTK_HEXAHEDRON order; a read-only view of the map."""
        return self._core.hexahedra()

    def world_positions(self) -> np.ndarray:
        """(vertex_count, 3) float64 vertex positions in world coordinates (a new array)."""
        f = self.axis_frame
        p = self.positions.astype(np.float64)
        return f["origin"] + p[:, :1] * f["e1"] + p[:, 1:2] * f["e2"] + p[:, 2:] * f["e3"]

    def field(self, name: str, frame: Optional[int] = None) -> np.ndarray:
        """Float32 values of field ``name`` at ``frame`` (default: its first) as stored: (n,) for a
        scalar, (n, components) for a vector or tensor, n the vertex count of a point field or the
        cell count of a cell field (``field_info``); a read-only view of the map (a
        zstd-compressed frame is decoded once and kept)."""
        if frame is None:
            frame = self.fields.get(name, [0])[0]
        return self._core.field_values(name, frame)

    def locate(self, points: np.ndarray, structure: Optional[str] = None, hint: bool = True,
               threads: int = 0) -> Location:
        """The cell containing each point and its parametric coordinates there.

        ``points`` is an (n, 3) array of world coordinates. ``structure`` names the acceleration
        structure (default: the best stored, cyl-bvh first); with ``hint`` each point first walks
        from the previous point's cell across the stored cell neighbours, which makes lines,
        planes and particle tracks cheap. Runs on ``threads`` threads (0: all) without the GIL.
        Returns ``Location(cells, uvw, structure)``, cells -1 and uvw NaN outside the mesh. In a
        periodic archive (``statistics["periodic_copies"]`` = N > 1) a point in copy k of stored
        cell c gets cell k·M + c (M the stored cells): its id in the wheel replicated copy after
        copy, as ``cylacc-probe`` writes it.
        """
        cells, uvw, used = self._core.locate(_points(points), structure, hint, threads)
        return Location(cells, uvw, used)

    def probe(self, points: np.ndarray, field: Union[str, Sequence[str]], frame: int = 0,
              interpolation: str = "trilinear", structure: Optional[str] = None, hint: bool = True,
              threads: int = 0) -> np.ndarray:
        """Values of ``field`` at world ``points`` (n, 3): float64 (n,) for one field name, (n, k)
        for a sequence of k names (``("U:x", "U:y", "U:z")`` gives vectors). NaN outside the mesh.

        A name is a field or ``NAME:PART`` of a vector (``magnitude``, ``x``, ``y``, ``z``, and
        ``radial``, ``tangential``, ``axial`` in the archive's axis frame) or tensor (``xx`` ...
        ``zz``). ``interpolation`` is ``"trilinear"`` (at the predicate's (u, v, w)) or ``"idw"``
        (the paper's inverse distance weights), a cell field averaged to the vertices first as
        ParaView's Cell Data to Point Data does, or ``"constant"``: a cell field's value in the
        found cell. Equal bit for bit to ``cylacc-probe``'s values.
        """
        names = [field] if isinstance(field, str) else list(field)
        values, _ = self._core.probe(_points(points), names, frame, interpolation, structure, hint, threads)
        return values[:, 0] if isinstance(field, str) else values

    def render(self, **options: Any) -> tuple[np.ndarray, dict[str, Any]]:
        """Ray-casts the archive into an (H, W, 4) float32 RGBA array (linear, row 0 on top) and
        returns it with the render's statistics, as ``cylacc-render --json`` writes them
        (schemas/render-report.schema.json: counters, timings, what was rendered).

        Takes ``cylacc-render``'s options as keywords: ``device="cpu"`` (or ``"gpu"``, the
        default), ``size=(W, H)``, ``structure``, ``field``, ``frame``, ``step``,
        ``camera="azimuth=30:elevation=25"``, ``tf="viridis"``, ``range=(lo, hi)``,
        ``interpolation``, ``no_early_termination=True``, ``no_coherence=True``, ``gpu``,
        ``validation``, ``threads``. Run ``cylacc-render --help`` for what each does.
        """
        image, stats = _core.render(self._core, [self.path] + _option_words(options))
        return image, json.loads(stats)

    def to_pyvista(self, frame: Optional[int] = None) -> Any:
        """The mesh as a ``pyvista.UnstructuredGrid`` in world coordinates, every field at
        ``frame`` (default: each field's first) as point data. Needs pyvista."""
        from ._pyvista import archive_to_pyvista

        return archive_to_pyvista(self, frame)

    def __repr__(self) -> str:
        return (f"<cylacc.Archive {self.path!r}: {self.cell_count} hexahedra, "
                f"structures {', '.join(self.structures)}, fields {', '.join(self.fields)}>")


def _points(points: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(points, dtype=np.float64)
    if a.ndim != 2 or a.shape[1] != 3:
        raise Error(f"points: expected an array of shape (n, 3), got shape {a.shape}")
    return a


def open(path: PathLike) -> Archive:  # noqa: A001 - cylacc.open, like io.open
    """Memory-maps the ``.cylacc`` archive at ``path`` and checks it (container, section checksums,
    content), as ``cylacc-render`` does before it renders. Raises :class:`Error` naming the file
    and the first problem of a damaged or hostile archive.

    The returned :class:`Archive` exposes the mesh and fields as read-only numpy views of the
    mapping, and :meth:`Archive.locate`, :meth:`Archive.probe` and :meth:`Archive.render`.
    """
    return Archive(_core.Archive.open(os.fspath(path)))


def bake(input: str, output: PathLike, quiet: bool = True, **options: Any) -> dict[str, Any]:  # noqa: A002
    """Bakes a mesh (``.vtk``, ``.vtu``, ``.pvd`` or ``synthetic:PART[:SCALE]``) into the archive
    ``output`` and returns the bake report (``cylacc-bake --json``).

    Takes ``cylacc-bake``'s options as keywords: ``structures="cyl-bvh,cart-grid"`` (or a list,
    default all four), ``fields``, ``frames="0-3"``, ``lambda1``, ``lambda2``, ``leaf_size``,
    ``axis=(ox, oy, oz, dx, dy, dz)``, ``boundary=True``, ``no_neighbours=True``,
    ``skip_non_hex=True``, ``positions="two-float"`` (every cell in double; or ``"float32"``; default
    ``"auto"``: two-float where float32 cannot resolve the cells, only those and their neighbours
    located in double), ``threads``, ``scene="pump.json"``. ``quiet=False``
    shows progress.
    """
    words = [input, "-o", os.fspath(output), "--json"] + _option_words(dict(options, quiet=quiet))
    return json.loads(_core.bake(words))


def validate(path: PathLike, exact: bool = False, oracle: int = 0, structure: Optional[str] = None,
             seed: int = 0x5EED, threads: int = 0) -> dict[str, Any]:
    """Checks an archive from the bytes up as ``cylacc-validate`` does and returns its report
    (schemas/validate-report.schema.json; ``report["ok"]`` says whether it passed).
    ``exact`` checks the stored bounds against CGAL; ``oracle`` locates that many points through
    every structure (or only ``structure``) and compares them with the Embree oracles."""
    return json.loads(_core.validate(os.fspath(path), exact, oracle, structure, seed, threads))


def from_pyvista(grid: Any, output: PathLike, name: str = "pyvista", quiet: bool = True,
                 **options: Any) -> Archive:
    """Bakes a ``pyvista.UnstructuredGrid`` (or any pyvista dataset that casts to one) of
    hexahedra into the archive ``output``, with no mesh file in between, and opens it.

    Point data become fields (a 3-component array ``v`` becomes ``v_x``, ``v_y``, ``v_z``); cell
    data are averaged to the points first (pyvista's ``cell_data_to_point_data``), as cylacc's
    fields are per vertex. ``options`` are :func:`bake`'s.
    """
    from ._pyvista import pyvista_to_arrays

    vertices, cells, names, values = pyvista_to_arrays(grid)
    words = ["-o", os.fspath(output)] + _option_words(dict(options, quiet=quiet))
    _core.bake_arrays(name, vertices, cells, names, values, words)
    return open(output)
