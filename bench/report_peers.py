"""The peers' sections of bench/results/REPORT.md: cylacc's structures, alone and behind coherent
location, beside Embree's point queries and VTK's locators on the same points (locate_peers_bench and
bench/peers/vtk_locators.py results), and the headline they fill. Standard library only."""
from report_format import g, load, r, table

PEERS_HEADLINE = "@@PEERS_HEADLINE@@"  # where the peers' headline goes once the peers' sections have filled it
PEER_RESULTS = (("the tables' parts", "locate_peers_full.json", "vtk_full.json"),
                ("a small part", "locate_peers_small.json", "vtk_small.json"),
                ("the real-world mesh the tests use", "locate_peers_real.json", "vtk_real.json"),
                ("meshes other tools made", "locate_peers_meshes.json", "vtk_meshes.json"),
                ("the tables' parts, uniform points", "locate_peers_full_uniform.json", "vtk_full_uniform.json"),
                ("meshes other tools made, uniform points", "locate_peers_meshes_uniform.json",
                 "vtk_meshes_uniform.json"))
STRUCTURE_NAMES = ("cartesian_grid", "cylindrical_grid", "cartesian_bvh", "cylindrical_bvh")
COHERENT_NAMES = tuple(n + "_coherent" for n in STRUCTURE_NAMES)
# locate_peers_bench's Embree entries by name: the report's name and the headline's short one. Results
# written before the first-hit peers have only the oracle's entry, with no "role": it was the peer.
EMBREE_PEERS = {"embree_first_hit": ("Embree point query, first hit", "Embree first hit"),
                "embree_first_hit_hint": ("Embree point query, first hit, last-cell hint", "Embree + hint")}
ORACLE_NAMES = {"peer": ("Embree point query (CellOracle)", "Embree"),
                "oracle": ("oracle: Embree point query (CellOracle), double predicate", "oracle")}
VTK_SHORT = {"vtkStaticCellLocator": "VTK static", "vtkCellTreeLocator": "VTK cell tree"}


def embree_description(lp):
    """The Embree entries of the peers' introduction: the oracle alone, or the first-hit peers beside it."""
    if not any(e.get("role") == "peer" for p in lp["parts"] for e in p["peers"]):
        return ("Embree is `CellOracle` (Embree 3 `rtcPointQuery` over the cells' boxes, each candidate tested with "
                "the double predicate, lowest containing cell). ")
    return ("Embree: `rtcPointQuery` at radius 0 over the cells' stored float boxes (a high-quality BVH), each "
            "candidate tested with cylacc's float predicate until the first containing cell, without and with a "
            "per-thread last-cell hint (the previous point's cell tested first, as `vtkProbeFilter` does); memory "
            "is what Embree's device reports plus the boxes. The validator's oracle, `CellOracle` (double "
            "predicate, lowest containing cell), is shown as the oracle: no ratio is taken against it. ")


def write_peers_intro(w, label, lp, vk, synthetic):
    """What the peer comparison on one set of parts ran and how to read it."""
    w(f"## Point location beside the peers: {label}" + (f" (scale {lp['scale']})" if synthetic else "") + "\n")
    names = [p["part"] for p in lp["parts"]]
    if "openfoam_mixer" in names:
        w("`openfoam_mixer` is `tests/mesh/data/openfoam_mixer.vtu`: OpenFOAM's SRFSimpleFoam mixer tutorial (a "
          "90° sector of a stirred mixer about the z axis, 33,600 hexahedra from blockMesh, solved for 200 "
          "iterations), as OpenFOAM's foamToVTK wrote it (`tests/mesh/data/make_openfoam_mixer.sh`).\n")
    if any(n != "openfoam_mixer" for n in names) and not synthetic:
        w("The other meshes are `bench/meshes/NAME.vtu`, made by OpenFOAM (blockMesh, snappyHexMesh) and gmsh; "
          "`bench/meshes/README.md` gives each one's provenance; the snappyHexMesh one is read with "
          "`--skip-non-hex`.\n")
    uniform = all("uniform" in p for p in lp["parts"])
    drawn = ("points uniform in each mesh's bounding box (coherence does not help there)" if uniform else
             "the view samples at " + ("the paper's step" if synthetic else "the default step, the box diagonal / "
                                       "512") + ", every K-th pixel with K the largest that leaves the number "
             "of points shown")
    w(f"Same points for every locator: {drawn}"
      + (" (where that number is the tables', these are the tables' very samples)" if synthetic and not uniform else "")
      + f"; timings are the best of {lp.get('repeats', 1)} runs on 1 thread and on "
      f"{lp['threads'][-1]} threads. " + embree_description(lp) + "VTK: "
      + (f"{vk['vtk_version']}, `vtkProbeFilter` with the prebuilt locator set by `SetCellLocator` (the query "
         f"loop in C++), vtkSMPTools backend {vk['smp_backend']}; memory is the rise in resident memory over "
         "the build, approximate (the allocator reuses freed pages, so small meshes can show nearly 0)." if vk else "not run.") + " Ratios are cylacc / the fastest peer on that "
      "thread count; `_coherent` is the structure behind coherent location (each point walks from the "
      "previous point's cell across the cell neighbours first; +24 bytes per cell). Agreement: fraction of "
      "points where the locator's cell equals the two-level Cartesian "
      "grid's (the lowest-numbered containing cell by cylacc's float predicate) or neither finds one.\n")


def peer_entries(p, v):
    """The peers on one part, Embree's then VTK's (v, absent where VTK did not run), in one shape; the
    oracle's entry, where it is marked as the oracle, has "oracle" set and is no peer."""
    peers = []
    for e in p["peers"]:
        role = e.get("role", "peer")
        name, short = EMBREE_PEERS.get(e["name"], ORACLE_NAMES[role])
        peers.append({"name": name, "short": short, "oracle": role == "oracle", "build": e["build_seconds"],
                      "bpc": e["bytes_per_cell"], "q1": e["runs"][0]["queries_per_second"],
                      "qn": e["runs"][-1]["queries_per_second"], "agree": e["agreement_with_cartesian_grid"],
                      "found": e["runs"][0]["found"]})
    for loc in (v or {}).get("locators", []):
        a, b = loc["runs"][0], loc["runs"][-1]
        peers.append({"name": loc["name"], "short": VTK_SHORT.get(loc["name"], loc["name"]), "oracle": False,
                      "build": a["build_seconds"], "bpc": a["bytes_per_cell"],
                      "q1": a["queries_per_second"], "qn": b["queries_per_second"], "agree": a["agreement"],
                      "found": a["found"], "exc": a.get("differing_parametric_excursion")})
    return peers


def point_count(p):
    """How many points one part's locators answered, and how they were drawn."""
    if "uniform" in p:
        return g(p["uniform"]["samples"]), "uniform"
    return g(p["view"]["samples"]), "view rays"


def best_of(cy, names, best1, bestn):
    """The fastest of cylacc's `names` on one thread, as "ratio 1 thread / ratio n threads (name)"."""
    present = [n for n in names if n in cy]
    if not present:
        return ""
    n = max(present, key=lambda k: cy[k]["runs"][0]["queries_per_second"])
    return (f"{r(cy[n]['runs'][0]['queries_per_second'], best1):.2f} / "
            f"{r(cy[n]['runs'][-1]['queries_per_second'], bestn):.2f} ({n.replace('_coherent', '')})")


def peer_headline_row(p, lp, peers, best1, bestn):
    """One part's row of the peers' headline: cylacc's fastest structure, alone and behind coherent
    location, over the fastest peer (`peers` without the oracle)."""
    best_name1 = max(peers, key=lambda x: x["q1"])["name"]
    best_namen = max(peers, key=lambda x: x["qn"])["name"]
    cy = {s["name"]: s for s in p["cylacc"]}
    source = p.get("source", "synthetic pump")
    label = f"{p['part']} (scale {lp['scale']})" if source == "synthetic pump" else p["part"]
    count, drawn = point_count(p)
    coherent = [cy[n] for n in COHERENT_NAMES if n in cy]
    fewest = min(coherent, key=lambda s: s["cells_tested_per_found"], default=None)
    cells = (f"{fewest['cells_tested_per_found']:.2f} ({fewest['structure']})" if fewest else "")
    return [label, f"{count} ({drawn})", best_of(cy, STRUCTURE_NAMES, best1, bestn),
            best_of(cy, COHERENT_NAMES, best1, bestn), cells,
            best_name1 if best_name1 == best_namen else f"{best_name1} / {best_namen}",
            " / ".join(f"{cy[n]['bytes_per_cell']:.0f}" for n in STRUCTURE_NAMES if n in cy),
            " / ".join(f"{x['bpc']:.0f}" for x in peers)]


def write_peer_part(w, p, lp, v):
    """One part's locators, cylacc's and the peers', in one table; returns its headline row."""
    entries = peer_entries(p, v)
    peers = [x for x in entries if not x["oracle"]]
    best1 = max(x["q1"] for x in peers)
    bestn = max(x["qn"] for x in peers)
    rows = []
    for s in p["cylacc"]:
        q1, qn = s["runs"][0]["queries_per_second"], s["runs"][-1]["queries_per_second"]
        rows.append([f"cylacc {s['name']}", f"{s['build_seconds']:.2f}", f"{s['bytes_per_cell']:.1f}",
                     g(s["runs"][0]["found"]), g(q1), g(qn), f"{r(q1, best1):.2f}", f"{r(qn, bestn):.2f}",
                     f"{s['agreement_with_cartesian_grid']:.4f}", f"{s['cells_tested_per_found']:.2f}",
                     f"{s['estimates_per_found']:.2f}" if s.get("coherent") and "estimates_per_found" in s else ""])
    for x in entries:
        rows.append([x["name"], f"{x['build']:.2f}", f"{x['bpc']:.1f}", g(x["found"]), g(x["q1"]), g(x["qn"]),
                     "", "", f"{x['agree']:.4f}", "", ""])
    count, drawn = point_count(p)
    w(f"### {p['part']}: {g(p['cells'])} cells, {count} points ({drawn})\n")
    w(table(["locator", "build s", "bytes per cell", "found", "queries/s, 1 thread",
             f"queries/s, {lp['threads'][-1]} threads", "÷ best peer, 1 thread",
             f"÷ best peer, {lp['threads'][-1]} threads", "agreement", "cells tested / located",
             "walk estimates / located"], rows))
    w("Cells tested are predicate calls (containment tests); a coherent walk also makes linear estimates "
      "of where the point lies (one Newton step's work each, docs/DESIGN.md §3.7), counted apart.\n")
    for x in peers:
        if x.get("exc"):
            e = x["exc"]
            w(f"- {x['name']}: where it differs from cylacc, its cell holds the point within 1e-3 "
              f"(parametric, by VTK's own `EvaluatePosition`) for {e['inside_1e-3']:.1%} of the points; "
              f"median excursion outside the cell {e['median']:.2e}, max {e['max']:.2e}: VTK's "
              "geometric tolerance admits points outside small cells.")
    w("")
    return peer_headline_row(p, lp, peers, best1, bestn), [x["short"] for x in peers]


def write_peers(w):
    """The peers' sections, one per set of results present; returns the headline's rows and the peers' short
    names, in order of first appearance."""
    headline, names = [], []
    for label, cyl_name, vtk_name in PEER_RESULTS:
        lp, vk = load(cyl_name), load(vtk_name)
        if not lp:
            continue
        synthetic = all(p.get("source", "synthetic pump") == "synthetic pump" for p in lp["parts"])
        write_peers_intro(w, label, lp, vk, synthetic)
        vparts = {p["part"]: p for p in (vk or {}).get("parts", [])}
        for p in lp["parts"]:
            row, shorts = write_peer_part(w, p, lp, vparts.get(p["part"]))
            headline.append(row)
            names += [n for n in shorts if n not in names]
    return headline, names


def place_peers_headline(lines, peers):
    """The peers' headline goes up front beside the paper's (at the end without paper tables), once
    the peers' sections below have given its rows and the peers' names."""
    rows, names = peers
    if rows:
        at = lines.index(PEERS_HEADLINE) if PEERS_HEADLINE in lines else len(lines)
        lines[at:at + 1] = [
            "## Headline: cylacc beside the peers\n",
            table(["part", "points", "cylacc's fastest structure ÷ best peer (1 / 2 threads)",
                   "the fastest with coherent location", "fewest cells tested per located point with coherent location",
                   "best peer (1 / 2 threads)", "cylacc bytes per cell (grids, BVHs; +24 with coherence)",
                   f"peer bytes per cell ({', '.join(names)})"], rows),
            "Throughput ratios are queries/s of the cylacc structure over the fastest peer on the same points and "
            "thread count; peer memory is " + ("what Embree's device reports, with the boxes, for Embree's peers, "
                                               "and for VTK's " if "Embree first hit" in names else "")
            + "the rise in resident memory over the build (approximate). Details, with "
            "build times and agreement, are in the sections below.\n",
        ]
    lines[:] = [x for x in lines if x != PEERS_HEADLINE]
