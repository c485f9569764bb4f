#include "preprocess/structures/binned_sah_builder.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <limits>
#include <thread>
#include <vector>

#include "format/common/error.h"
#include "format/common/parallel.h"
#include "preprocess/structures/structure_boxes.h"

namespace cylacc {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kMaxBins = 256;

std::uint32_t ceil_log2(std::uint64_t n) {
    std::uint32_t k = 0;
    while ((std::uint64_t{1} << k) < n) ++k;
    return k;
}

struct Bin {
    Box3f box, cbox;
    std::uint32_t count = 0;
};

struct Split {
    int axis = -1;
    std::uint32_t bins = 0;  // bins used for this node
    std::uint32_t bin = 0;   // left side: bins [0, bin)
    Box3f left_box, left_cbox, right_box, right_cbox;
};

class Builder {
public:
    Builder(const Box3f* boxes, const Vec3f* centroids, std::uint32_t* perm, StructureSpace space,
            const StructureParams& p, unsigned workers)
        : boxes_(boxes), centroids_(centroids), perm_(perm), space_(space), p_(p),
          bins_(std::clamp<std::uint32_t>(p.bvh_bins, 2, kMaxBins)), workers_(workers) {}

    std::uint32_t max_depth() const { return max_depth_.load(); }

    // Appends the subtree over perm[b, e) to `out` in depth-first order, indices local to `out`.
    void build(std::uint32_t b, std::uint32_t e, const Box3f& box, const Box3f& cbox,
               std::uint32_t depth, std::vector<BvhNode>& out) {
        const auto idx = static_cast<std::uint32_t>(out.size());
        out.push_back({box.lo, 0, box.hi, 0});
        const std::uint32_t n = e - b;
        if (n <= std::max<std::uint32_t>(1, p_.bvh_leaf_size)) {
            out[idx].index = b;
            out[idx].count = n;
            std::uint32_t seen = max_depth_.load();
            while (depth > seen && !max_depth_.compare_exchange_weak(seen, depth)) {}
            return;
        }
        Split s;
        // Near the depth limit, median splits keep every leaf within kBvhMaxDepth levels.
        const bool force_median = depth + ceil_log2(n) + 2 >= kBvhMaxDepth;
        std::uint32_t mid = b;
        if (!force_median && find_sah_split(b, e, cbox, s)) {
            mid = partition(b, e, cbox, s);
        }
        if (mid == b || mid == e) mid = median_split(b, e, cbox, s);

        if (n >= p_.bvh_parallel_subtree_min && acquire_worker()) {
            // The left subtree on a new thread. What either side throws (an allocation failing
            // on a huge mesh) reaches the caller after the join: a thread that ends by an
            // exception, or one still joinable while the stack unwinds, would terminate.
            std::vector<BvhNode> left;
            std::exception_ptr left_error;
            std::thread t([&] {
                try {
                    left.reserve(2 * std::size_t{mid - b});
                    build(b, mid, s.left_box, s.left_cbox, depth + 1, left);
                } catch (...) {
                    left_error = std::current_exception();
                }
                active_.fetch_sub(1);
            });
            std::vector<BvhNode> right;
            try {
                right.reserve(2 * std::size_t{e - mid});
                build(mid, e, s.right_box, s.right_cbox, depth + 1, right);
            } catch (...) {
                t.join();
                throw;
            }
            t.join();
            if (left_error) std::rethrow_exception(left_error);
            splice(out, left, idx + 1);
            out[idx].index = static_cast<std::uint32_t>(out.size());
            splice(out, right, out[idx].index);
        } else {
            build(b, mid, s.left_box, s.left_cbox, depth + 1, out);
            out[idx].index = static_cast<std::uint32_t>(out.size());
            build(mid, e, s.right_box, s.right_cbox, depth + 1, out);
        }
    }

private:
    bool acquire_worker() {
        if (active_.fetch_add(1) < workers_) return true;
        active_.fetch_sub(1);
        return false;
    }

    static void splice(std::vector<BvhNode>& out, const std::vector<BvhNode>& part, std::uint32_t base) {
        for (BvhNode node : part) {
            if (!node.is_leaf()) node.index += base;
            out.push_back(node);
        }
    }

    static std::uint32_t bin_of(float c, float lo, float inv, std::uint32_t nb) {
        const float t = (c - lo) * inv;
        if (!(t > 0.0f)) return 0;
        const auto i = static_cast<std::uint32_t>(std::min(t, static_cast<float>(nb - 1)));
        return std::min(i, nb - 1);
    }
    static float inv_extent(const Box3f& cbox, int a, std::uint32_t bins) {
        const float d = cbox.hi[a] - cbox.lo[a];
        return d > 0.0f ? static_cast<float>(bins) / d : 0.0f;
    }

    bool find_sah_split(std::uint32_t b, std::uint32_t e, const Box3f& cbox, Split& best) const {
        // Small nodes get fewer bins: resetting and sweeping them costs more than binning.
        const std::uint32_t nb = std::min(bins_, std::max(4u, e - b));
        best.bins = nb;
        // Per-thread scratch, reset only as far as used: this runs once per internal node.
        thread_local std::vector<Bin> scratch(3 * kMaxBins);
        Bin* bins[3] = {scratch.data(), scratch.data() + kMaxBins, scratch.data() + 2 * kMaxBins};
        for (int a = 0; a < 3; ++a) std::fill(bins[a], bins[a] + nb, Bin{});
        float inv[3];
        for (int a = 0; a < 3; ++a) inv[a] = inv_extent(cbox, a, nb);
        for (std::uint32_t i = b; i < e; ++i) {
            const std::uint32_t p = perm_[i];
            const Vec3f c = centroids_[p];
            for (int a = 0; a < 3; ++a) {
                if (inv[a] == 0.0f) continue;
                Bin& bin = bins[a][bin_of(c[a], cbox.lo[a], inv[a], nb)];
                bin.box.grow(boxes_[p]);
                bin.cbox.grow(c);
                ++bin.count;
            }
        }
        double best_cost = std::numeric_limits<double>::infinity();
        double right_area[kMaxBins];
        std::uint32_t right_count[kMaxBins];
        for (int a = 0; a < 3; ++a) {
            if (inv[a] == 0.0f) continue;
            Box3f acc;
            std::uint32_t cnt = 0;
            for (std::uint32_t k = nb; k-- > 1;) {
                acc.grow(bins[a][k].box);
                cnt += bins[a][k].count;
                right_area[k] = box_area(acc, space_);
                right_count[k] = cnt;
            }
            acc = Box3f{};
            cnt = 0;
            for (std::uint32_t k = 1; k < nb; ++k) {
                acc.grow(bins[a][k - 1].box);
                cnt += bins[a][k - 1].count;
                if (cnt == 0 || right_count[k] == 0) continue;
                const double cost = box_area(acc, space_) * cnt + right_area[k] * right_count[k];
                if (cost < best_cost) {
                    best_cost = cost;
                    best.axis = a;
                    best.bin = k;
                }
            }
        }
        if (best.axis < 0) return false;
        const int a = best.axis;
        for (std::uint32_t k = 0; k < nb; ++k) {
            Box3f& box = k < best.bin ? best.left_box : best.right_box;
            Box3f& cb = k < best.bin ? best.left_cbox : best.right_cbox;
            if (bins[a][k].count == 0) continue;
            box.grow(bins[a][k].box);
            cb.grow(bins[a][k].cbox);
        }
        return true;
    }

    std::uint32_t partition(std::uint32_t b, std::uint32_t e, const Box3f& cbox, const Split& s) {
        const int a = s.axis;
        const float inv = inv_extent(cbox, a, s.bins);
        const float lo = cbox.lo[a];
        std::uint32_t* mid = std::partition(perm_ + b, perm_ + e, [&](std::uint32_t p) {
            return bin_of(centroids_[p][a], lo, inv, s.bins) < s.bin;
        });
        return static_cast<std::uint32_t>(mid - perm_);
    }

    // Object median along the widest centroid axis: the fallback when every centroid falls
    // in one bin, and the rule near the depth limit.
    std::uint32_t median_split(std::uint32_t b, std::uint32_t e, const Box3f& cbox, Split& s) {
        int a = 0;
        for (int k = 1; k < 3; ++k)
            if (cbox.hi[k] - cbox.lo[k] > cbox.hi[a] - cbox.lo[a]) a = k;
        const std::uint32_t mid = b + (e - b) / 2;
        std::nth_element(perm_ + b, perm_ + mid, perm_ + e, [&](std::uint32_t x, std::uint32_t y) {
            return centroids_[x][a] < centroids_[y][a];
        });
        s = Split{};
        s.axis = a;
        for (std::uint32_t i = b; i < e; ++i) {
            const std::uint32_t p = perm_[i];
            (i < mid ? s.left_box : s.right_box).grow(boxes_[p]);
            (i < mid ? s.left_cbox : s.right_cbox).grow(centroids_[p]);
        }
        return mid;
    }

    const Box3f* boxes_;
    const Vec3f* centroids_;
    std::uint32_t* perm_;
    StructureSpace space_;
    StructureParams p_;
    std::uint32_t bins_;
    unsigned workers_;
    std::atomic<unsigned> active_{1};
    std::atomic<std::uint32_t> max_depth_{0};
};

}  // namespace

Bvh build_binned_sah_bvh(std::span<const CellBounds<float>> bounds, StructureSpace space,
                         const StructureParams& params) {
    const auto start_time = Clock::now();
    const unsigned workers = resolve_thread_count(params.threads);
    Bvh bvh;
    bvh.source_cells = bounds.size();
    bvh.header.space = static_cast<std::uint32_t>(space);

    // One primitive per box: seam-split cells give two, with the same cell index.
    std::vector<std::uint32_t> first(bounds.size() + 1, 0);
    std::uint64_t total = 0;
    for (std::size_t c = 0; c < bounds.size(); ++c) {
        first[c] = static_cast<std::uint32_t>(std::min<std::uint64_t>(total, 0xffffffffu));
        total += (space == StructureSpace::kCylindrical && bounds[c].cyl_count == 2) ? 2 : 1;
    }
    if (total >= (std::uint64_t{1} << 31))
        throw InputError("bvh", "more than 2^31 bounding volumes");
    first[bounds.size()] = static_cast<std::uint32_t>(total);
    const auto m = static_cast<std::uint32_t>(total);

    std::vector<Box3f> boxes(m);
    std::vector<Vec3f> centroids(m);
    std::vector<std::uint32_t> cell_of(m), perm(m);
    std::vector<Box3f> part_box(workers), part_cbox(workers);
    parallel_slices(bounds.size(), workers, [&](std::size_t b, std::size_t e, unsigned w) {
        Box3f acc, cacc;
        Box3f two[2];
        for (std::size_t c = b; c < e; ++c) {
            const int k = structure_boxes(bounds[c], space, two);
            for (int j = 0; j < k; ++j) {
                const std::uint32_t p = first[c] + static_cast<std::uint32_t>(j);
                boxes[p] = two[j];
                centroids[p] = two[j].centroid();
                cell_of[p] = static_cast<std::uint32_t>(c);
                perm[p] = p;
                acc.grow(two[j]);
                cacc.grow(centroids[p]);
            }
        }
        part_box[w] = acc;
        part_cbox[w] = cacc;
    });
    Box3f box, cbox;
    for (unsigned w = 0; w < workers; ++w) {
        box.grow(part_box[w]);
        cbox.grow(part_cbox[w]);
    }

    if (m == 0) {
        bvh.build_seconds = std::chrono::duration<double>(Clock::now() - start_time).count();
        return bvh;
    }
    Builder builder(boxes.data(), centroids.data(), perm.data(), space, params, workers);
    bvh.nodes.reserve(2 * std::size_t{m});
    builder.build(0, m, box, cbox, 0, bvh.nodes);
    bvh.refs.resize(m);
    for (std::uint32_t i = 0; i < m; ++i) bvh.refs[i] = cell_of[perm[i]];
    bvh.header.node_count = static_cast<std::uint32_t>(bvh.nodes.size());
    bvh.header.ref_count = m;
    bvh.header.depth = builder.max_depth();
    bvh.build_seconds = std::chrono::duration<double>(Clock::now() - start_time).count();
    return bvh;
}

}  // namespace cylacc
