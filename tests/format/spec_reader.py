"""A reader of .cylacc archives written from schemas/ARCHIVE.md alone: it takes the records the
parser generated from schemas/cylacc.ksy reads, the constants from the spec's tables, and the
spec's rules ("Cylindrical coordinates", "Two-level grids", "BVHs") to find the candidate cells
of a point through each of the four structures. It knows nothing of the C++ reader.

f32 arithmetic is numpy's float32: each operation correctly rounded, as the spec's conventions
require.
"""
import numpy as np

from ksy_support import spec_rows

f32 = np.float32
GRIDS = ("cart_grid", "cyl_grid")
BVHS = ("cart_bvh", "cyl_bvh")


class SpecConstants:
    """The spec's tables CylAtan2Constants and TraversalLimits."""

    def __init__(self, spec_text):
        self.atan = {}
        for row in spec_rows(spec_text, "CylAtan2Constants"):
            self.atan[row[0]] = np.array([int(row[1], 16)], dtype=np.uint32).view(np.float32)[0]
        limits = {row[0]: int(row[1]) for row in spec_rows(spec_text, "TraversalLimits")}
        self.bvh_stack_entries = limits["bvh_stack_entries"]
        self.bvh_max_depth = limits["bvh_max_depth"]

    def atan2(self, y, x):
        k = self.atan
        ax, ay = abs(x), abs(y)
        mx = ay if ax < ay else ax
        mn = ay if ay < ax else ax
        t = mn / mx if mx > f32(0) else f32(0)
        s = t * t
        p = k["A8"]
        for i in range(7, -1, -1):
            p = p * s + k["A%d" % i]
        a = t * p
        if ay > ax:
            a = k["half_pi"] - a
        if x < f32(0):
            a = k["pi"] - a
        if y < f32(0):
            a = k["two_pi"] - a
        if a >= k["two_pi"]:
            a = f32(0)
        return f32(a)

    def cylindrical(self, p):
        """(r, θ, h) of an axis-frame point (three f32)."""
        x, y, z = (f32(c) for c in p)
        return (np.sqrt(x * x + y * y), self.atan2(y, x), z)


def inside(lo, hi, q):
    """The closed-box test; NaN is in no box."""
    return all(lo[a] <= q[a] <= hi[a] for a in range(3))


def vec(v):
    return (f32(v.x), f32(v.y), f32(v.z))


def cell_coord(t, n):
    if not t > f32(0):
        return 0
    if t >= f32(n):
        return n - 1
    return min(int(t), n - 1)


class Grid:
    def __init__(self, header, top_cells, leaves, refs):
        self.lo, self.hi, self.scale = vec(header.lo), vec(header.hi), vec(header.scale)
        self.res = (header.res.x, header.res.y, header.res.z)
        self.space = int(header.space.value if hasattr(header.space, "value") else header.space)
        self.top_cell_count = header.top_cell_count
        self.top = [(t.leaf_offset, (t.res.x, t.res.y, t.res.z)) for t in top_cells]
        self.leaves = [(leaf.start, leaf.end) for leaf in leaves]
        self.refs = list(refs)

    def find_leaf(self, q):
        t, k = [None] * 3, [None] * 3
        for a in range(3):
            if not (self.lo[a] <= q[a] <= self.hi[a]) or self.res[a] == 0:
                return None
            t[a] = (q[a] - self.lo[a]) * self.scale[a]
            k[a] = cell_coord(t[a], self.res[a])
        top = ((k[2] * self.res[1] + k[1]) * self.res[0] + k[0]) % (1 << 32)
        if top >= self.top_cell_count:
            return None
        leaf_offset, res = self.top[top]
        if 0 in res:
            return None
        j = [cell_coord((t[a] - f32(k[a])) * f32(res[a]), res[a]) for a in range(3)]
        leaf = leaf_offset + (j[2] * res[1] + j[1]) * res[0] + j[0]
        return leaf if leaf < len(self.leaves) else None

    def candidates(self, q):
        leaf = self.find_leaf(q)
        if leaf is None:
            return leaf, []
        start, end = self.leaves[leaf]
        return leaf, self.refs[start:end]


class Bvh:
    def __init__(self, header, nodes, refs, stack_entries):
        self.space = int(header.space.value if hasattr(header.space, "value") else header.space)
        self.depth = header.depth
        self.nodes = [(vec(n.lo), n.index, vec(n.hi), n.count) for n in nodes]
        self.refs = list(refs)
        self.stack_entries = stack_entries

    def events(self, q):
        """The traversal of the spec, as ("internal" | "leaf" | "cell" | "invalid", value) in order."""
        count = len(self.nodes)
        if count == 0 or not inside(self.nodes[0][0], self.nodes[0][2], q):
            return
        stack, node = [], 0
        for _ in range(count):
            lo, index, hi, n_count = self.nodes[node]
            following = None
            if n_count > 0:
                yield "leaf", node
                for k in range(index, index + n_count):
                    yield "cell", self.refs[k]
            else:
                yield "internal", node
                left, right = node + 1, index
                if left >= count or right <= node or right >= count:
                    yield "invalid", node
                    return
                a = inside(self.nodes[left][0], self.nodes[left][2], q)
                b = inside(self.nodes[right][0], self.nodes[right][2], q)
                if a and b:
                    if len(stack) == self.stack_entries:
                        yield "invalid", node
                        return
                    stack.append(right)
                    following = left
                elif a:
                    following = left
                elif b:
                    following = right
            if following is None:
                if not stack:
                    return
                following = stack.pop()
            node = following
        yield "invalid", node


class SpecArchive:
    """The structures of a parsed archive, by the spec's section kind names."""

    def __init__(self, parsed, constants):
        self.constants = constants
        self.sections = {}
        for e in parsed.section_table:
            if hasattr(e.kind, "name"):
                self.sections.setdefault(e.kind.name, e)
        self.grids = {}
        self.bvhs = {}
        for name in GRIDS:
            if name + "_header" in self.sections:
                self.grids[name] = Grid(self.records(name + "_header")[0], self.records(name + "_top_cells"),
                                        self.records(name + "_leaf_ranges"), self.records(name + "_refs"))
        for name in BVHS:
            if name + "_header" in self.sections:
                self.bvhs[name] = Bvh(self.records(name + "_header")[0], self.records(name + "_nodes"),
                                      self.records(name + "_leaf_refs"), constants.bvh_stack_entries)

    def records(self, kind):
        return self.sections[kind].content.records

    def coordinates(self, space, p):
        return self.constants.cylindrical(p) if space == 1 else tuple(f32(c) for c in p)
