#include "preprocess/oracles/boundary_surface.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "format/common/error.h"
#include "format/geometry/hex.h"

namespace cylacc {
namespace {

constexpr std::uint32_t kUnset = 0xffffffffu;

using FaceIds = std::array<std::uint32_t, 4>;

FaceIds face_ids(const Hex& hex, int face) {
    FaceIds ids;
    for (int k = 0; k < 4; ++k)
        ids[static_cast<std::size_t>(k)] =
            hex[static_cast<std::size_t>(kHexFaces[static_cast<std::size_t>(face)][static_cast<std::size_t>(k)])];
    return ids;
}

FaceIds sorted(FaceIds ids) {
    std::sort(ids.begin(), ids.end());
    return ids;
}

int distinct_count(const FaceIds& sorted_ids) {
    int n = 1;
    for (std::size_t k = 1; k < 4; ++k) n += sorted_ids[k] != sorted_ids[k - 1] ? 1 : 0;
    return n;
}

// Two cells sharing a face with four distinct corners traverse it in opposite directions.
bool opposite_orientation(const FaceIds& a, const FaceIds& b) {
    for (std::size_t k = 0; k < 4; ++k)
        if (b[k] == a[0]) return b[(k + 3) % 4] == a[1];
    return false;
}

struct UnionFind {
    std::vector<std::uint32_t> parent;
    explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
    std::uint32_t find(std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void join(std::uint32_t a, std::uint32_t b) { parent[find(a)] = find(b); }
};

struct EdgeUse {
    std::uint32_t lo, hi, quad;
    int direction;  // +1 when the quad runs lo → hi
};

void count_edges_and_vertices(BoundarySurface& s) {
    BoundarySurfaceStats& st = s.stats;
    std::vector<EdgeUse> uses;
    uses.reserve(4 * s.quads.size());
    for (std::size_t q = 0; q < s.quads.size(); ++q) {
        const auto& c = s.quads[q].corners;
        for (std::size_t k = 0; k < 4; ++k) {
            const std::uint32_t a = c[k], b = c[(k + 1) % 4];
            if (a == b) continue;  // the collapsed side of a quad with a repeated corner
            uses.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(q), a < b ? 1 : -1});
        }
    }
    std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
        return x.lo != y.lo ? x.lo < y.lo : (x.hi != y.hi ? x.hi < y.hi : x.quad < y.quad);
    });
    UnionFind pieces(s.quads.size());
    for (std::size_t i = 0; i < uses.size();) {
        std::size_t j = i;
        int balance = 0;
        while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) {
            balance += uses[j].direction;
            pieces.join(uses[i].quad, uses[j].quad);
            ++j;
        }
        const std::size_t n = j - i;
        ++st.surface_edges;
        if (n == 1) ++st.open_edges;
        else if (n == 2 && balance != 0) ++st.misoriented_edges;
        else if (n > 2) ++st.nonmanifold_edges;
        i = j;
    }
    for (std::size_t q = 0; q < s.quads.size(); ++q)
        if (pieces.find(static_cast<std::uint32_t>(q)) == q) ++st.components;

    // Fans: around each vertex, quads that share an edge at that vertex are one fan.
    const std::size_t nv = s.positions.size();
    std::vector<std::uint32_t> start(nv + 1, 0);
    for (const BoundaryQuad& q : s.quads)
        for (std::uint32_t v : q.corners) ++start[v + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> incident(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t q = 0; q < s.quads.size(); ++q)
        for (std::uint32_t v : s.quads[q].corners) incident[fill[v]++] = static_cast<std::uint32_t>(q);

    std::vector<std::pair<std::uint32_t, std::uint32_t>> neighbours;  // (other end, local quad slot)
    for (std::uint32_t v = 0; v < nv; ++v) {
        const std::uint32_t b = start[v], e = start[v + 1];
        if (e - b <= 1) continue;
        neighbours.clear();
        for (std::uint32_t i = b; i < e; ++i) {
            const auto& c = s.quads[incident[i]].corners;
            for (std::size_t k = 0; k < 4; ++k) {
                if (c[k] != v) continue;
                const std::uint32_t prev = c[(k + 3) % 4], next = c[(k + 1) % 4];
                if (prev != v) neighbours.emplace_back(prev, i - b);
                if (next != v) neighbours.emplace_back(next, i - b);
            }
        }
        std::sort(neighbours.begin(), neighbours.end());
        UnionFind fan(e - b);
        for (std::size_t k = 1; k < neighbours.size(); ++k)
            if (neighbours[k].first == neighbours[k - 1].first) fan.join(neighbours[k].second, neighbours[k - 1].second);
        std::size_t fans = 0;
        for (std::uint32_t i = 0; i < e - b; ++i) {
            // A quad listing v twice (repeated corner) occupies two slots of one fan.
            if (i > 0 && incident[b + i] == incident[b + i - 1]) {
                fan.join(i, i - 1);
            }
        }
        for (std::uint32_t i = 0; i < e - b; ++i) fans += fan.find(i) == i ? 1 : 0;
        if (fans > 1) ++st.nonmanifold_vertices;
    }
    st.euler_characteristic = static_cast<long long>(nv) - static_cast<long long>(st.surface_edges) +
                              static_cast<long long>(s.quads.size());
}

}  // namespace

BoundarySurface extract_boundary_surface(const CellMeshView& mesh) {
    const std::size_t nv = mesh.positions.size();
    const std::size_t nc = mesh.hexes.size();
    for (std::size_t c = 0; c < nc; ++c)
        for (std::uint32_t v : mesh.hexes[c])
            if (v >= nv)
                throw InputError("cell mesh", "cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                                                  " of " + std::to_string(nv));

    BoundarySurface s;
    BoundarySurfaceStats& st = s.stats;
    st.cell_faces = 6 * nc;

    // Bucket the faces by their lowest vertex id (a counting sort), so that matching needs no
    // hash table: two copies of a face always land in the same small bucket.
    std::vector<std::uint32_t> start(nv + 1, 0);
    for (std::size_t c = 0; c < nc; ++c)
        for (int f = 0; f < 6; ++f) {
            const FaceIds key = sorted(face_ids(mesh.hexes[c], f));
            if (distinct_count(key) < 3) continue;
            ++start[key[0] + 1];
        }
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<std::uint32_t> faces(start.back());  // cell·6 + face
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t c = 0; c < nc; ++c)
            for (int f = 0; f < 6; ++f) {
                const FaceIds key = sorted(face_ids(mesh.hexes[c], f));
                if (distinct_count(key) < 3) {
                    ++st.collapsed_faces;
                    continue;
                }
                faces[fill[key[0]]++] = static_cast<std::uint32_t>(6 * c + static_cast<std::size_t>(f));
            }
    }

    std::vector<std::uint32_t> boundary;  // cell·6 + face, used once
    std::vector<std::pair<FaceIds, std::uint32_t>> bucket;
    for (std::size_t v = 0; v < nv; ++v) {
        bucket.clear();
        for (std::uint32_t i = start[v]; i < start[v + 1]; ++i)
            bucket.emplace_back(sorted(face_ids(mesh.hexes[faces[i] / 6], static_cast<int>(faces[i] % 6))), faces[i]);
        std::sort(bucket.begin(), bucket.end());
        for (std::size_t i = 0; i < bucket.size();) {
            std::size_t j = i + 1;
            while (j < bucket.size() && bucket[j].first == bucket[i].first) ++j;
            const std::size_t uses = j - i;
            if (uses == 1) {
                boundary.push_back(bucket[i].second);
            } else if (uses == 2) {
                ++st.interior_faces;
                const auto& key = bucket[i].first;
                if (distinct_count(key) == 4) {
                    const std::uint32_t a = bucket[i].second, b = bucket[i + 1].second;
                    if (!opposite_orientation(face_ids(mesh.hexes[a / 6], static_cast<int>(a % 6)),
                                              face_ids(mesh.hexes[b / 6], static_cast<int>(b % 6))))
                        ++st.misoriented_interior_faces;
                }
            } else {
                ++st.overused_faces;
            }
            i = j;
        }
    }
    std::sort(boundary.begin(), boundary.end());

    std::vector<std::uint32_t> surface_id(nv, kUnset);
    s.quads.reserve(boundary.size());
    for (std::uint32_t id : boundary) {
        BoundaryQuad q;
        q.cell = id / 6;
        q.face = static_cast<std::uint8_t>(id % 6);
        const FaceIds ids = face_ids(mesh.hexes[q.cell], q.face);
        for (std::size_t k = 0; k < 4; ++k) {
            std::uint32_t& sid = surface_id[ids[k]];
            if (sid == kUnset) {
                sid = static_cast<std::uint32_t>(s.mesh_vertex.size());
                s.mesh_vertex.push_back(ids[k]);
                s.positions.push_back(mesh.positions[ids[k]]);
            }
            q.corners[k] = sid;
        }
        s.quads.push_back(q);
    }
    st.boundary_quads = s.quads.size();
    st.surface_vertices = s.positions.size();
    count_edges_and_vertices(s);
    return s;
}

std::vector<std::array<std::uint32_t, 3>> BoundarySurface::triangles(std::vector<std::uint32_t>* triangle_quad) const {
    std::vector<std::array<std::uint32_t, 3>> out;
    out.reserve(2 * quads.size());
    if (triangle_quad) {
        triangle_quad->clear();
        triangle_quad->reserve(2 * quads.size());
    }
    for (std::size_t q = 0; q < quads.size(); ++q) {
        const auto& c = quads[q].corners;
        std::size_t k = 0;
        for (std::size_t i = 1; i < 4; ++i)
            if (mesh_vertex[c[i]] < mesh_vertex[c[k]]) k = i;
        const std::array<std::array<std::uint32_t, 3>, 2> pair = {{
            {c[k], c[(k + 1) % 4], c[(k + 2) % 4]},
            {c[k], c[(k + 2) % 4], c[(k + 3) % 4]},
        }};
        for (const auto& t : pair) {
            if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
            out.push_back(t);
            if (triangle_quad) triangle_quad->push_back(static_cast<std::uint32_t>(q));
        }
    }
    return out;
}

std::vector<float> BoundarySurface::position_array() const {
    std::vector<float> out;
    out.reserve(3 * positions.size());
    for (const Vec3f& p : positions) out.insert(out.end(), {p.x, p.y, p.z});
    return out;
}

std::vector<std::uint32_t> BoundarySurface::triangle_index_array() const {
    std::vector<std::uint32_t> out;
    for (const auto& t : triangles()) out.insert(out.end(), t.begin(), t.end());
    return out;
}

}  // namespace cylacc
