"""Reads real archives with the parser that the Kaitai Struct compiler generates from
schemas/cylacc.ksy and checks, for every header and table field:
  - its position and size in the .ksy parse equal the row of schemas/ARCHIVE.md;
  - its value equals what the C++ reader reports (archive_dump's NAME.cylacc.json);
for every section, that the body the .ksy locates has the bytes the C++ reader maps (crc32) and
that every record the .ksy parses from it (structures, boxes, fields, mesh, boundary surface,
JSON texts) equals the C++ reader's (NAME.cylacc.records.json), field for field at the places
the spec's record tables give; that the .ksy's section kinds are the spec's registry; and that
the C++ validation report conforms to schemas/validate-report.schema.json.

Besides archive_dump's samples, it bakes real archives of the synthetic pump with cylacc-bake
(every section kind a bake writes, cold and GPU sections, the boundary surface).

usage: ksy_parse_test.py --node NODE --source-dir DIR --dump-exe EXE --bake-exe EXE --work-dir DIR
"""
import json
import math
import pathlib
import subprocess
import sys
import zlib

import jsonschema
import numpy

from ksy_support import Failures, bake, compile_parser, parse, spec_fields, spec_rows, test_arguments

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "bounds"))
from wall_sector import write_wall_sector  # noqa: E402

result = Failures("ksy_parse_test")
check = result.check

# The record table of each record section kind, by the .ksy's kind name; None: u32 or f32 values.
RECORD_TABLES = {
    "positions": "Position", "hexes": "Hex", "cell_neighbours": "CellNeighbours", "periodic_turns": "PeriodicTurn",
    "position_residuals": "PositionResidual", "double_cells": None, "cell_aabbs": "CellAabb", "cell_cyl_boxes": "CellCylBox",
    "field_values": None,
    "field_tuples": None,
    "cart_grid_header": "GridHeader", "cart_grid_top_cells": "GridTopCell", "cart_grid_leaf_ranges": "GridLeaf",
    "cart_grid_refs": None,
    "cyl_grid_header": "GridHeader", "cyl_grid_top_cells": "GridTopCell", "cyl_grid_leaf_ranges": "GridLeaf",
    "cyl_grid_refs": None,
    "cart_bvh_header": "BvhHeader", "cart_bvh_nodes": "BvhNode", "cart_bvh_leaf_refs": None,
    "cyl_bvh_header": "BvhHeader", "cyl_bvh_nodes": "BvhNode", "cyl_bvh_leaf_refs": None,
}
JSON_KINDS = {"metadata", "field_names", "field_tuple_names", "bake_metadata"}


def ksy_positions(obj, fields):
    """{field: (start, end)} from the debug-mode parse."""
    return {f: (obj._debug[f]["start"], obj._debug[f]["end"]) for f in fields}


def as_value(v):
    """Kaitai values in the form archive_dump writes them."""
    if isinstance(v, bytes):
        return list(v)
    if hasattr(v, "x") and hasattr(v, "y") and hasattr(v, "z"):
        return [v.x, v.y, v.z]
    if hasattr(v, "value"):  # enums
        return int(v.value)
    return v


def same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    return a == b


def first_difference(a, b):
    for k, (x, y) in enumerate(zip(a, b)):
        if not same(x, y):
            return "record %d: .ksy %r, C++ %r" % (k, x, y)
    return "%d records vs %d" % (len(a), len(b))


def check_records(what, kind, entry, content, cxx, tables):
    """The records of one section against the C++ reader's; returns whether they were compared."""
    if kind in JSON_KINDS:
        check(content.text == cxx, "%s: .ksy text differs from the C++ reader's" % what)
        return True
    if kind == "boundary_surface":
        h = content.header
        ksy = {"header": [h.vertex_count, h.triangle_count, h.quad_count, h.reserved],
               "positions": [as_value(p) for p in content.positions], "mesh_vertex": list(content.mesh_vertex),
               "triangles": [list(t.vertices) for t in content.triangles]}
        check(cxx is not None and all(same(ksy[k], cxx[k]) for k in ksy), "%s: boundary surface differs" % what)
        return cxx is not None
    if kind not in RECORD_TABLES:
        check(isinstance(content, bytes) and cxx is None, "%s: unknown kind parsed as records" % what)
        return False
    table = RECORD_TABLES[kind]
    records = content.records
    check(len(records) == entry.count, "%s: .ksy reads %d records of %d" % (what, len(records), entry.count))
    if table is None:
        rows = list(records)
    else:
        fields = tables[table]
        rows = [[as_value(getattr(r, f)) for f in fields] for r in records]
        # Field places in the decoded bytes: record k's field at k · stride + its offset.
        for k in sorted({0, len(records) - 1}) if records else []:
            pos = ksy_positions(records[k], fields)
            for f, (offset, size) in fields.items():
                start = k * entry.stride + offset
                check(pos[f] == (start, start + size), "%s record %d.%s: .ksy reads bytes %s, the spec says [%d, %d)"
                      % (what, k, f, pos[f], start, start + size))
    check(same(rows, cxx), "%s: %s" % (what, first_difference(rows, cxx) if isinstance(cxx, list) else "no C++ records"))
    return True


def check_residual_rule(what, positions, residuals):
    """The spec's rule for position_residuals, read through the .ksy: one residual per position,
    each within half the f32 spacing at it, and some not zero (the archive stores what f32 drops)."""
    check(len(residuals) == len(positions), "%s: %d residuals for %d positions" % (what, len(residuals), len(positions)))
    hi = numpy.abs(numpy.array([[p.x, p.y, p.z] for p in positions], dtype=numpy.float32))
    lo = numpy.array([[r.x, r.y, r.z] for r in residuals], dtype=numpy.float64)
    half_spacing = 0.5 * (numpy.nextafter(hi, numpy.float32(numpy.inf)).astype(numpy.float64) - hi.astype(numpy.float64))
    check(bool(numpy.all(numpy.abs(lo) <= half_spacing)), "%s: a residual beyond half the f32 spacing" % what)
    check(bool(numpy.any(lo != 0)), "%s: every residual is zero" % what)


def check_double_cells_rule(what, hexes, residuals, words):
    """The spec's rule for double_cells, read through the .ksy: a bit per cell in ceil(cells / 32)
    words, none past the last cell, some cells in double and some not, and zero residuals at every
    corner of a cell not in the set."""
    check(len(words) == (len(hexes) + 31) // 32, "%s: %d words for %d cells" % (what, len(words), len(hexes)))
    bits = [(words[c // 32] >> (c % 32)) & 1 for c in range(len(hexes))]
    check(sum(bits) == sum(bin(w).count("1") for w in words), "%s: bits set past the last cell" % what)
    check(0 < sum(bits) < len(hexes), "%s: %d of %d cells in double, not a part" % (what, sum(bits), len(hexes)))
    zero = [r.x == 0 and r.y == 0 and r.z == 0 for r in residuals]
    float_cells = [c for c in range(len(hexes)) if not bits[c]]
    check(all(zero[v] for c in float_cells for v in hexes[c].vertices),
          "%s: a cell located in float has a nonzero residual" % what)


def check_kind_registry(module, spec_text):
    """The .ksy's section_kind enum is the spec's registry: the same ids and names."""
    ksy = {int(k.value): k.name for k in module.Cylacc.SectionKind}
    spec = {int(row[0], 16): row[1] for row in spec_rows(spec_text, "SectionKinds")}
    check(ksy == spec, ".ksy section kinds %s differ from the spec's %s" % (sorted(ksy.items()), sorted(spec.items())))
    check(set(RECORD_TABLES) | JSON_KINDS | {"boundary_surface"} == set(spec.values()),
          "the test's kinds differ from the spec's")
    return set(spec.values())


def check_fields(what, obj, rows, cxx):
    """The seq fields of a header or entry: the spec's names, places and the C++ reader's values."""
    pos = ksy_positions(obj, obj.SEQ_FIELDS)
    check(set(pos) == set(rows), "%s: .ksy fields %s differ from the spec's %s" % (what, sorted(pos), sorted(rows)))
    for field, (offset, size) in rows.items():
        if field in pos:
            check(pos[field] == (offset, offset + size),
                  "%s.%s: .ksy reads bytes %s, the spec says [%d, %d)" % (what, field, pos[field], offset, offset + size))
        value = as_value(getattr(obj, field, None))
        check(field in cxx and same(value, cxx[field]), "%s.%s: .ksy %r, C++ %r" % (what, field, value, cxx.get(field)))


def check_entry(what, e, entry_rows, c):
    """One table entry and its stored bytes; returns whether the body could be read."""
    check_fields(what, e, entry_rows, c)
    try:
        body = e.body
    except Exception as error:  # a misparsed entry points anywhere
        result.fail("%s: .ksy cannot read the body: %s" % (what, error))
        return False
    check(len(body) == c["stored_size"], "%s: body of %d bytes" % (what, len(body)))
    check(zlib.crc32(body) == c["body_crc32"], "%s: body bytes differ" % what)
    check(e.is_required == bool(c["flags"] & 1) and e.is_gpu_bindable == bool(c["flags"] & 2), "%s: flag instances" % what)
    return True


def wall_mesh(work_dir, first):
    """The wall sector of tests/bounds/wall_sector.h, as a VTK file in `work_dir`."""
    path = work_dir / ("wall-%g.vtk" % first)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_wall_sector(path, first)
    return path


def main():
    args = test_arguments(__doc__)
    src = args.source_dir
    archives = args.work_dir / "archives"

    module = compile_parser(args.node, src, args.work_dir / "generated", debug=True)
    baked = [bake(args.bake_exe, archives / "baked_rotor.cylacc", ["synthetic:rotor:0.002", "--frames", "0,1"]),
             bake(args.bake_exe, archives / "baked_inlet.cylacc",
                  ["synthetic:inlet:0.002", "--boundary", "--structures", "cyl-bvh,cart-grid", "--fields", "pressure",
                   "--frames", "0"]),
             # Cell fields and a vector (field_tuples, version 1.2): OpenFOAM's foamToVTK output.
             bake(args.bake_exe, archives / "baked_cavity.cylacc",
                  [str(src / "tests/mesh/data/openfoam_cavity_cells.vtu"), "--structures", "cart-grid"]),
             # One blade passage folded 7-fold (periodic_turns, version 1.3).
             bake(args.bake_exe, archives / "baked_passage.cylacc",
                  ["synthetic:rotor-passage:0.002", "--structures", "cyl-bvh", "--frames", "0"]),
             # Two-float positions (position_residuals, version 1.4), asked for: float32 resolves the rotor.
             bake(args.bake_exe, archives / "baked_rotor_two_float.cylacc",
                  ["synthetic:rotor:0.002", "--positions", "two-float", "--structures", "cart-bvh", "--frames", "0"]),
             # Wall cells of 1e-7 m at 0.1 m chosen two-float (double_cells, version 1.5): only the
             # cells float32 loses and their neighbours are located in double.
             bake(args.bake_exe, archives / "baked_wall_two_float.cylacc",
                  [str(wall_mesh(args.work_dir, 1e-7)), "--structures", "cyl-grid"])]
    subprocess.run([args.dump_exe, str(archives), *[str(p) for p in baked]], check=True)

    spec_text = (src / "schemas/ARCHIVE.md").read_text()
    header_rows = spec_fields(spec_text, "ArchiveHeader")
    entry_rows = spec_fields(spec_text, "SectionEntry")
    tables = {t: spec_fields(spec_text, t) for t in set(RECORD_TABLES.values()) if t}
    all_kinds = check_kind_registry(module, spec_text)
    schema = json.loads((src / "schemas/validate-report.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)

    files = sorted(archives.glob("*.cylacc"))
    check(len(files) == 3 + len(baked), "found %d archives, expected %d" % (len(files), 3 + len(baked)))
    entries_seen = 0
    kinds_compared = set()
    for path in files:
        cxx = json.loads(path.with_name(path.name + ".json").read_text())
        cxx_records = json.loads(path.with_name(path.name + ".records.json").read_text())
        check(cxx_records["scene"] or path not in baked, "%s: the C++ reader cannot open the baked archive" % path.name)
        parsed = parse(module, path.read_bytes(), debug=True)
        check_fields(path.name + " header", parsed.header, header_rows, cxx["header"])
        table = parsed.section_table
        by_kind = {e.kind.name: e for e in table if hasattr(e.kind, "name")}
        if "position_residuals" in by_kind:
            check_residual_rule(path.name, by_kind["positions"].content.records, by_kind["position_residuals"].content.records)
        if "double_cells" in by_kind:
            check_double_cells_rule(path.name, by_kind["hexes"].content.records,
                                    by_kind["position_residuals"].content.records, by_kind["double_cells"].content.records)
        check(len(table) == len(cxx["sections"]), "%s: %d entries vs %d" % (path.name, len(table), len(cxx["sections"])))
        for i, (e, c) in enumerate(zip(table, cxx["sections"])):
            entries_seen += 1
            what = "%s section %d" % (path.name, i)
            start = parsed._debug["_m_section_table"]["arr"][i]["start"]
            check(start == 256 + i * 96, "%s: entry starts at %d" % (what, start))
            if not check_entry(what, e, entry_rows, c):
                continue
            kind = e.kind.name if hasattr(e.kind, "name") else None
            try:
                content = e.content
            except Exception as error:
                result.fail("%s: .ksy cannot parse the content: %s" % (what, error))
                continue
            if check_records("%s (%s)" % (what, kind), kind, e, content, cxx_records["sections"][i], tables):
                kinds_compared.add(kind)

        report = cxx["report"]
        try:
            jsonschema.validate(report, schema, cls=jsonschema.Draft202012Validator)
        except jsonschema.ValidationError as error:
            result.fail("%s: report does not conform to the schema: %s" % (path.name, error.message))
        check(report["ok"], "%s: C++ validator rejects it" % path.name)

    # The schema must reject what it should: a finding with a malformed code.
    bad = json.loads(json.dumps(report))
    bad["findings"] = [{"code": "X1", "severity": "error", "pass": "container", "section": None, "message": "m"}]
    check(not jsonschema.Draft202012Validator(schema).is_valid(bad), "schema accepts the code 'X1'")

    check(entries_seen >= 10, "only %d entries compared" % entries_seen)
    check(kinds_compared == all_kinds, "records of %s never compared" % sorted(all_kinds - kinds_compared))
    return result.finish("%d archives, %d entries, %d kinds' records" % (len(files), entries_seen, len(kinds_compared)))


if __name__ == "__main__":
    sys.exit(main())
