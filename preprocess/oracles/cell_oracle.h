#pragma once
// The cell oracle: which cells contain a point, answered independently of cylacc's own
// structures. Embree (a BVH it builds and traverses itself) finds the cells whose box holds the
// point, and the double-precision predicate (format/geometry/hex_predicate.h, τ = 2^-30) decides each.
// Nothing of the structures' bounds or code is used: the boxes come from the float32 positions
// taken exactly as doubles, grown here so that they hold every point the double predicate
// accepts, then rounded outward to float so that Embree's float boxes never miss one.
//
// "First containing cell" is the lowest cell index among the containing cells — the answer the
// grids and brute force give (format/geometry/locate.h). Cells that touch share their faces, and the
// predicate's tolerance makes a point on a shared face belong to both, so a BVH may answer
// another containing cell; compare it with containing(), not with first().
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "format/geometry/cell_mesh.h"
#include "format/common/counters.h"
#include "format/geometry/vec3.h"

namespace cylacc {

// The value query_batch writes for a point no cell contains; equal to format/geometry/locate.h's kNoCell.
inline constexpr std::uint32_t kOracleNoCell = 0xffffffffu;

struct CellOracleConfig {
    unsigned threads = 0;  // threads of query_batch when the call does not say; 0 = all hardware threads
};

struct CellOracleCounters {
    std::uint64_t queries = 0;
    std::uint64_t found = 0;           // points some cell contains
    std::uint64_t shared = 0;          // points two or more cells contain (on a shared face or edge)
    std::uint64_t cells_tested = 0;    // predicate calls, i.e. cells whose Embree box held the point
    std::uint64_t not_converged = 0;   // predicate gave up: counted as "not inside"

    static constexpr auto fields() {
        using C = CellOracleCounters;
        return std::tuple{&C::queries, &C::found, &C::shared, &C::cells_tested, &C::not_converged};
    }
    CellOracleCounters& operator+=(const CellOracleCounters& o) { return add_counters(*this, o); }
    friend bool operator==(const CellOracleCounters&, const CellOracleCounters&) = default;
};

class CellOracle {
public:
    // Builds the Embree scene over every cell of `mesh`, which must outlive the oracle. Throws
    // InputError("cell mesh", ...) for an index out of range or a position that is not finite,
    // and std::runtime_error if Embree fails.
    explicit CellOracle(const CellMeshView& mesh, const CellOracleConfig& config = {});
    ~CellOracle();
    CellOracle(CellOracle&&) noexcept;
    CellOracle& operator=(CellOracle&&) noexcept;

    // Every cell whose double predicate accepts p, ascending. Thread-safe.
    std::vector<std::uint32_t> containing(Vec3d p, CellOracleCounters* counters = nullptr) const;
    // The lowest-numbered containing cell. Thread-safe.
    std::optional<std::uint32_t> first(Vec3d p, CellOracleCounters* counters = nullptr) const;

    // first() of each point into first_out[i] (kOracleNoCell for none), on `threads` threads
    // (0: the config's). Returns the counters summed over the batch.
    CellOracleCounters query_batch(std::span<const Vec3f> points, std::span<std::uint32_t> first_out,
                                   unsigned threads = 0) const;
    // containing() of each point: the cells of point i are cells[offsets[i] .. offsets[i+1]).
    CellOracleCounters query_batch_all(std::span<const Vec3f> points, std::vector<std::uint32_t>& offsets,
                                       std::vector<std::uint32_t>& cells, unsigned threads = 0) const;

    const CellMeshView& mesh() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace cylacc
