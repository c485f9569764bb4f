"""What the Python archive tests share: the parser the Kaitai Struct compiler generates from
schemas/cylacc.ksy, the tables of schemas/ARCHIVE.md, real archives baked by cylacc-bake, and a
list of failures that ends the test with a non-zero status.
"""
import argparse
import importlib.util
import pathlib
import subprocess
import sys

from kaitaistruct import KaitaiStream, BytesIO

# The section_codec process the generated parser imports lives beside this file.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))


def test_arguments(doc):
    """The command line both archive tests take (see their usage lines)."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    for option in ("--node", "--dump-exe", "--bake-exe"):
        ap.add_argument(option, required=True)
    for option in ("--source-dir", "--work-dir"):
        ap.add_argument(option, required=True, type=pathlib.Path)
    return ap.parse_args()


class Failures:
    def __init__(self, name):
        self.name = name
        self.items = []

    def check(self, condition, what):
        if not condition:
            self.items.append(what)

    def fail(self, what):
        self.items.append(what)

    def finish(self, summary):
        """Prints the failures and the summary; the exit status of the test."""
        for f in self.items:
            print("FAIL:", f)
        print("%s: %s, %d failures" % (self.name, summary, len(self.items)))
        return 1 if self.items else 0


def compile_parser(node, source_dir, out_dir, debug):
    """The module generated from schemas/cylacc.ksy, compiled into out_dir."""
    command = [node, str(source_dir / "schemas/tools/compile_ksy.mjs"), str(source_dir / "schemas/cylacc.ksy"),
               str(out_dir), "python"]
    subprocess.run(command + (["--debug"] if debug else []), check=True)
    spec = importlib.util.spec_from_file_location("cylacc_ksy_%s" % out_dir.name, out_dir / "cylacc.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def parse(module, data, debug):
    parsed = module.Cylacc(KaitaiStream(BytesIO(data)))
    if debug:
        parsed._read()  # a debug-mode parser does not read in its constructor
    return parsed


def bake(bake_exe, path, options):
    path.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run([bake_exe, *options, "--quiet", "-o", str(path)], check=True)
    return path


def spec_rows(spec_text, name):
    """The rows of the table after <!-- layout: NAME -->, as lists of cells (backticks stripped)."""
    marker = "<!-- layout: %s -->" % name
    if marker not in spec_text:
        raise KeyError("schemas/ARCHIVE.md has no table %s" % name)
    lines = spec_text.split(marker, 1)[1].strip().splitlines()
    rows = []
    for line in lines[2:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip().strip("`") for c in line.strip().strip("|").split("|")])
    return rows


def spec_fields(spec_text, name):
    """{field: (offset, size)} of a record table (offset | size | field | type | meaning), in order."""
    return {row[2]: (int(row[0]), int(row[1])) for row in spec_rows(spec_text, name)}
