#pragma once
// Certified validity of a trilinear hexahedron: does the Jacobian determinant of its map
// X(u, v, w) keep one sign over the whole unit cube? The bounds rule rests on the answer (a cell
// whose map does not fold is bounded by its faces' hulls, any other only by all its corners':
// docs/DESIGN.md §1.5), and sampling the determinant at the 8 corners and the centre cannot give
// it: a determinant positive at those 9 points can still dip below zero between them.
//
// det J is a polynomial of degree ≤ 2 in each of u, v and w (each column of J is bilinear in the
// other two parameters and constant in its own), so over a box of parameter space it is a
// tri-quadratic with 27 Bernstein coefficients, and lies between the smallest and the largest of
// them (the Bernstein basis is non-negative and sums to 1). Its values at the box's 3×3×3
// points {0, ½, 1} per axis give the coefficients exactly: per axis, b₀ = f(0), b₂ = f(1),
// b₁ = 2 f(½) − (f(0) + f(1)) / 2. Then, per box:
//   - every coefficient ≥ 0 (or every one ≤ 0): the determinant keeps that sign on the box;
//   - two of the 27 values with opposite signs: the map folds (the cell is invalid);
//   - otherwise the box is split into its 8 halves, down to kValidityDepth levels.
// A cell is valid when every box keeps the one sign, invalid as soon as two values anywhere
// have opposite signs, and undecided when a box at the last level is neither (the determinant
// touches or barely crosses zero there). A determinant that is zero only where a cell's edge
// or face is collapsed (a prism-like cell) keeps its sign in the weak sense and is valid.
//
// The signs come from the number type: certify_validity<N>(corners, sign_of) takes a function
// that returns +1, −1 or 0 when the sign of a value of N is certain and kSignUnknown otherwise
// (CGAL's intervals in the bake, its exact numbers in the validator's exact pass). Parameters
// are dyadic, so they are exact in every number type.
#include <array>
#include <cstdint>

namespace cylacc {

enum class CellValidity : std::uint8_t {
    kValid,      // det J keeps one sign (≥ 0 or ≤ 0) on the whole cube, certified
    kInvalid,    // det J takes both signs: the map folds, certified
    kUndecided,  // neither could be certified within kValidityDepth subdivisions
};

const char* validity_name(CellValidity v);

// The bake's classification of a cell given in double (the float32 positions, exactly): a
// floating-point filter decides the common case of a cell that is plainly valid, CGAL's interval
// arithmetic every other (both certified; preprocess/bounds/cell_validity.cpp says why).
CellValidity certify_cell_validity(const std::array<std::array<double, 3>, 8>& corners);

// The certificate in CGAL's interval arithmetic alone: every sign it reads is the exact sign or
// unknown, so a kValid or kInvalid answer is certain (the validator's exact pass settles a
// kUndecided one in rationals).
CellValidity certify_validity_by_intervals(const std::array<std::array<double, 3>, 8>& corners);

inline constexpr int kValidityDepth = 4;  // at most 8⁴ boxes per cell; only cells near a fold go deep
inline constexpr int kSignUnknown = 2;

namespace validity_detail {

template <class N>
using Vec = std::array<N, 3>;

template <class N>
Vec<N> combine(const Vec<N>& a, const N& wa, const Vec<N>& b, const N& wb, const Vec<N>& c, const N& wc,
               const Vec<N>& d, const N& wd) {
    return {a[0] * wa + b[0] * wb + c[0] * wc + d[0] * wd, a[1] * wa + b[1] * wb + c[1] * wc + d[1] * wd,
            a[2] * wa + b[2] * wb + c[2] * wc + d[2] * wd};
}

// det J at (u, v, w) from the 12 edge vectors (corners in VTK order, e[k] as below).
template <class N>
N determinant(const std::array<Vec<N>, 12>& e, const N& u, const N& v, const N& w) {
    const N one(1);
    const N iu = one - u, iv = one - v, iw = one - w;
    // Edges along u: 0→1, 3→2, 4→5, 7→6; along v: 0→3, 1→2, 4→7, 5→6; along w: 0→4, 1→5, 2→6, 3→7.
    const Vec<N> ju = combine<N>(e[0], iv * iw, e[1], v * iw, e[2], iv * w, e[3], v * w);
    const Vec<N> jv = combine<N>(e[4], iu * iw, e[5], u * iw, e[6], iu * w, e[7], u * w);
    const Vec<N> jw = combine<N>(e[8], iu * iv, e[9], u * iv, e[10], u * v, e[11], iu * v);
    return ju[0] * (jv[1] * jw[2] - jv[2] * jw[1]) + ju[1] * (jv[2] * jw[0] - jv[0] * jw[2]) +
           ju[2] * (jv[0] * jw[1] - jv[1] * jw[0]);
}

template <class N>
std::array<Vec<N>, 12> edges(const std::array<Vec<N>, 8>& c) {
    const auto sub = [](const Vec<N>& a, const Vec<N>& b) { return Vec<N>{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
    return {sub(c[1], c[0]), sub(c[2], c[3]), sub(c[5], c[4]), sub(c[6], c[7]),  //
            sub(c[3], c[0]), sub(c[2], c[1]), sub(c[7], c[4]), sub(c[6], c[5]),  //
            sub(c[4], c[0]), sub(c[5], c[1]), sub(c[6], c[2]), sub(c[7], c[3])};
}

}  // namespace validity_detail

// corners: the cell's 8 corners in VTK order, each as 3 values of N.
template <class N, class SignOf>
CellValidity certify_validity(const std::array<std::array<N, 3>, 8>& corners, SignOf sign_of,
                              int max_depth = kValidityDepth) {
    using namespace validity_detail;
    const std::array<Vec<N>, 12> e = edges(corners);
    struct Box {
        double u, v, w;  // the box's low corner in parameter space
        int depth;       // its side is 2^-depth
    };
    std::array<Box, 7 * kValidityDepth + 1> stack;  // depth-first: at most 7 siblings wait per level
    int top = 0;
    stack[top++] = {0, 0, 0, 0};
    bool positive = false, negative = false, undecided = false;
    while (top > 0) {
        const Box box = stack[--top];
        const double h = 1.0 / double(1 << box.depth);
        std::array<N, 27> f;  // f[9a + 3b + c] at (u + a·h/2, v + b·h/2, w + c·h/2)
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                for (int c = 0; c < 3; ++c) {
                    const N& value = f[9 * a + 3 * b + c] =
                        determinant(e, N(box.u + a * h / 2), N(box.v + b * h / 2), N(box.w + c * h / 2));
                    const int s = sign_of(value);
                    positive = positive || s == 1;
                    negative = negative || s == -1;
                }
        if (positive && negative) return CellValidity::kInvalid;
        // The values to Bernstein coefficients, one axis at a time (stride 9, 3, 1).
        for (int stride : {9, 3, 1}) {
            for (int i = 0; i < 27; ++i) {
                if ((i / stride) % 3 != 0) continue;
                const N& f0 = f[i];
                const N& f2 = f[i + 2 * stride];
                f[i + stride] = N(2) * f[i + stride] - (f0 + f2) / N(2);
            }
        }
        bool all_nonnegative = true, all_nonpositive = true;
        for (const N& b : f) {
            const int s = sign_of(b);
            all_nonnegative = all_nonnegative && (s == 1 || s == 0);
            all_nonpositive = all_nonpositive && (s == -1 || s == 0);
        }
        if (all_nonnegative || all_nonpositive) continue;
        if (box.depth >= max_depth || box.depth >= kValidityDepth) {
            undecided = true;
            continue;
        }
        const double half = h / 2;
        for (int k = 0; k < 8; ++k)
            stack[top++] = {box.u + (k & 1) * half, box.v + ((k >> 1) & 1) * half, box.w + ((k >> 2) & 1) * half,
                            box.depth + 1};
    }
    return undecided ? CellValidity::kUndecided : CellValidity::kValid;
}

}  // namespace cylacc
