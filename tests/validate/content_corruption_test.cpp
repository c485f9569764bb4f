// A corpus of content damage made from real baked archives: each mutation, resealed so that the
// container and sections passes pass, must be refused by SceneArchive::open and reported by the
// validator with its specific code. Damage only the deep checks see (reachability, box
// containment) must pass the reader and fail the validator.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "format/archive/archive_reader.h"
#include "format/common/error.h"
#include "format/archive/scene_archive.h"
#include "preprocess/validate/archive_validator.h"
#include "tests/bake/bake_test_support.h"
#include "tests/format/archive_samples.h"

using namespace cylacc;
using namespace cylacc::test;

namespace {

// The full small archive (all four structures, cell bounds of both kinds).
const std::vector<std::byte>& pristine() {
    static const std::vector<std::byte> bytes = read_bytes(baked("corpus-source"));
    return bytes;
}

// The payload offset of the one section of `kind` in `file`.
std::uint64_t offset_of(const std::vector<std::byte>& file, SectionKind kind) {
    const Archive a = Archive::from_bytes(file, "sample");
    const auto i = a.find(kind);
    REQUIRE(i);
    return a.sections()[*i].offset;
}
std::uint64_t count_of(const std::vector<std::byte>& file, SectionKind kind) {
    const Archive a = Archive::from_bytes(file, "sample");
    const auto i = a.find(kind);
    REQUIRE(i);
    return a.sections()[*i].count;
}

template <class T>
T& at(std::vector<std::byte>& file, SectionKind kind, std::uint64_t element) {
    return *reinterpret_cast<T*>(file.data() + offset_of(file, kind) + element * sizeof(T));
}

std::uint64_t cells() { return count_of(pristine(), SectionKind::kHexes); }
std::uint64_t vertices() { return count_of(pristine(), SectionKind::kPositions); }

// The first node of a BVH section that is internal (or a leaf).
std::uint64_t first_node(std::vector<std::byte>& file, SectionKind nodes, bool leaf) {
    const std::uint64_t n = count_of(file, nodes);
    const BvhNode* all = &at<BvhNode>(file, nodes, 0);
    for (std::uint64_t i = 0; i < n; ++i)
        if (all[i].is_leaf() == leaf) return i;
    FAIL("no such node");
    return 0;
}

ValidationReport validate_bytes(const std::vector<std::byte>& file, const std::string& name) {
    const auto path = test_dir() / (name + ".cylacc");
    write_bytes(path, file);
    return validate_scene_archive(path).report;
}

// Mutates a copy, reseals it, and checks both the reader and the validator.
void check_damage(const std::string& name, const std::string& code, const std::function<void(std::vector<std::byte>&)>& damage,
                  bool reader_refuses = true, const std::vector<std::byte>& source = pristine()) {
    std::vector<std::byte> file = source;
    damage(file);
    reseal(file);
    INFO(name << ", expecting " << code);
    const ValidationReport report = validate_bytes(file, "damaged-" + code);
    INFO(report.to_text());
    CHECK(report.has(code));
    CHECK_FALSE(report.ok());
    CHECK_FALSE(report.has("S003"));  // resealed: the damage reaches the content pass
    if (reader_refuses) {
        CHECK_THROWS_WITH(SceneArchive::from_bytes(file, "damaged"), Catch::Contains(code));
    } else {
        CHECK_NOTHROW(SceneArchive::from_bytes(file, "damaged"));
    }
}

// The small part with a cell scalar, a cell vector and a point vector (version 1.2 sections).
const std::vector<std::byte>& pristine_tuples() {
    static const std::vector<std::byte> bytes = read_bytes(baked("corpus-tuples", {}, small_part_with_cell_fields()));
    return bytes;
}

// The table index of the `n`-th field_tuples section of `file`.
std::size_t tuple_section(const std::vector<std::byte>& file, std::size_t n) {
    const Archive a = Archive::from_bytes(file, "sample");
    for (std::size_t i = 0; i < a.sections().size(); ++i)
        if (a.sections()[i].kind == static_cast<std::uint32_t>(SectionKind::kFieldTuples) && n-- == 0) return i;
    FAIL("no such field_tuples section");
    return 0;
}

}  // namespace

TEST_CASE("the undamaged archive with cell and vector fields is valid for the reader and the validator") {
    const ValidationReport report = validate_bytes(pristine_tuples(), "pristine-tuples");
    INFO(report.to_text());
    CHECK(report.ok());
    CHECK_NOTHROW(SceneArchive::from_bytes(pristine_tuples(), "pristine-tuples"));
}

TEST_CASE("field tuples a field of the table does not list: K035, and a listed frame without its section: K037") {
    check_damage("first field_tuples section's field_id = 9", "K035", [](auto& f) {
        const std::size_t i = tuple_section(f, 0);
        archive::SectionEntry e = entry_of(f, i);
        e.field_id = 9;
        set_entry(f, i, e);
    }, true, pristine_tuples());
    check_damage("first field_tuples section's frame_id = 50", "K035", [](auto& f) {
        const std::size_t i = tuple_section(f, 0);
        archive::SectionEntry e = entry_of(f, i);
        e.frame_id = 50;
        set_entry(f, i, e);
    }, true, pristine_tuples());
    // The same section made a kind this version does not know (optional, so ignored): the frame
    // field_tuple_names lists has no section left.
    check_damage("first field_tuples section's kind = 0x0034", "K037", [](auto& f) {
        const std::size_t i = tuple_section(f, 0);
        archive::SectionEntry e = entry_of(f, i);
        e.kind = 0x0034;
        set_entry(f, i, e);
    }, true, pristine_tuples());
}

TEST_CASE("field tuples of another field's count (a cell scalar read as a cell vector): K036") {
    // Sections 0-2 are cellp's frames, 3-5 cellv's: swapping a frame of each gives both the
    // other's count.
    check_damage("cellp frame 0 and cellv frame 0 swap field ids", "K036", [](auto& f) {
        const std::size_t a = tuple_section(f, 0), b = tuple_section(f, 3);
        archive::SectionEntry ea = entry_of(f, a), eb = entry_of(f, b);
        REQUIRE(ea.field_id != eb.field_id);
        std::swap(ea.field_id, eb.field_id);
        set_entry(f, a, ea);
        set_entry(f, b, eb);
    }, true, pristine_tuples());
}

TEST_CASE("a non-finite field tuple value: K038") {
    check_damage("cellv frame 1 value 7 = NaN", "K038", [](auto& f) {
        const Archive a = Archive::from_bytes(f, "sample");
        const auto& e = a.sections()[tuple_section(f, 4)];
        float* values = reinterpret_cast<float*>(f.data() + e.offset);
        values[7] = std::nanf("");
    }, true, pristine_tuples());
}

TEST_CASE("the undamaged corpus source is valid for the reader and the validator") {
    const ValidationReport report = validate_bytes(pristine(), "pristine");
    INFO(report.to_text());
    CHECK(report.ok());
    CHECK(report.passes() == std::vector<std::string>{"container", "sections", "content"});
    CHECK_NOTHROW(SceneArchive::from_bytes(pristine(), "pristine"));
}

TEST_CASE("connectivity index out of range: K010") {
    check_damage("hexes[3][5] = vertex count", "K010",
                 [](auto& f) { at<Hex>(f, SectionKind::kHexes, 3)[5] = static_cast<std::uint32_t>(vertices()); });
}

TEST_CASE("non-finite position: K011") {
    check_damage("positions[7].y = NaN", "K011",
                 [](auto& f) { at<Vec3f>(f, SectionKind::kPositions, 7).y = std::numeric_limits<float>::quiet_NaN(); });
}

TEST_CASE("vertex used by no cell: K012") {
    check_damage("every use of one vertex moved to its neighbour", "K012", [](auto& f) {
        Hex* hexes = &at<Hex>(f, SectionKind::kHexes, 0);
        const Hex h = hexes[0];
        for (std::uint64_t c = 0, n = cells(); c < n; ++c)
            for (std::uint32_t& v : hexes[c])
                if (v == h[0]) v = h[1];
    });
}

TEST_CASE("stored AABB that no longer contains its cell: K021") {
    check_damage("cell_aabbs[11] shrunk to its lower corner", "K021", [](auto& f) {
        AabbF& b = at<AabbF>(f, SectionKind::kCellAabbs, 11);
        b.hi = b.lo;
    });
}

TEST_CASE("stored AABB that differs from the recomputed one passes the reader, not the validator: K022") {
    check_damage("cell_aabbs[11] grown by 1 in x", "K022", [](auto& f) { at<AabbF>(f, SectionKind::kCellAabbs, 11).lo.x -= 1.0f; },
                 false);
}

TEST_CASE("stored cylindrical box that no longer contains its cell: K021") {
    check_damage("cell_cyl_boxes[20].r_max = r_min", "K021", [](auto& f) {
        CellCylBoxRecord& b = at<CellCylBoxRecord>(f, SectionKind::kCellCylBoxes, 20);
        b.box.r_max = b.box.r_min;
    });
}

TEST_CASE("cylindrical boxes out of cell order: K020") {
    check_damage("cell_cyl_boxes[4].cell = 0", "K020",
                 [](auto& f) { at<CellCylBoxRecord>(f, SectionKind::kCellCylBoxes, 4).cell = 0; });
}

TEST_CASE("grid header count differs from its section: K041") {
    check_damage("cart grid header top_cell_count + 1", "K041",
                 [](auto& f) { at<GridHeader>(f, SectionKind::kCartGridHeader, 0).top_cell_count += 1; });
}

TEST_CASE("grid top cell whose leaves leave the leaf array: K044") {
    check_damage("a non-empty top cell's leaf_offset = leaf count", "K044", [](auto& f) {
        const std::uint64_t n = count_of(f, SectionKind::kCylGridTopCells);
        GridTopCell* top = &at<GridTopCell>(f, SectionKind::kCylGridTopCells, 0);
        for (std::uint64_t i = 0; i < n; ++i) {
            GridTopCell& t = top[i];
            if (t.res[0] != 0) {
                t.leaf_offset = static_cast<std::uint32_t>(count_of(f, SectionKind::kCylGridLeafRanges));
                return;
            }
        }
    });
}

TEST_CASE("grid leaf range beyond the references: K045") {
    check_damage("cart grid leaf 0 end = refs + 5", "K045", [](auto& f) {
        at<GridLeaf>(f, SectionKind::kCartGridLeafRanges, 0).end =
            static_cast<std::uint32_t>(count_of(f, SectionKind::kCartGridRefs) + 5);
    });
}

TEST_CASE("grid reference not below the cell count: K046") {
    check_damage("cyl grid refs[0] = cell count", "K046",
                 [](auto& f) { at<std::uint32_t>(f, SectionKind::kCylGridRefs, 0) = static_cast<std::uint32_t>(cells()); });
}

TEST_CASE("BVH right child out of range: K047") {
    check_damage("cart bvh first internal node's right child = node count", "K047", [](auto& f) {
        at<BvhNode>(f, SectionKind::kCartBvhNodes, first_node(f, SectionKind::kCartBvhNodes, false)).index =
            static_cast<std::uint32_t>(count_of(f, SectionKind::kCartBvhNodes));
    });
}

TEST_CASE("BVH right child pointing backwards, a cycle: K047") {
    check_damage("cyl bvh an internal node's right child = the root", "K047", [](auto& f) {
        const std::uint64_t n = count_of(f, SectionKind::kCylBvhNodes);
        BvhNode* nodes = &at<BvhNode>(f, SectionKind::kCylBvhNodes, 0);
        for (std::uint64_t i = n / 2; i < n; ++i)
            if (!nodes[i].is_leaf()) {
                nodes[i].index = 0;
                return;
            }
    });
}

TEST_CASE("BVH leaf references outside the reference array: K048") {
    check_damage("cyl bvh first leaf's index = ref count", "K048", [](auto& f) {
        at<BvhNode>(f, SectionKind::kCylBvhNodes, first_node(f, SectionKind::kCylBvhNodes, true)).index =
            static_cast<std::uint32_t>(count_of(f, SectionKind::kCylBvhLeafRefs));
    });
}

TEST_CASE("BVH reference not below the cell count: K046") {
    check_damage("cart bvh refs[2] = cell count + 9", "K046", [](auto& f) {
        at<std::uint32_t>(f, SectionKind::kCartBvhLeafRefs, 2) = static_cast<std::uint32_t>(cells() + 9);
    });
}

TEST_CASE("BVH header count differs from its section: K041") {
    check_damage("cyl bvh header ref_count - 1", "K041",
                 [](auto& f) { at<BvhHeader>(f, SectionKind::kCylBvhHeader, 0).ref_count -= 1; });
}

TEST_CASE("structure space differs from its kind: K042") {
    check_damage("cart bvh header says cylindrical", "K042",
                 [](auto& f) { at<BvhHeader>(f, SectionKind::kCartBvhHeader, 0).space = 1; });
}

TEST_CASE("metadata counts that disagree with the mesh: K002") {
    // metadata is zstd: rewrite the archive with a different metadata text instead.
    const SceneArchive scene = SceneArchive::from_bytes(pristine(), "pristine");
    const Archive& a = scene.archive();
    nlohmann::json meta = scene.metadata();
    meta["cells"] = scene.cell_count() + 1;
    const std::string text = meta.dump();
    ArchiveWriter w(a.frame());
    std::vector<std::vector<std::byte>> keep;
    for (std::size_t i = 0; i < a.sections().size(); ++i) {
        const auto& e = a.sections()[i];
        if (e.kind == std::uint32_t(SectionKind::kMetadata)) {
            w.add(SectionKind::kMetadata, std::span(text.data(), text.size()));
            continue;
        }
        keep.push_back(a.load(i));
        SectionSpec spec{e.kind, static_cast<archive::ElementType>(e.element_type), e.stride, e.count,
                         static_cast<archive::Codec>(e.codec), e.flags, e.frame_id, e.field_id};
        w.add_raw(spec, keep.back());
    }
    const std::vector<std::byte> file = w.to_bytes();
    const ValidationReport report = validate_bytes(file, "meta");
    CHECK(report.has("K002"));
    CHECK_THROWS_WITH(SceneArchive::from_bytes(file, "meta"), Catch::Contains("K002"));
}

TEST_CASE("a cell no grid leaf references passes the reader, not the validator: K050, K053") {
    check_damage("every cart grid reference set to cell 0", "K050", [](auto& f) {
        const std::uint64_t n = count_of(f, SectionKind::kCartGridRefs);
        std::uint32_t* refs = &at<std::uint32_t>(f, SectionKind::kCartGridRefs, 0);
        std::fill(refs, refs + n, 0u);
    }, false);
    check_damage("every cart grid reference set to cell 0", "K053", [](auto& f) {
        const std::uint64_t n = count_of(f, SectionKind::kCartGridRefs);
        std::uint32_t* refs = &at<std::uint32_t>(f, SectionKind::kCartGridRefs, 0);
        std::fill(refs, refs + n, 0u);
    }, false);
}

TEST_CASE("a BVH root box that misses its children passes the reader, not the validator: K051") {
    check_damage("cyl bvh root box shrunk to a point", "K051", [](auto& f) {
        BvhNode& root = at<BvhNode>(f, SectionKind::kCylBvhNodes, 0);
        root.hi = root.lo;
    }, false);
}

TEST_CASE("a BVH subtree shared by two parents passes the reader, not the validator: K052") {
    check_damage("root's right child = its left child", "K052", [](auto& f) {
        at<BvhNode>(f, SectionKind::kCartBvhNodes, 0).index = 1;
    }, false);
}

TEST_CASE("a neighbour out of range or a cell its own neighbour is refused by the reader: K062") {
    check_damage("cell_neighbours[4][2] = cell count", "K062", [](auto& f) {
        at<CellNeighbourRow>(f, SectionKind::kCellNeighbours, 4)[2] = static_cast<std::uint32_t>(cells());
    });
    check_damage("cell_neighbours[9][0] = 9", "K062",
                 [](auto& f) { at<CellNeighbourRow>(f, SectionKind::kCellNeighbours, 9)[0] = 9u; });
}

TEST_CASE("neighbours that name the wrong cell pass the reader, not the validator: K063") {
    check_damage("one shared face pointed at another cell", "K063", [](auto& f) {
        CellNeighbourRow* rows = &at<CellNeighbourRow>(f, SectionKind::kCellNeighbours, 0);
        for (std::uint64_t c = 0, n = cells(); c < n; ++c)
            for (std::uint32_t& across : rows[c])
                if (across != kNoCell && across != (c + 1) % n) {
                    across = static_cast<std::uint32_t>((c + 1) % n);
                    return;
                }
    }, false);
}
