#pragma once
// The Embree peer a user would pick for point location in a hexahedral mesh: Embree 3's BVH over
// the cells' stored float AABBs (the boxes cylacc's Cartesian structures are built on,
// format/geometry/cell_bounds.h), queried with rtcPointQuery at radius 0, each candidate tested
// with cylacc's float predicate as the structures test it (locate_test_cell,
// format/geometry/locate.h), stopping at the first containing cell. With the hint, each thread
// first re-tests the cell that held its previous point, as vtkProbeFilter does, and queries only
// when that cell does not hold the point.
//
// What this relies on, as Embree 3.13 documents it:
// - rtcPointQuery(3): the callback "will be called for all primitives in a leaf node of the BVH
//   even if the primitive is outside the query domain", so it tests the cell's box itself before
//   the predicate, as a structure's leaf test does.
// - rtcPointQuery(3): the radius, in [0, ∞], may only be decreased inside the callback; at 0 it
//   cannot be, so nothing ends the traversal early. After the first containing cell the callback
//   returns at once, so no further predicate runs; the remaining nodes that hold the point are
//   still visited. The callback returns false because it never changes the radius (true asks
//   Embree to recompute its culling radius, nothing more).
// - rtcSetSceneBuildQuality(3): RTC_BUILD_QUALITY_HIGH, "better rendering performance but slower
//   scene commit times": the queries are what is timed; the build is reported beside them.
// - rtcSetDeviceMemoryMonitorFunction(3): the device reports each allocation and release; the sum
//   over the build is the scene's memory, to which the peer's own copy of the boxes is added.
#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <span>
#include <sys/types.h>
#include <vector>

#include "format/common/parallel.h"
#include "format/geometry/cell_bounds.h"
#include "format/geometry/cell_mesh.h"
#include "format/geometry/locate.h"
#include "preprocess/oracles/embree_device.h"

namespace cylacc::bench {

class EmbreePointQuery {
public:
    // Builds the scene over `boxes` (one per cell of `mesh`, which must outlive the peer) on the
    // device's threads (Embree's default: all hardware threads).
    EmbreePointQuery(const CellMeshView& mesh, std::span<const CellBounds<float>> bounds) : mesh_(mesh) {
        boxes_.reserve(bounds.size());
        for (const CellBounds<float>& b : bounds) boxes_.push_back(b.box);
        RTCDevice device = device_.get();
        rtcSetDeviceMemoryMonitorFunction(device, &EmbreePointQuery::on_memory, &embree_bytes_);
        scene_ = rtcNewScene(device);
        rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
        RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(geometry, static_cast<unsigned>(boxes_.size()));
        rtcSetGeometryUserData(geometry, this);  // the bounds function's geometryUserPtr
        rtcSetGeometryBoundsFunction(geometry, &EmbreePointQuery::box_of, nullptr);
        rtcCommitGeometry(geometry);
        rtcAttachGeometry(scene_, geometry);
        rtcReleaseGeometry(geometry);
        rtcCommitScene(scene_);
        device_.check("building the point-query peer's scene");
    }
    ~EmbreePointQuery() {
        if (scene_) rtcReleaseScene(scene_);
    }
    EmbreePointQuery(const EmbreePointQuery&) = delete;
    EmbreePointQuery& operator=(const EmbreePointQuery&) = delete;

    // The scene's bytes as Embree reports them, and the peer's copy of the boxes.
    std::uint64_t bytes() const {
        return static_cast<std::uint64_t>(std::max<long long>(0, embree_bytes_.load())) + boxes_.size() * sizeof(AabbF);
    }

    // The first cell found that contains p, or kNoCell; `hint` (kNoCell for none) is tested first.
    std::uint32_t locate(Vec3f p, std::uint32_t hint, LocateCounters& c) const {
        ++c.queries;
        if (hint != kNoCell && box_holds(boxes_[hint], p) && locate_test_cell(mesh_, hint, p, c)) {
            ++c.found;
            return hint;
        }
        Query q{this, p, hint, kNoCell, &c};
        RTCPointQuery query;
        query.x = p.x;
        query.y = p.y;
        query.z = p.z;
        query.radius = 0.0f;  // the boxes that hold p, and only those
        query.time = 0.0f;
        RTCPointQueryContext context;
        rtcInitPointQueryContext(&context);
        rtcPointQuery(scene_, &query, &context, &EmbreePointQuery::test_candidate, &q);
        if (q.answer != kNoCell) ++c.found;
        return q.answer;
    }

    // Locates points[i] into out[i] on `threads` threads, in chunks as the structures' batches
    // take them (format/geometry/locate.h); with `hinted`, each worker's previous answer is its
    // next point's hint.
    LocateCounters locate_batch(std::span<const Vec3f> points, std::span<std::uint32_t> out, unsigned threads,
                                bool hinted) const {
        constexpr std::size_t kChunk = 1024;
        const unsigned workers = resolve_thread_count(threads);
        std::vector<LocateCounters> per_worker(workers);
        std::vector<std::uint32_t> hints(workers, kNoCell);
        parallel_chunks(points.size(), workers, kChunk, [&](std::size_t begin, std::size_t end, unsigned worker) {
            LocateCounters local;
            std::uint32_t hint = hints[worker];
            for (std::size_t i = begin; i < end; ++i) {
                out[i] = locate(points[i], hinted ? hint : kNoCell, local);
                hint = out[i];
            }
            hints[worker] = hint;
            per_worker[worker] += local;
        });
        LocateCounters total;
        for (const LocateCounters& c : per_worker) total += c;
        return total;
    }

private:
    struct Query {
        const EmbreePointQuery* peer;
        Vec3f p;
        std::uint32_t skip;    // the hint, already tested
        std::uint32_t answer;  // the first containing cell, once found
        LocateCounters* counters;
    };

    static bool box_holds(const AabbF& b, Vec3f p) {
        return b.lo.x <= p.x && p.x <= b.hi.x && b.lo.y <= p.y && p.y <= b.hi.y && b.lo.z <= p.z && p.z <= b.hi.z;
    }

    static bool test_candidate(RTCPointQueryFunctionArguments* args) {
        Query& q = *static_cast<Query*>(args->userPtr);
        const std::uint32_t cell = args->primID;
        if (q.answer != kNoCell || cell == q.skip || !box_holds(q.peer->boxes_[cell], q.p)) return false;
        if (locate_test_cell(q.peer->mesh_, cell, q.p, *q.counters)) q.answer = cell;
        return false;
    }

    static void box_of(const RTCBoundsFunctionArguments* args) {
        const AabbF& b = static_cast<const EmbreePointQuery*>(args->geometryUserPtr)->boxes_[args->primID];
        *args->bounds_o = {b.lo.x, b.lo.y, b.lo.z, 0.0f, b.hi.x, b.hi.y, b.hi.z, 0.0f};
    }

    static bool on_memory(void* total, ssize_t bytes, bool /*post*/) {
        static_cast<std::atomic<long long>*>(total)->fetch_add(static_cast<long long>(bytes));
        return true;  // never cancels, so every report is an allocation or release that happened
    }

    CellMeshView mesh_;
    std::vector<AabbF> boxes_;
    std::atomic<long long> embree_bytes_{0};
    EmbreeDevice device_;
    RTCScene scene_ = nullptr;
};

}  // namespace cylacc::bench
