"""Meshes the two gmsh benchmark volumes, structured hexahedra about the z axis, and writes each
as zlib-compressed XML VTU with meshio's writer (float32 positions, as cylacc stores them):

  gmsh_annulus.vtu        a full annulus, r in [0.1, 0.3], z in [0, 0.25]: four transfinite
                          quarter rings, recombined into quadrilaterals (radial cells graded
                          towards both walls), extruded along z in layers.
  gmsh_blade_passage.vtu  one passage between two blades of a seven-bladed inducer: an annular
                          sector of 2π/7, r in [0.12, 0.3], transfinite and recombined, extruded
                          along z by 0.3 while turning 75° about the axis (gmsh's twist), so
                          its walls are helicoids.

  python make_gmsh_meshes.py OUT_DIR [--scale S] [--suffix TEXT]

--scale multiplies the cell counts along each direction (1: the committed meshes); --suffix is
added to the file names' stems.
"""
import argparse
import math
import os

import gmsh
import meshio
import numpy as np


def ring_quarter_surfaces(r_in, r_out, n_theta, n_r, grading):
    """Four quarter-ring surfaces of the annulus in the z = 0 plane, transfinite and recombined."""
    geo = gmsh.model.geo
    centre = geo.addPoint(0, 0, 0)
    angles = [k * math.pi / 2 for k in range(4)]
    inner = [geo.addPoint(r_in * math.cos(a), r_in * math.sin(a), 0) for a in angles]
    outer = [geo.addPoint(r_out * math.cos(a), r_out * math.sin(a), 0) for a in angles]
    radial = [geo.addLine(inner[k], outer[k]) for k in range(4)]
    inner_arcs = [geo.addCircleArc(inner[k], centre, inner[(k + 1) % 4]) for k in range(4)]
    outer_arcs = [geo.addCircleArc(outer[k], centre, outer[(k + 1) % 4]) for k in range(4)]
    surfaces = []
    for k in range(4):
        loop = geo.addCurveLoop([radial[k], outer_arcs[k], -radial[(k + 1) % 4], -inner_arcs[k]])
        surfaces.append(geo.addPlaneSurface([loop]))
    mesh = geo.mesh  # the geo kernel's constraints survive the synchronize after the extrusion
    for line in radial:
        mesh.setTransfiniteCurve(line, n_r + 1, "Bump", grading)
    for arc in inner_arcs + outer_arcs:
        mesh.setTransfiniteCurve(arc, n_theta // 4 + 1)
    for s in surfaces:
        mesh.setTransfiniteSurface(s)
        mesh.setRecombine(2, s)
    return surfaces


def sector_surface(r_in, r_out, pitch, n_theta, n_r):
    """The annular sector θ in [0, pitch] of the z = 0 plane, transfinite and recombined."""
    geo = gmsh.model.geo
    centre = geo.addPoint(0, 0, 0)
    corners = [(r_in, 0.0), (r_out, 0.0), (r_out, pitch), (r_in, pitch)]
    p = [geo.addPoint(r * math.cos(t), r * math.sin(t), 0) for r, t in corners]
    lines = [geo.addLine(p[0], p[1]), geo.addCircleArc(p[1], centre, p[2]),
             geo.addLine(p[2], p[3]), geo.addCircleArc(p[3], centre, p[0])]
    surface = geo.addPlaneSurface([geo.addCurveLoop(lines)])
    mesh = geo.mesh  # the geo kernel's constraints survive the synchronize after the extrusion
    for k, line in enumerate(lines):
        mesh.setTransfiniteCurve(line, (n_r if k % 2 == 0 else n_theta) + 1)
    mesh.setTransfiniteSurface(surface)
    mesh.setRecombine(2, surface)
    return surface


def volumes_of(extruded):
    return [tag for dim, tag in extruded if dim == 3]


def write_hexahedra(path):
    """Writes the mesh's hexahedra (gmsh type 5; VTK's vertex order is gmsh's) as zlib VTU."""
    node_tags, coords, _ = gmsh.model.mesh.getNodes()
    index = np.zeros(int(node_tags.max()) + 1, dtype=np.int64)
    index[node_tags.astype(np.int64)] = np.arange(len(node_tags))
    _, hex_nodes = gmsh.model.mesh.getElementsByType(5)
    cells = index[hex_nodes.astype(np.int64)].reshape(-1, 8)
    used = np.unique(cells)
    renumber = np.full(len(node_tags), -1, dtype=np.int64)
    renumber[used] = np.arange(len(used))
    points = coords.reshape(-1, 3)[used].astype(np.float32)
    meshio.write(path, meshio.Mesh(points, [("hexahedron", renumber[cells])]), binary=True, compression="zlib")
    print(f"wrote {path}: {len(cells)} hexahedra, {len(points)} vertices")


def make_annulus(out_dir, scale, suffix):
    gmsh.model.add("annulus")
    n_theta, n_r, n_z = 4 * round(64 * scale), round(20 * scale), round(24 * scale)
    surfaces = ring_quarter_surfaces(0.1, 0.3, n_theta, n_r, 0.2)
    gmsh.model.geo.extrude([(2, s) for s in surfaces], 0, 0, 0.25, [n_z], recombine=True)
    gmsh.model.geo.synchronize()
    gmsh.model.mesh.generate(3)
    write_hexahedra(os.path.join(out_dir, f"gmsh_annulus{suffix}.vtu"))


def make_blade_passage(out_dir, scale, suffix):
    gmsh.model.add("blade_passage")
    n_theta, n_r, n_z = round(40 * scale), round(32 * scale), round(72 * scale)
    surface = sector_surface(0.12, 0.3, 2 * math.pi / 7, n_theta, n_r)
    gmsh.model.geo.twist([(2, surface)], 0, 0, 0, 0, 0, 0.3, 0, 0, 1, math.radians(75), [n_z], recombine=True)
    gmsh.model.geo.synchronize()
    gmsh.model.mesh.generate(3)
    write_hexahedra(os.path.join(out_dir, f"gmsh_blade_passage{suffix}.vtu"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("--scale", type=float, default=1.0)
    parser.add_argument("--suffix", default="")
    args = parser.parse_args()
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    try:
        make_annulus(args.out_dir, args.scale, args.suffix)
        make_blade_passage(args.out_dir, args.scale, args.suffix)
    finally:
        gmsh.finalize()


if __name__ == "__main__":
    main()
