#include "tests/bounds/corpus.h"

#include <cmath>
#include <numbers>
#include <random>
#include <utility>

namespace cylacc::corpus {

namespace {

constexpr double kPi = std::numbers::pi;

Vec3f to_float(Vec3d p) { return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}; }

Corners rotate_z(Corners c, double angle) {
    const double cs = std::cos(angle), sn = std::sin(angle);
    for (Vec3d& p : c) p = {cs * p.x - sn * p.y, sn * p.x + cs * p.y, p.z};
    return c;
}

Corners translate(Corners c, Vec3d t) {
    for (Vec3d& p : c) p = p + t;
    return c;
}

}  // namespace

CellMesh mesh_of_cells(const std::vector<Corners>& cells) {
    CellMesh mesh;
    for (const Corners& c : cells) {
        Hex hex;
        for (int i = 0; i < 8; ++i) {
            hex[i] = static_cast<std::uint32_t>(mesh.positions.size());
            mesh.positions.push_back(to_float(c[i]));
        }
        mesh.hexes.push_back(hex);
    }
    return mesh;
}

Corners box_cell(Vec3d lo, Vec3d hi) {
    return {{{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
             {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}}};
}

Corners sector_cell(double r0, double r1, double t0, double t1, double h0, double h1) {
    const auto at = [](double r, double t, double h) { return Vec3d{r * std::cos(t), r * std::sin(t), h}; };
    return {{at(r0, t0, h0), at(r1, t0, h0), at(r1, t1, h0), at(r0, t1, h0),
             at(r0, t0, h1), at(r1, t0, h1), at(r1, t1, h1), at(r0, t1, h1)}};
}

CellMesh axis_inside_cells() {
    std::vector<Corners> cells;
    cells.push_back(box_cell({-1, -1, 0}, {1, 1, 1}));
    cells.push_back(box_cell({-0.1, -3, 2}, {0.2, 0.5, 2.5}));
    Corners twisted = box_cell({-1, -1, 0}, {1, 1, 1});
    const Corners top = rotate_z(twisted, 0.7);
    for (int i = 4; i < 8; ++i) twisted[i] = top[i];
    cells.push_back(twisted);
    cells.push_back(translate(rotate_z(box_cell({-0.5, -0.3, 0}, {0.4, 0.2, 3}), 1.1), {0.05, 0.02, 5}));
    return mesh_of_cells(cells);
}

CellMesh axis_vertex_cells() {
    std::vector<Corners> cells;
    for (int q = 0; q < 4; ++q) cells.push_back(rotate_z(box_cell({0, 0, 0}, {1, 1, 1}), q * kPi / 2));
    Corners skew = box_cell({0, 0, 0}, {1, 0.5, 1});
    skew[0] = {0, 0, 0.3};  // only the lowest corner on the axis, cell tilted
    skew[4] = {0.2, 0.1, 1.2};
    cells.push_back(rotate_z(skew, 0.3));
    return mesh_of_cells(cells);
}

CellMesh axis_edge_cells() {
    std::vector<Corners> cells;
    // A vertical edge (corners 0 and 4) on the axis.
    cells.push_back(box_cell({0, 0, 0}, {0.5, 0.5, 1}));
    cells.push_back(rotate_z(box_cell({0, 0, 0}, {0.5, 0.5, 1}), 2.0));
    // A horizontal edge crossing the axis: the bottom edge from (−1, 0) to (1, 0).
    Corners c = box_cell({-1, 0, 0}, {1, 1, 1});
    for (int i = 4; i < 8; ++i) c[i].y += 0.5;  // the rest of the cell leans away
    cells.push_back(c);
    // An edge passing the axis at 1e-6: not on it.
    cells.push_back(box_cell({-1, 1e-6, 0}, {1, 0.5, 1}));
    return mesh_of_cells(cells);
}

CellMesh axis_face_cells() {
    std::vector<Corners> cells;
    // The face x = 0 of [0,1]×[−1,1]×[0,1] contains the axis segment z ∈ [0,1].
    cells.push_back(box_cell({0, -1, 0}, {1, 1, 1}));
    cells.push_back(rotate_z(box_cell({0, -1, 0}, {0.3, 2, 4}), 0.9));
    // A bottom face (horizontal) that the axis pierces at its centre.
    Corners c = box_cell({-1, -1, 0}, {1, 1, 1});
    for (int i = 4; i < 8; ++i) c[i] = c[i] + Vec3d{3, 0, 0};  // top face far off the axis
    cells.push_back(c);
    return mesh_of_cells(cells);
}

CellMesh seam_hair_cells() {
    std::vector<Corners> cells;
    cells.push_back(sector_cell(1, 2, -1e-7, 1e-7, 0, 1));
    cells.push_back(sector_cell(1000, 1000.5, -1e-7, 1e-7, 0, 1));
    cells.push_back(sector_cell(1, 1.5, -0.3, 0.2, 0, 1));
    // Just short of the seam on either side, by a hair.
    cells.push_back(sector_cell(1, 2, 2 * kPi - 1e-3, 2 * kPi - 2e-7, 0, 1));
    cells.push_back(sector_cell(1, 2, 2e-7, 1e-3, 0, 1));
    // Corners exactly on the positive x axis (θ = 0) with the cell below it.
    cells.push_back(box_cell({1, -0.5, 0}, {2, 0, 1}));
    return mesh_of_cells(cells);
}

CellMesh c_shaped_cells() {
    // Corner angle 20°·u + 50°·v + 120°·w: the faces span 70°, 140° and 170° (each hull misses
    // the axis), the cell 190°; radius 1 + u, height w. Valid: the Jacobian is positive on a
    // 9³ grid (checked when the case was designed; the tests check the flags).
    std::vector<Corners> cells;
    const double deg = kPi / 180;
    for (double r0 : {1.0, 5.0}) {
        Corners c;
        for (int i = 0; i < 8; ++i) {
            const auto& uvw = kHexCornerUvw[i];
            const double t = deg * (20 * uvw[0] + 50 * uvw[1] + 120 * uvw[2]) + 0.4;
            const double r = r0 * (1 + uvw[0]);
            c[i] = {r * std::cos(t), r * std::sin(t), r0 * uvw[2]};
        }
        cells.push_back(c);
    }
    return mesh_of_cells(cells);
}

CellMesh twisted_cells(std::size_t count, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<Corners> cells;
    while (cells.size() < count) {
        const double dist = 0.6 + 0.9 * unit(rng), phi = 2 * kPi * unit(rng);
        const double twist = (unit(rng) - 0.5) * 1.4;
        Corners c = box_cell({-0.5, -0.5, 0}, {0.5, 0.5, 1});
        const Corners top = rotate_z(c, twist);
        for (int i = 4; i < 8; ++i) c[i] = top[i];
        for (Vec3d& p : c) p = p + Vec3d{(unit(rng) - 0.5) * 0.5, (unit(rng) - 0.5) * 0.5, (unit(rng) - 0.5) * 0.3};
        c = translate(rotate_z(c, unit(rng) * 2 * kPi), {dist * std::cos(phi), dist * std::sin(phi), 0});
        cells.push_back(c);
    }
    return mesh_of_cells(cells);
}

CellMesh needle_pancake_cells() {
    std::vector<Corners> cells;
    cells.push_back(box_cell({1, 0, 0}, {1 + 1e-6, 1e-6, 1}));              // needle along h
    cells.push_back(sector_cell(1, 1 + 1e-6, 0.2, 1.2, 0, 1e-6));           // needle along θ
    cells.push_back(box_cell({0.5, 0.5, 0}, {1.5, 0.5 + 1e-6, 1e-6}));      // needle along x
    cells.push_back(box_cell({-1, 2, 0}, {1, 4, 2e-6}));                    // pancake in XY
    cells.push_back(sector_cell(3, 3 + 2e-6, 0.5, 2.5, 0, 2));              // pancake on a cylinder
    cells.push_back(box_cell({-1, -1, 0}, {1, 1, 2e-6}));                   // pancake through the axis
    return mesh_of_cells(cells);
}

CellMesh tiny_far_cells() {
    std::vector<Corners> cells;
    for (int k = 0; k < 8; ++k) {
        const double t = 0.37 + 0.8 * k;
        cells.push_back(sector_cell(1e4, 1e4 + 1e-6, t, t + 1e-10, 0, 1e-6));
        cells.push_back(translate(box_cell({0, 0, 0}, {1e-6, 1e-6, 1e-6}),
                                  {1e4 * std::cos(t), 1e4 * std::sin(t), 1e4}));
    }
    // Just resolvable: size 5e-3 at radius 1e4 (float spacing there is 1e-3).
    cells.push_back(sector_cell(1e4, 1e4 + 5e-3, 1.0, 1.0 + 5e-7, 0, 5e-3));
    return mesh_of_cells(cells);
}

CellMesh degenerate_inverted_cells() {
    std::vector<Corners> cells;
    Corners flat = box_cell({1, 0, 0}, {2, 1, 1});
    for (int i = 4; i < 8; ++i) flat[i].z = 1e-16;  // flattened to (almost) nothing
    cells.push_back(flat);
    Corners collapsed = box_cell({1, 1, 0}, {2, 2, 1});
    for (int i = 1; i < 8; ++i) collapsed[i] = collapsed[0];  // a point
    cells.push_back(collapsed);
    Corners edge_collapsed = box_cell({-2, 1, 0}, {-1, 2, 1});
    edge_collapsed[1] = edge_collapsed[0];
    edge_collapsed[5] = edge_collapsed[4];  // a prism, valid
    cells.push_back(edge_collapsed);
    Corners inverted = box_cell({1, -1, 0}, {2, 0, 1});
    inverted[6] = {0.6, -1.4, -0.2};  // pushed through the opposite corner
    cells.push_back(inverted);
    Corners bowtie = box_cell({-1, -2, 0}, {0.5, -1, 1});
    std::swap(bowtie[6], bowtie[7]);  // top face self-intersecting
    cells.push_back(bowtie);
    Corners near_axis_inverted = box_cell({0.05, 0.05, 0}, {1, 1, 1});
    near_axis_inverted[2] = {-0.3, -0.2, 0.1};
    cells.push_back(near_axis_inverted);
    Corners mirrored = box_cell({3, 3, 0}, {4, 4, 1});
    for (int i = 0; i < 4; ++i) std::swap(mirrored[i], mirrored[i + 4]);  // negative Jacobian everywhere
    cells.push_back(mirrored);
    // Positive Jacobian at the 8 corners (≥ 1/16) and the centre, negative between them (about
    // −0.19 on a 11³ grid): valid by sampling, invalid by the certificate. Dyadic corners, exact
    // in float32; found by a random search over perturbed unit cubes.
    Corners folded_between = {{{0.5, 0.625, 0.75}, {0.75, 0.125, 0.25}, {0.75, 1.0, 0.125}, {0.375, 0.25, 0.75},
                               {0.0, 0.125, 0.75}, {1.5, 0.375, 1.125}, {1.5, 0.75, 1.375}, {-0.375, 0.875, 1.875}}};
    cells.push_back(translate(folded_between, {6, 6, 0}));
    return mesh_of_cells(cells);
}

CellMesh huge_cells() {
    const double big = 0x1p39;
    std::vector<Corners> cells;
    cells.push_back(box_cell({big, big, -big}, {2 * big, 1.5 * big, big}));
    cells.push_back(sector_cell(0.5 * big, big, 2.0, 3.5, -2 * big, -big));
    cells.push_back(box_cell({-big, -big, 0}, {2 * big, 2 * big, 1}));  // through the axis
    return mesh_of_cells(cells);
}

HexMesh far_tilted_mesh(Vec3d& axis_origin, Vec3d& axis_direction) {
    axis_origin = {1e6, -2e6, 3e5};
    axis_direction = {0.3, -0.2, 1.0};
    const double len = length(axis_direction);
    const Vec3d e3 = (1 / len) * axis_direction;
    const Vec3d e1 = [&] {
        Vec3d s{1, 0, 0};
        s = s - dot(s, e3) * e3;
        return (1 / length(s)) * s;
    }();
    const Vec3d e2 = cross(e3, e1);
    HexMesh mesh;
    mesh.name = "far tilted";
    const std::size_t nt = 12, nr = 2, nh = 2;
    for (std::size_t k = 0; k <= nh; ++k)
        for (std::size_t j = 0; j < nt; ++j)
            for (std::size_t i = 0; i <= nr; ++i) {
                const double r = 0.5 + 0.25 * static_cast<double>(i), t = 2 * kPi * static_cast<double>(j) / nt;
                const double h = 0.4 * static_cast<double>(k);
                mesh.vertices.push_back(axis_origin + (r * std::cos(t)) * e1 + (r * std::sin(t)) * e2 + h * e3);
            }
    const auto id = [&](std::size_t i, std::size_t j, std::size_t k) {
        return static_cast<std::uint32_t>((k * nt + j % nt) * (nr + 1) + i);
    };
    for (std::size_t k = 0; k < nh; ++k)
        for (std::size_t j = 0; j < nt; ++j)
            for (std::size_t i = 0; i < nr; ++i)
                mesh.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                                      id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
    return mesh;
}

namespace {

// Hexes of a structured (ni+1)×(nj+1)×(nk+1) vertex grid; `wrap_j` closes the j direction.
std::vector<Hex> structured_hexes(std::size_t ni, std::size_t nj, std::size_t nk, bool wrap_j) {
    const std::size_t vj = wrap_j ? nj : nj + 1;
    const auto id = [&](std::size_t i, std::size_t j, std::size_t k) {
        return static_cast<std::uint32_t>((k * vj + (wrap_j ? j % nj : j)) * (ni + 1) + i);
    };
    std::vector<Hex> hexes;
    for (std::size_t k = 0; k < nk; ++k)
        for (std::size_t j = 0; j < nj; ++j)
            for (std::size_t i = 0; i < ni; ++i)
                hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
                                 id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
    return hexes;
}

}  // namespace

StructuredMesh pipe_mesh(std::size_t nr, std::size_t ntheta, std::size_t nh, double jitter, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> sym(-1, 1);
    StructuredMesh out{{}, nr, ntheta, nh};
    for (std::size_t k = 0; k <= nh; ++k)
        for (std::size_t j = 0; j < ntheta; ++j)
            for (std::size_t i = 0; i <= nr; ++i) {
                double r = 1 + static_cast<double>(i) / static_cast<double>(nr);
                double t = 2 * kPi * static_cast<double>(j) / static_cast<double>(ntheta);
                double h = static_cast<double>(k) / static_cast<double>(nh);
                const bool interior = i > 0 && i < nr && k > 0 && k < nh;
                if (interior) {
                    r += jitter * sym(rng) / static_cast<double>(nr);
                    t += jitter * sym(rng) * 2 * kPi / static_cast<double>(ntheta);
                    h += jitter * sym(rng) / static_cast<double>(nh);
                }
                out.mesh.positions.push_back(to_float({r * std::cos(t), r * std::sin(t), h}));
            }
    out.mesh.hexes = structured_hexes(nr, ntheta, nh, true);
    return out;
}

StructuredMesh axis_block_mesh(std::size_t n, std::size_t nh, double jitter, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> sym(-1, 1);
    StructuredMesh out{{}, n, n, nh};
    const double step = 2.0 / static_cast<double>(n);
    for (std::size_t k = 0; k <= nh; ++k)
        for (std::size_t j = 0; j <= n; ++j)
            for (std::size_t i = 0; i <= n; ++i) {
                Vec3d p{-1 + step * static_cast<double>(i), -1 + step * static_cast<double>(j),
                        static_cast<double>(k) / static_cast<double>(nh)};
                const bool interior = i > 0 && i < n && j > 0 && j < n && k > 0 && k < nh;
                const bool on_axis = 2 * i == n && 2 * j == n;
                if (interior && !on_axis)
                    p = p + Vec3d{jitter * step * sym(rng), jitter * step * sym(rng),
                                  jitter * sym(rng) / static_cast<double>(nh)};
                out.mesh.positions.push_back(to_float(p));
            }
    out.mesh.hexes = structured_hexes(n, n, nh, false);
    return out;
}

}  // namespace cylacc::corpus
