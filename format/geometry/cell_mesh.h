#pragma once
// The geometry as the archive stores it and every point query reads it: float32 positions in
// the axis frame and hexahedra in VTK order. Point location, bounds and the shaders all work
// on these positions, so the cell a query tests is exactly the cell the GPU tests.
//
// Two-float positions (docs/DESIGN.md §1.7): a mesh whose cells float32 cannot resolve where
// they lie (wall cells of 10⁻⁹ m at 0.1 m from the axis, or of aspect ratio beyond float's
// reach) also stores each position's residual, lo = fl(x − hi) beside hi = fl(x), so that
// hi + lo holds x to about 2^-48 of its size, and the predicate runs in double on hi + lo
// (format/geometry/locate.h) for the cells that `double_cells` names (bit c % 32 of word c / 32:
// cell c), or for every cell when there is no such set. The bake names the cells float32 loses
// and those that share a vertex with them, and keeps residuals only at the vertices of the cells
// float32 loses: every other cell has zero residuals at its corners, so its geometry is hi, and
// it is tested in float as in a mesh without residuals, where its neighbours in double see the
// same corners. Only the cells that need double pay for it. The structures and the renderer's
// rays keep working on hi. No residuals: hi is the position.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "format/geometry/axis_frame.h"
#include "format/geometry/gpu_mesh.h"  // the layouts the shaders read
#include "format/geometry/hex.h"
#include "format/geometry/vec3.h"

namespace cylacc {

// A non-owning view; it may point into a memory-mapped archive.
struct CellMeshView {
    AxisFrame frame;
    std::span<const Vec3f> positions;
    std::span<const Hex> hexes;
    std::span<const Vec3f> residuals;  // one per position for two-float positions; empty otherwise
    // With residuals: the cells located in double, a bit per cell; empty: every cell.
    std::span<const std::uint32_t> double_cells;

    bool two_float() const { return !residuals.empty(); }
    // Whether cell `cell` is located in double on hi + lo. A set too short for the cell (a mesh
    // from elsewhere; an archive's reader checks the length, K066) answers double.
    bool cell_in_double(std::size_t cell) const;
};

struct CellMesh {
    AxisFrame frame;
    std::vector<Vec3f> positions;
    std::vector<Hex> hexes;
    std::vector<Vec3f> residuals;
    std::vector<std::uint32_t> double_cells;

    CellMeshView view() const { return {frame, positions, hexes, residuals, double_cells}; }
    friend bool operator==(const CellMesh&, const CellMesh&) = default;
};

// A position or a point in two floats: hi the nearest float32, lo the nearest float32 to what
// is left (zero when hi is exact). hi + lo, taken in double, is exact.
struct SplitPoint {
    Vec3f hi;
    Vec3f lo;
};

inline SplitPoint split_point(Vec3d x) {
    const Vec3f hi{static_cast<float>(x.x), static_cast<float>(x.y), static_cast<float>(x.z)};
    return {hi, {static_cast<float>(x.x - double(hi.x)), static_cast<float>(x.y - double(hi.y)),
                 static_cast<float>(x.z - double(hi.z))}};
}

inline Vec3d joined(Vec3f hi, Vec3f lo) {
    return {double(hi.x) + double(lo.x), double(hi.y) + double(lo.y), double(hi.z) + double(lo.z)};
}

// Vertex v as stored, exactly, in double: hi, plus its residual for two-float positions. The
// caller checks v against the positions (and an archive's reader the residuals' count).
inline Vec3d stored_position(const CellMeshView& mesh, std::uint32_t v) {
    return joined(mesh.positions[v], mesh.two_float() ? mesh.residuals[v] : Vec3f{});
}

// Cell `cell`'s corners as stored, exactly, in double: hi + lo (only hi for a cell not located in
// double, whose corners have zero residuals: the archive's reader checks that, K066).
inline std::array<Vec3d, 8> stored_corners(const CellMeshView& mesh, std::size_t cell) {
    std::array<Vec3d, 8> out;
    for (std::size_t k = 0; k < 8; ++k) out[k] = stored_position(mesh, mesh.hexes[cell][k]);
    return out;
}

// A set of cells as `double_cells` holds it: bit c % 32 of word c / 32 for cell c. Whether `cell`
// is in `words` (not when past its end), and the set of the cells whose flag in `flags` is set.
inline bool cell_bit(std::span<const std::uint32_t> words, std::size_t cell) {
    return cell / 32 < words.size() && ((words[cell / 32] >> (cell % 32)) & 1u) != 0;
}
template <class Flags>
std::vector<std::uint32_t> cell_bit_set(const Flags& flags) {
    std::vector<std::uint32_t> words((flags.size() + 31) / 32, 0u);
    for (std::size_t c = 0; c < flags.size(); ++c)
        if (flags[c]) words[c / 32] |= 1u << (c % 32);
    return words;
}

inline bool CellMeshView::cell_in_double(std::size_t cell) const {
    if (residuals.empty()) return false;
    return double_cells.empty() || cell / 32 >= double_cells.size() || cell_bit(double_cells, cell);
}

}  // namespace cylacc
