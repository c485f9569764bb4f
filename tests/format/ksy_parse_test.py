"""Reads real archives with the parser that the Kaitai Struct compiler generates from
schemas/cylacc.ksy and checks, for every header and table field:
  - its position and size in the .ksy parse equal the row of schemas/ARCHIVE.md;
  - its value equals what the C++ reader reports (archive_dump's NAME.cylacc.json);
and that every section body the .ksy locates has the bytes the C++ reader maps (crc32), and
that the C++ validation report conforms to schemas/validate-report.schema.json.

Besides archive_dump's samples, it bakes real archives of the synthetic pump with cylacc-bake
(every section kind a bake writes, cold and GPU sections, the boundary surface).

usage: ksy_parse_test.py --node NODE --source-dir DIR --dump-exe EXE --bake-exe EXE --work-dir DIR
"""
import argparse
import importlib.util
import json
import math
import pathlib
import re
import subprocess
import sys
import zlib

import jsonschema
from kaitaistruct import KaitaiStream, BytesIO

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


def spec_table(spec_text, name):
    """{field: (offset, size)} from the table after <!-- layout: NAME -->."""
    lines = spec_text.split("<!-- layout: %s -->" % name, 1)[1].strip().splitlines()
    rows = {}
    for line in lines[2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip().strip("`") for c in line.strip("|").split("|")]
        rows[cells[2]] = (int(cells[0]), int(cells[1]))
    return rows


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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--node", required=True)
    ap.add_argument("--source-dir", required=True, type=pathlib.Path)
    ap.add_argument("--dump-exe", required=True)
    ap.add_argument("--bake-exe", required=True)
    ap.add_argument("--work-dir", required=True, type=pathlib.Path)
    args = ap.parse_args()
    src = args.source_dir
    gen = args.work_dir / "generated"
    archives = args.work_dir / "archives"

    subprocess.run([args.node, str(src / "schemas/tools/compile_ksy.mjs"), str(src / "schemas/cylacc.ksy"),
                    str(gen), "python", "--debug"], check=True)
    archives.mkdir(parents=True, exist_ok=True)
    baked = [(archives / "baked_rotor.cylacc", ["synthetic:rotor:0.002", "--frames", "0,1"]),
             (archives / "baked_inlet.cylacc", ["synthetic:inlet:0.002", "--boundary", "--structures", "cyl-bvh,cart-grid",
                                                 "--fields", "pressure", "--frames", "0"])]
    for path, options in baked:
        subprocess.run([args.bake_exe, *options, "--quiet", "-o", str(path)], check=True)
    subprocess.run([args.dump_exe, str(archives), *[str(p) for p, _ in baked]], check=True)
    spec = importlib.util.spec_from_file_location("cylacc_ksy", gen / "cylacc.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)

    spec_text = (src / "schemas/ARCHIVE.md").read_text()
    header_rows = spec_table(spec_text, "ArchiveHeader")
    entry_rows = spec_table(spec_text, "SectionEntry")
    schema = json.loads((src / "schemas/validate-report.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)

    files = sorted(archives.glob("*.cylacc"))
    check(len(files) == 3 + len(baked), "found %d archives, expected %d" % (len(files), 3 + len(baked)))
    entries_seen = 0
    for path in files:
        data = path.read_bytes()
        cxx = json.loads(path.with_name(path.name + ".json").read_text())
        parsed = module.Cylacc(KaitaiStream(BytesIO(data)))
        parsed._read()
        h = parsed.header

        pos = ksy_positions(h, h.SEQ_FIELDS)
        check(set(pos) == set(header_rows), "%s: .ksy header fields %s differ from the spec's %s"
              % (path.name, sorted(pos), sorted(header_rows)))
        for field, (offset, size) in header_rows.items():
            if field in pos:
                check(pos[field] == (offset, offset + size),
                      "header.%s: .ksy reads bytes %s, the spec says [%d, %d)" % (field, pos[field], offset, offset + size))
            value = as_value(getattr(h, field, None))
            check(field in cxx["header"] and same(value, cxx["header"][field]),
                  "%s header.%s: .ksy %r, C++ %r" % (path.name, field, value, cxx["header"].get(field)))

        table = parsed.section_table
        check(len(table) == len(cxx["sections"]), "%s: %d entries vs %d" % (path.name, len(table), len(cxx["sections"])))
        for i, (e, c) in enumerate(zip(table, cxx["sections"])):
            entries_seen += 1
            epos = ksy_positions(e, e.SEQ_FIELDS)
            check(set(epos) == set(entry_rows), "entry fields %s differ from the spec's %s" % (sorted(epos), sorted(entry_rows)))
            start = parsed._debug["_m_section_table"]["arr"][i]["start"]
            check(start == 256 + i * 96, "%s entry %d starts at %d" % (path.name, i, start))
            for field, (offset, size) in entry_rows.items():
                if field in epos:
                    check(epos[field] == (offset, offset + size),
                          "entry.%s: .ksy reads bytes %s, the spec says [%d, %d)" % (field, epos[field], offset, offset + size))
                value = as_value(getattr(e, field, None))
                check(field in c and same(value, c[field]), "%s section %d.%s: .ksy %r, C++ %r" % (path.name, i, field, value, c.get(field)))
            try:
                body = e.body
            except Exception as error:  # a misparsed entry points anywhere
                failures.append("%s section %d: .ksy cannot read the body: %s" % (path.name, i, error))
                continue
            check(len(body) == c["stored_size"], "%s section %d: body of %d bytes" % (path.name, i, len(body)))
            check(zlib.crc32(body) == c["body_crc32"], "%s section %d: body bytes differ" % (path.name, i))
            check(e.is_required == bool(c["flags"] & 1) and e.is_gpu_bindable == bool(c["flags"] & 2),
                  "%s section %d: flag instances" % (path.name, i))

        report = cxx["report"]
        try:
            jsonschema.validate(report, schema, cls=jsonschema.Draft202012Validator)
        except jsonschema.ValidationError as error:
            failures.append("%s: report does not conform to the schema: %s" % (path.name, error.message))
        check(report["ok"], "%s: C++ validator rejects it" % path.name)

    # The schema must reject what it should: a finding with a malformed code.
    bad = json.loads(json.dumps(report))
    bad["findings"] = [{"code": "X1", "severity": "error", "pass": "container", "section": None, "message": "m"}]
    check(not jsonschema.Draft202012Validator(schema).is_valid(bad), "schema accepts the code 'X1'")

    check(entries_seen >= 10, "only %d entries compared" % entries_seen)
    for f in failures:
        print("FAIL:", f)
    print("ksy_parse_test: %d archives, %d entries, %d failures" % (len(files), entries_seen, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
