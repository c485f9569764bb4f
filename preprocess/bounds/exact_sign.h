#pragma once
// Exact signs of the 2×2 expressions the bounds decide with: a·d − b·c and a·b + c·d, for
// finite doubles whose products neither overflow nor fall below 2^-969 (so that the FMA
// residual of each product is exact). Each product is split into p + e exactly (two-product
// by FMA), the four terms summed into a non-overlapping expansion by two-sum (Shewchuk,
// "Adaptive Precision Floating-Point Arithmetic", 1997, Grow-Expansion), and the sign of an
// expansion is the sign of its largest component.
#include <array>
#include <cmath>

namespace cylacc {

namespace exact_detail {

inline void two_sum(double a, double b, double& s, double& e) {
    s = a + b;
    const double bv = s - a;
    const double av = s - bv;
    e = (a - av) + (b - bv);
}

inline int sign_of_sum(const std::array<double, 4>& terms) {
    std::array<double, 4> h{};
    int n = 0;
    for (double t : terms) {
        double q = t;
        for (int i = 0; i < n; ++i) {
            double s, e;
            two_sum(q, h[i], s, e);
            h[i] = e;
            q = s;
        }
        h[n++] = q;
    }
    for (int i = n - 1; i >= 0; --i)
        if (h[i] != 0) return h[i] > 0 ? 1 : -1;
    return 0;
}

}  // namespace exact_detail

// sign(a·d − b·c)
inline int sign_det2(double a, double b, double c, double d) {
    const double p = a * d, q = b * c;
    return exact_detail::sign_of_sum({p, std::fma(a, d, -p), -q, -std::fma(b, c, -q)});
}

// sign(a·b + c·d)
inline int sign_dot2(double a, double b, double c, double d) {
    const double p = a * b, q = c * d;
    return exact_detail::sign_of_sum({p, std::fma(a, b, -p), q, std::fma(c, d, -q)});
}

}  // namespace cylacc
