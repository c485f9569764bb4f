#include "preprocess/structures/two_level_grid_builder.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

#include "format/common/error.h"
#include "format/common/parallel.h"
#include "preprocess/structures/structure_boxes.h"

namespace cylacc {

std::array<std::uint32_t, 3> grid_resolution(StructureSpace space, Vec3d lo, Vec3d extent,
                                             double lambda, double n, std::uint64_t max_cells) {
    std::array<double, 3> w = {extent.x, extent.y, extent.z};
    if (space == StructureSpace::kCylindrical) w[1] = extent.y * (2.0 * lo.x + extent.x) / 2.0;
    const double wmax = std::max({w[0], w[1], w[2]});
    if (!(wmax > 0.0) || !(n > 0.0) || !(lambda > 0.0) || !std::isfinite(wmax))
        return {1, 1, 1};
    for (double& x : w) x = std::max(x, wmax * 1e-9);
    const double volume = w[0] * w[1] * w[2];
    double k = std::cbrt(lambda * n / volume);
    max_cells = std::max<std::uint64_t>(max_cells, 1);
    for (;;) {
        std::array<std::uint32_t, 3> r{};
        double product = 1.0;
        for (int a = 0; a < 3; ++a) {
            const double ra = std::ceil(w[static_cast<std::size_t>(a)] * k);
            const double clamped = std::clamp(ra, 1.0, 1.0e9);
            r[static_cast<std::size_t>(a)] = static_cast<std::uint32_t>(clamped);
            product *= clamped;
        }
        if (product <= static_cast<double>(max_cells)) return r;
        k *= std::cbrt(static_cast<double>(max_cells) / product) * 0.999;
    }
}

namespace {

using Clock = std::chrono::steady_clock;

// One box's extent in top-grid coordinates: continuous and as cell indices.
struct BoxRange {
    float t_lo[3], t_hi[3];
    std::uint32_t lo[3], hi[3];
};

BoxRange top_range(const GridHeader& h, const Box3f& b) {
    BoxRange r{};
    for (int a = 0; a < 3; ++a) {
        r.t_lo[a] = grid_top_coordinate(h, a, b.lo[a]);
        r.t_hi[a] = grid_top_coordinate(h, a, b.hi[a]);
        r.lo[a] = grid_cell_coord(r.t_lo[a], h.res[a]);
        r.hi[a] = grid_cell_coord(r.t_hi[a], h.res[a]);
    }
    return r;
}

struct CellRanges {
    BoxRange box[2];
    int count = 0;
};

CellRanges cell_ranges(const GridHeader& h, const CellBounds<float>& b, StructureSpace space) {
    Box3f boxes[2];
    CellRanges c;
    c.count = structure_boxes(b, space, boxes);
    for (int k = 0; k < c.count; ++k) c.box[k] = top_range(h, boxes[k]);
    return c;
}

bool in_range(const std::uint32_t lo[3], const std::uint32_t hi[3], std::uint32_t x,
              std::uint32_t y, std::uint32_t z) {
    return x >= lo[0] && x <= hi[0] && y >= lo[1] && y <= hi[1] && z >= lo[2] && z <= hi[2];
}

// Calls fn(flat index) once for every cell of the union of n index boxes [lo_k, hi_k] in a
// grid of resolution res (a seam-split cell's two boxes may meet the same grid cell).
template <class F>
void for_each_in_union(const std::uint32_t (*lo)[3], const std::uint32_t (*hi)[3], int n,
                       const std::uint32_t res[3], F&& fn) {
    for (int k = 0; k < n; ++k)
        for (std::uint32_t z = lo[k][2]; z <= hi[k][2]; ++z)
            for (std::uint32_t y = lo[k][1]; y <= hi[k][1]; ++y)
                for (std::uint32_t x = lo[k][0]; x <= hi[k][0]; ++x) {
                    if (k == 1 && in_range(lo[0], hi[0], x, y, z)) continue;
                    fn((z * res[1] + y) * res[0] + x);
                }
}

template <class F>
void for_each_top_cell(const GridHeader& h, const CellRanges& c, F&& fn) {
    std::uint32_t lo[2][3], hi[2][3];
    for (int k = 0; k < c.count; ++k)
        for (int a = 0; a < 3; ++a) {
            lo[k][a] = c.box[k].lo[a];
            hi[k][a] = c.box[k].hi[a];
        }
    for_each_in_union(lo, hi, c.count, h.res, fn);
}

// Calls fn(leaf) once for every leaf of top cell (coordinates i) that the cell's boxes meet.
template <class F>
void for_each_leaf(const CellRanges& c, const std::uint32_t i[3], const GridTopCell& top, F&& fn) {
    std::uint32_t lo[2][3], hi[2][3];
    int n = 0;
    for (int k = 0; k < c.count; ++k) {
        const BoxRange& b = c.box[k];
        if (!in_range(b.lo, b.hi, i[0], i[1], i[2])) continue;
        for (int a = 0; a < 3; ++a) {
            lo[n][a] = grid_sub_cell_coord(b.t_lo[a], i[a], top.res[a]);
            hi[n][a] = grid_sub_cell_coord(b.t_hi[a], i[a], top.res[a]);
        }
        ++n;
    }
    for_each_in_union(lo, hi, n, top.res, [&](std::uint32_t j) { fn(top.leaf_offset + j); });
}

void top_coords(const GridHeader& h, std::uint32_t t, std::uint32_t i[3]) {
    i[0] = t % h.res[0];
    i[1] = (t / h.res[0]) % h.res[1];
    i[2] = t / (h.res[0] * h.res[1]);
}

std::uint32_t checked_u32(std::uint64_t v, const char* what) {
    if (v > std::numeric_limits<std::uint32_t>::max() - 1u)
        throw InputError("grid", std::string("more than 2^32 ") + what +
                                     "; lower lambda2 or the top-cell limits");
    return static_cast<std::uint32_t>(v);
}

Vec3d header_lo(const GridHeader& h) { return {h.lo.x, h.lo.y, h.lo.z}; }
Vec3d header_extent(const GridHeader& h) {
    return {double(h.hi.x) - h.lo.x, double(h.hi.y) - h.lo.y, double(h.hi.z) - h.lo.z};
}
std::uint64_t top_cell_count(const GridHeader& h) { return std::uint64_t{h.res[0]} * h.res[1] * h.res[2]; }

// The top grid's header: its space, its domain (the union of all boxes, so that every accepted
// point is inside it) and its resolution over that domain from λ1 (eq. (1)/(2)).
void set_top_grid(GridHeader& h, std::span<const CellBounds<float>> bounds, StructureSpace space,
                  const StructureParams& params, unsigned workers) {
    h.space = static_cast<std::uint32_t>(space);
    const std::size_t n = bounds.size();
    std::vector<Box3f> partial(workers);
    parallel_slices(n, workers, [&](std::size_t b, std::size_t e, unsigned w) {
        Box3f acc;
        Box3f boxes[2];
        for (std::size_t c = b; c < e; ++c) {
            const int k = structure_boxes(bounds[c], space, boxes);
            for (int j = 0; j < k; ++j) acc.grow(boxes[j]);
        }
        partial[w] = acc;
    });
    Box3f domain;
    for (const Box3f& b : partial) domain.grow(b);
    if (n == 0 || domain.empty()) domain = {{0, 0, 0}, {0, 0, 0}};
    h.lo = domain.lo;
    h.hi = domain.hi;
    const Vec3d extent = header_extent(h);
    const auto res = grid_resolution(space, header_lo(h), extent, params.lambda1, static_cast<double>(n),
                                     params.max_top_cells);
    for (int a = 0; a < 3; ++a) {
        h.res[a] = res[static_cast<std::size_t>(a)];
        h.scale[a] = extent[a] > 0.0 ? static_cast<float>(h.res[a] / extent[a]) : 0.0f;
    }
    h.top_cell_count = checked_u32(top_cell_count(h), "top cells");
}

// The cells each top cell references, in ascending order: cells[begin[t], begin[t + 1]).
struct TopLevelRefs {
    std::vector<std::uint64_t> begin;
    std::vector<std::uint32_t> cells;
};

// Pass 1: top-level references, counting sort by top cell. Each worker counts a fixed slice of
// cells, so every top cell's list comes out in ascending cell order.
TopLevelRefs top_level_refs(const GridHeader& h, std::span<const CellBounds<float>> bounds, StructureSpace space,
                            unsigned workers) {
    const std::size_t n = bounds.size();
    const std::uint64_t top_count = top_cell_count(h);
    std::vector<std::vector<std::uint32_t>> counts(workers, std::vector<std::uint32_t>(top_count, 0));
    parallel_slices(n, workers, [&](std::size_t b, std::size_t e, unsigned w) {
        std::uint32_t* cnt = counts[w].data();
        for (std::size_t c = b; c < e; ++c)
            for_each_top_cell(h, cell_ranges(h, bounds[c], space), [&](std::uint32_t t) { ++cnt[t]; });
    });
    TopLevelRefs top;
    top.begin.assign(top_count + 1, 0);
    std::uint64_t running = 0;
    for (std::uint64_t t = 0; t < top_count; ++t) {
        top.begin[t] = running;
        for (unsigned w = 0; w < workers; ++w) {
            const std::uint32_t c = counts[w][t];
            counts[w][t] = static_cast<std::uint32_t>(running);  // becomes the worker's cursor
            running += c;
        }
    }
    top.begin[top_count] = running;
    checked_u32(running, "top-level references");
    top.cells.resize(running);
    parallel_slices(n, workers, [&](std::size_t b, std::size_t e, unsigned w) {
        std::uint32_t* cursor = counts[w].data();
        for (std::size_t c = b; c < e; ++c)
            for_each_top_cell(h, cell_ranges(h, bounds[c], space),
                              [&](std::uint32_t t) { top.cells[cursor[t]++] = static_cast<std::uint32_t>(c); });
    });
    return top;
}

// Second-level resolutions from each top cell's own count and shape (eq. (1)/(2), λ2), and the
// leaves they make, all empty.
void set_second_level(TwoLevelGrid& g, const TopLevelRefs& refs, StructureSpace space,
                      const StructureParams& params) {
    GridHeader& h = g.header;
    const std::uint64_t top_count = top_cell_count(h);
    g.top.resize(top_count);
    const Vec3d lo = header_lo(h), extent = header_extent(h);
    const Vec3d cell_extent{extent.x / h.res[0], extent.y / h.res[1], extent.z / h.res[2]};
    std::uint64_t leaf_count = 0;
    for (std::uint32_t t = 0; t < top_count; ++t) {
        const std::uint64_t k = refs.begin[t + 1] - refs.begin[t];
        GridTopCell& top = g.top[t];
        if (k == 0) continue;
        std::uint32_t i[3];
        top_coords(h, t, i);
        const Vec3d cell_lo{lo.x + i[0] * cell_extent.x, lo.y + i[1] * cell_extent.y,
                            lo.z + i[2] * cell_extent.z};
        const auto r = grid_resolution(space, cell_lo, cell_extent, params.lambda2,
                                       static_cast<double>(k), params.max_leaf_cells_per_top_cell);
        for (int a = 0; a < 3; ++a) top.res[a] = r[static_cast<std::size_t>(a)];
        top.leaf_offset = static_cast<std::uint32_t>(leaf_count);
        leaf_count += std::uint64_t{r[0]} * r[1] * r[2];
        checked_u32(leaf_count, "grid cells");
    }
    h.leaf_count = static_cast<std::uint32_t>(leaf_count);
    g.leaves.assign(leaf_count, GridLeaf{});
}

// Calls on_leaf(leaf, cell) for every cell top cell t references and every leaf of t that the
// cell's boxes meet.
template <class F>
void visit_top_cell(const GridHeader& h, std::span<const GridTopCell> tops, const TopLevelRefs& refs,
                    std::span<const CellBounds<float>> bounds, StructureSpace space, std::size_t t, F&& on_leaf) {
    const GridTopCell& top = tops[t];
    if (top.res[0] == 0) return;
    std::uint32_t i[3];
    top_coords(h, static_cast<std::uint32_t>(t), i);
    for (std::uint64_t r = refs.begin[t]; r < refs.begin[t + 1]; ++r) {
        const std::uint32_t c = refs.cells[r];
        for_each_leaf(cell_ranges(h, bounds[c], space), i, top, [&](std::uint32_t l) { on_leaf(l, c); });
    }
}

// Pass 2 counts references per leaf (in leaf.end), one top cell per task, so no two workers
// touch the same leaf; prefix sums inside each top cell; pass 3 fills them (leaf.end is the
// cursor). Top cells differ wildly in cost (one cell or ten thousand), so they are handed out
// on demand.
void fill_leaves(TwoLevelGrid& g, const TopLevelRefs& refs, std::span<const CellBounds<float>> bounds,
                 StructureSpace space, unsigned workers) {
    const GridHeader& h = g.header;
    const std::uint64_t top_count = top_cell_count(h);
    auto visit = [&](std::size_t t, auto&& on_leaf) { visit_top_cell(h, g.top, refs, bounds, space, t, on_leaf); };
    std::vector<std::uint64_t> top_refs_total(top_count + 1, 0);
    parallel_chunks(top_count, workers, 16, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t t = begin; t < end; ++t) {
            std::uint64_t total = 0;
            visit(t, [&](std::uint32_t l, std::uint32_t) { ++g.leaves[l].end; ++total; });
            top_refs_total[t] = total;
        }
    });
    std::uint64_t ref_count = 0;
    for (std::uint64_t t = 0; t < top_count; ++t) {
        const std::uint64_t k = top_refs_total[t];
        top_refs_total[t] = ref_count;
        ref_count += k;
    }
    g.header.ref_count = checked_u32(ref_count, "references");
    parallel_chunks(top_count, workers, 64, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t t = begin; t < end; ++t) {
            const GridTopCell& top = g.top[t];
            if (top.res[0] == 0) continue;
            const std::uint64_t k = std::uint64_t{top.res[0]} * top.res[1] * top.res[2];
            auto cursor = static_cast<std::uint32_t>(top_refs_total[t]);
            for (std::uint64_t l = top.leaf_offset; l < top.leaf_offset + k; ++l) {
                const std::uint32_t c = g.leaves[l].end;
                g.leaves[l] = {cursor, cursor};
                cursor += c;
            }
        }
    });
    g.refs.resize(ref_count);
    parallel_chunks(top_count, workers, 16, [&](std::size_t begin, std::size_t end, unsigned) {
        for (std::size_t t = begin; t < end; ++t)
            visit(t, [&](std::uint32_t l, std::uint32_t c) { g.refs[g.leaves[l].end++] = c; });
    });
}

}  // namespace

TwoLevelGrid build_two_level_grid(std::span<const CellBounds<float>> bounds, StructureSpace space,
                                  const StructureParams& params) {
    const auto start_time = Clock::now();
    checked_u32(bounds.size(), "cells");
    const unsigned workers = resolve_thread_count(params.threads);
    TwoLevelGrid g;
    g.source_cells = bounds.size();
    set_top_grid(g.header, bounds, space, params, workers);
    {
        const TopLevelRefs refs = top_level_refs(g.header, bounds, space, workers);
        set_second_level(g, refs, space, params);
        fill_leaves(g, refs, bounds, space, workers);
    }
    g.build_seconds = std::chrono::duration<double>(Clock::now() - start_time).count();
    return g;
}

}  // namespace cylacc
