#include "preprocess/mesh/vtk_legacy_reader.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>

#include "format/common/error.h"
#include "preprocess/mesh/cell_assembly.h"
#include "format/common/mapped_file.h"
#include "preprocess/mesh/vtk_scalar.h"

namespace cylacc {
namespace {

constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 40;

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

std::vector<std::string_view> split(std::string_view line) {
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        const std::size_t start = i;
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
        if (i > start) tokens.push_back(line.substr(start, i - start));
    }
    return tokens;
}

// The legacy element types; `bit` and `string` are recognised only to say they are unsupported.
struct LegacyType {
    VtkScalarType type = VtkScalarType::Float32;
    bool bit = false;
};

class LegacyFile final : public MeshFile {
public:
    LegacyFile(const std::filesystem::path& path, const ReadOptions& options)
        : map_(path), subject_(map_.subject()), options_(options), text_(map_.text()) {
        parse();
    }

    const std::string& subject() const override { return subject_; }
    HexMesh geometry() override {
        HexMesh mesh;
        mesh.name = std::filesystem::path(subject_).stem().string();
        if (!have_points_) throw InputError(subject_, "has no POINTS section");
        if (!have_cells_) throw InputError(subject_, "has no CELLS section");
        if (!have_types_) throw InputError(subject_, "has no CELL_TYPES section");
        mesh.vertices = vertices_;
        assemble_cells(cells_, vertices_.size(), options_, subject_, mesh);
        return mesh;
    }
    std::vector<std::string> field_names() const override {
        std::vector<std::string> names;
        for (const ReadArray& f : fields_) names.push_back(f.field.name);
        return names;
    }
    std::vector<MeshFileField> fields() const override {
        std::vector<MeshFileField> out;
        for (const ReadArray& f : fields_) out.push_back(f.field);
        return out;
    }
    std::vector<SkippedArray> skipped_arrays() const override { return skipped_; }
    std::vector<float> read_field(const std::string& name) override {
        for (const ReadArray& f : fields_) {
            if (f.field.name != name) continue;
            if (f.field.centre == FieldCentre::vertex) return f.values;
            return gather_cell_values(f.values, kept_cell_indices(cells_.types), cells_.types.size(),
                                      f.field.components, f.array, subject_);
        }
        throw InputError(subject_, "has no field '" + name + "'");
    }

private:
    [[noreturn]] void fail(const std::string& problem) const {
        throw InputError(subject_, "line " + std::to_string(line_number()) + ": " + problem);
    }
    std::size_t line_number() const {
        return static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(pos_), '\n')) + 1;
    }

    // The next line, without its terminator; nullopt at the end of the file.
    std::optional<std::string_view> line() {
        if (pos_ >= text_.size()) return std::nullopt;
        const std::size_t nl = text_.find('\n', pos_);
        const std::size_t end = nl == std::string_view::npos ? text_.size() : nl;
        std::string_view l = text_.substr(pos_, end - pos_);
        pos_ = nl == std::string_view::npos ? text_.size() : nl + 1;
        if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
        return l;
    }
    // The tokens of the next non-blank line; empty at the end of the file.
    std::vector<std::string_view> keyword_line() {
        while (auto l = line()) {
            auto tokens = split(*l);
            if (!tokens.empty()) return tokens;
        }
        return {};
    }
    // Looks at the first word of the next non-blank line without consuming it.
    // Reads at most a short word, so peeking at binary data costs nothing.
    std::string peek_keyword() const {
        std::size_t p = pos_;
        while (p < text_.size() && std::isspace(static_cast<unsigned char>(text_[p]))) ++p;
        const std::size_t start = p;
        while (p < text_.size() && p - start < 32 && !std::isspace(static_cast<unsigned char>(text_[p]))) ++p;
        return lower(text_.substr(start, p - start));
    }

    std::uint64_t count(std::string_view token, const char* what) const {
        std::uint64_t v = 0;
        const auto r = std::from_chars(token.data(), token.data() + token.size(), v);
        if (r.ec != std::errc() || r.ptr != token.data() + token.size())
            fail(std::string("bad ") + what + " '" + std::string(token) + "'");
        if (v > kMaxCount) fail(std::string("absurd ") + what + " " + std::string(token));
        return v;
    }

    LegacyType type(std::string_view token) const {
        const std::string t = lower(token);
        struct Entry { const char* name; VtkScalarType type; };
        static constexpr Entry kTypes[] = {
            {"unsigned_char", VtkScalarType::UInt8}, {"char", VtkScalarType::Int8},
            {"unsigned_short", VtkScalarType::UInt16}, {"short", VtkScalarType::Int16},
            {"unsigned_int", VtkScalarType::UInt32}, {"int", VtkScalarType::Int32},
            {"unsigned_long", VtkScalarType::UInt64}, {"long", VtkScalarType::Int64},
            {"float", VtkScalarType::Float32}, {"double", VtkScalarType::Float64},
            {"vtkidtype", VtkScalarType::Int32},  // the legacy writer narrows ids to int
            {"vtktypeint8", VtkScalarType::Int8}, {"vtktypeuint8", VtkScalarType::UInt8},
            {"vtktypeint16", VtkScalarType::Int16}, {"vtktypeuint16", VtkScalarType::UInt16},
            {"vtktypeint32", VtkScalarType::Int32}, {"vtktypeuint32", VtkScalarType::UInt32},
            {"vtktypeint64", VtkScalarType::Int64}, {"vtktypeuint64", VtkScalarType::UInt64},
            {"vtktypefloat32", VtkScalarType::Float32}, {"vtktypefloat64", VtkScalarType::Float64},
        };
        for (const Entry& e : kTypes)
            if (t == e.name) return {e.type, false};
        if (t == "bit") return {VtkScalarType::UInt8, true};
        fail("unsupported data type '" + std::string(token) + "'");
    }

    // Reads `n` values of `t` into `out` (ASCII text or big-endian binary).
    template <class T>
    std::vector<T> values(LegacyType t, std::uint64_t n, const char* what) {
        if (t.bit) fail(std::string(what) + ": bit arrays are not supported here");
        const std::size_t remaining = text_.size() - pos_;
        std::vector<T> out;
        if (binary_) {
            const std::size_t size = scalar_size(t.type);
            if (n > remaining / size)
                fail(std::string(what) + ": " + std::to_string(n) + " values of " + std::to_string(size) +
                     " bytes are declared but only " + std::to_string(remaining) + " bytes remain");
            out.resize(static_cast<std::size_t>(n));
            const std::string problem = convert_bytes(t.type, text_.data() + pos_, out.size(), true, out.data());
            if (!problem.empty()) fail(std::string(what) + " " + problem);
            pos_ += out.size() * size;
        } else {
            if (n > remaining / 2 + 1)
                fail(std::string(what) + ": " + std::to_string(n) + " values are declared but only " +
                     std::to_string(remaining) + " characters remain");
            out.resize(static_cast<std::size_t>(n));
            const std::string problem = parse_ascii(t.type, text_, pos_, out.size(), out.data());
            if (!problem.empty()) fail(std::string(what) + " " + problem);
        }
        return out;
    }

    // Steps over `n` values without converting them. ASCII `bit` values are single tokens;
    // binary ones are packed eight to a byte.
    void skip(LegacyType t, std::uint64_t n, const char* what, std::size_t binary_size = 0) {
        const std::size_t remaining = text_.size() - pos_;
        if (binary_) {
            const std::uint64_t bytes = t.bit ? (n + 7) / 8 : n * (binary_size ? binary_size : scalar_size(t.type));
            if (bytes > remaining)
                fail(std::string(what) + ": " + std::to_string(bytes) + " bytes are declared but only " +
                     std::to_string(remaining) + " remain");
            pos_ += static_cast<std::size_t>(bytes);
            return;
        }
        for (std::uint64_t i = 0; i < n; ++i) {
            while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
            if (pos_ == text_.size())
                fail(std::string(what) + ": the file ends after " + std::to_string(i) + " of " + std::to_string(n) +
                     " values");
            while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
        }
    }

    // VTK 9 may follow an array with "METADATA" and lines up to a blank one.
    void skip_metadata() {
        if (peek_keyword() != "metadata") return;
        keyword_line();
        while (auto l = line())
            if (split(*l).empty()) return;
    }

    // Where an attribute array sits: POINT_DATA, CELL_DATA, or neither (a dataset-level FIELD).
    enum class Where { kPoints, kCells, kDataset };

    // A point or cell attribute, read as a field when it is one (unreadable_point_array_reason,
    // unreadable_array_reason) and `reason` is empty, else stepped over and listed as skipped.
    void attribute_array(const std::string& name, LegacyType t, std::uint64_t tuples, std::uint64_t components,
                         Where where, const char* what, std::string reason = {}) {
        if (components == 0 || components > 1 << 16) fail(std::string(what) + ": bad component count");
        if (tuples > kMaxCount / components) fail(std::string(what) + ": absurd size");
        const bool integer = !t.bit && is_integer(t.type);
        if (reason.empty() && t.bit) reason = "bit values";
        if (reason.empty() && where == Where::kDataset) reason = "a FIELD array outside POINT_DATA and CELL_DATA";
        if (reason.empty())
            reason = where == Where::kPoints
                         ? unreadable_point_array_reason(integer, components,
                                                         options_.vector_magnitudes || options_.point_vectors)
                         : unreadable_array_reason(integer, components);
        // Cell fields are named once every point field is known (name_cell_fields).
        const bool point_vector = where == Where::kPoints && components == 3 && options_.point_vectors;
        const std::string field_name =
            where == Where::kCells || components == 1 || point_vector ? name : name + "_magnitude";
        if (reason.empty() && where == Where::kPoints &&
            std::any_of(fields_.begin(), fields_.end(), [&](const ReadArray& f) {
                return f.field.centre == FieldCentre::vertex && f.field.name == field_name;
            }))
            reason = "a second point array named '" + field_name + "'";
        if (!reason.empty()) {
            skipped_.push_back({std::string(where == Where::kPoints ? "point" : where == Where::kCells ? "cell" : "dataset") +
                                    " array '" + name + "'",
                                reason});
            skip(t, tuples * components, what);
            skip_metadata();
            return;
        }
        const std::size_t expected = where == Where::kPoints ? vertices_.size() : cells_.types.size();
        if ((where == Where::kPoints ? have_points_ : have_types_) && tuples != expected)
            fail(std::string(what) + " '" + name + "' has " + std::to_string(tuples) + " values but the file has " +
                 std::to_string(expected) + (where == Where::kPoints ? " points" : " cells"));
        ReadArray read;
        read.field.name = field_name;
        read.field.centre = where == Where::kPoints ? FieldCentre::vertex : FieldCentre::cell;
        read.array = name;
        if (where == Where::kCells || point_vector) {
            read.field.components = static_cast<std::uint32_t>(components);
            read.values = values<float>(t, tuples * components, what);
        } else if (components == 1) {
            read.values = values<float>(t, tuples, what);
        } else {
            const std::vector<double> v = values<double>(t, tuples * 3, what);
            read.values.resize(static_cast<std::size_t>(tuples));
            for (std::size_t i = 0; i < read.values.size(); ++i)
                read.values[i] = static_cast<float>(std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] +
                                                              v[3 * i + 2] * v[3 * i + 2]));
        }
        fields_.push_back(std::move(read));
        skip_metadata();
    }

    // Point fields first, then cell fields, each in file order (CELL_DATA may come first), and a
    // cell field that shares a point field's name renamed (cell_field_name).
    void name_cell_fields() {
        std::stable_partition(fields_.begin(), fields_.end(),
                              [](const ReadArray& f) { return f.field.centre == FieldCentre::vertex; });
        std::vector<std::string> taken;
        for (ReadArray& f : fields_) {
            if (f.field.centre == FieldCentre::cell) f.field.name = cell_field_name(f.field.name, taken);
            taken.push_back(f.field.name);
        }
    }

    void header() {
        const auto first = line();
        if (!first || first->rfind("# vtk DataFile Version", 0) != 0)
            throw InputError(subject_, "not a legacy VTK file (the first line is not '# vtk DataFile Version x.y')");
        const auto words = split(*first);
        if (words.size() < 5) throw InputError(subject_, "the version line has no version number");
        const std::string_view version = words[4];
        const auto r = std::from_chars(version.data(), version.data() + version.size(), major_);
        if (r.ec != std::errc() || major_ < 1 || major_ > 5)
            throw InputError(subject_, "unsupported legacy file version '" + std::string(version) + "'");
        if (!line()) throw InputError(subject_, "the file ends after the version line");
        const auto mode = keyword_line();
        const std::string m = mode.empty() ? std::string() : lower(mode[0]);
        if (m == "binary") binary_ = true;
        else if (m != "ascii") throw InputError(subject_, "the third line must say ASCII or BINARY");
        const auto dataset = keyword_line();
        if (dataset.size() < 2 || lower(dataset[0]) != "dataset")
            fail("expected 'DATASET UNSTRUCTURED_GRID'");
        if (lower(dataset[1]) != "unstructured_grid")
            fail("holds a " + std::string(dataset[1]) + " data set; only UNSTRUCTURED_GRID is supported");
    }

    void cells(const std::vector<std::string_view>& k) {
        if (k.size() < 3) fail("CELLS needs two counts");
        const std::uint64_t a = count(k[1], "cell count");
        const std::uint64_t b = count(k[2], "cell list size");
        if (peek_keyword() == "offsets") {
            // 5.1 layout: a = cells + 1 offsets, b = connectivity entries.
            const auto off = keyword_line();
            if (off.size() < 2) fail("OFFSETS needs a type");
            std::vector<std::int64_t> offsets = values<std::int64_t>(type(off[1]), a, "OFFSETS");
            const auto con = keyword_line();
            if (con.size() < 2 || lower(con[0]) != "connectivity") fail("expected 'CONNECTIVITY type' after OFFSETS");
            cells_.connectivity = values<std::int64_t>(type(con[1]), b, "CONNECTIVITY");
            if (!offsets.empty() && offsets.front() != 0) fail("the first cell offset is not 0");
            cells_.ends.assign(offsets.begin() + (offsets.empty() ? 0 : 1), offsets.end());
        } else {
            // Versions 2-4: a cells, b integers, each cell its point count then its points.
            const std::vector<std::int64_t> list = values<std::int64_t>({VtkScalarType::Int32, false}, b, "CELLS");
            cells_.ends.resize(static_cast<std::size_t>(std::min<std::uint64_t>(a, b)));
            cells_.connectivity.reserve(static_cast<std::size_t>(b >= a ? b - a : 0));
            std::size_t p = 0;
            for (std::size_t c = 0; c < a; ++c) {
                if (p >= list.size()) fail("CELLS declares " + std::to_string(a) + " cells but its list ends after " + std::to_string(c));
                const std::int64_t npts = list[p++];
                if (npts < 0 || static_cast<std::uint64_t>(npts) > list.size() - p)
                    fail("CELLS: cell " + std::to_string(c) + " claims " + std::to_string(npts) + " points, past the list's end");
                cells_.connectivity.insert(cells_.connectivity.end(), list.begin() + static_cast<std::ptrdiff_t>(p),
                                           list.begin() + static_cast<std::ptrdiff_t>(p + static_cast<std::size_t>(npts)));
                p += static_cast<std::size_t>(npts);
                cells_.ends[c] = static_cast<std::int64_t>(cells_.connectivity.size());
            }
            if (p != list.size()) fail("CELLS lists " + std::to_string(list.size() - p) + " integers after its last cell");
        }
        have_cells_ = true;
    }

    void parse() {
        header();
        bool point_data = false;
        std::uint64_t attribute_count = 0;
        bool in_attributes = false;
        for (;;) {
            const auto k = keyword_line();
            if (k.empty()) break;
            const std::string key = lower(k[0]);
            if (key == "points") {
                if (k.size() < 3) fail("POINTS needs a count and a type");
                const std::uint64_t n = count(k[1], "point count");
                const std::vector<double> xyz = values<double>(type(k[2]), n * 3, "POINTS");
                vertices_.resize(static_cast<std::size_t>(n));
                for (std::size_t i = 0; i < vertices_.size(); ++i) vertices_[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
                have_points_ = true;
                skip_metadata();
            } else if (key == "cells") {
                cells(k);
            } else if (key == "cell_types") {
                if (k.size() < 2) fail("CELL_TYPES needs a count");
                cells_.types = values<std::int64_t>({VtkScalarType::Int32, false}, count(k[1], "cell count"), "CELL_TYPES");
                have_types_ = true;
            } else if (key == "point_data" || key == "cell_data") {
                if (k.size() < 2) fail(key + " needs a count");
                attribute_count = count(k[1], "attribute count");
                point_data = key == "point_data";
                in_attributes = true;
                if (point_data && have_points_ && attribute_count != vertices_.size())
                    fail("POINT_DATA " + std::to_string(attribute_count) + " does not match the " +
                         std::to_string(vertices_.size()) + " points");
                if (!point_data && have_types_ && attribute_count != cells_.types.size())
                    fail("CELL_DATA " + std::to_string(attribute_count) + " does not match the " +
                         std::to_string(cells_.types.size()) + " cells");
            } else if (key == "field") {
                if (k.size() < 3) fail("FIELD needs a name and an array count");
                const std::uint64_t arrays = count(k[2], "array count");
                for (std::uint64_t i = 0; i < arrays; ++i) {
                    const auto a = keyword_line();
                    if (a.size() < 4) fail("a FIELD array needs 'name components tuples type'");
                    if (lower(a[3]) == "string") fail("string arrays are not supported");
                    // FIELD data outside POINT_DATA and CELL_DATA (dataset-level TIME, say) is no field.
                    attribute_array(std::string(a[0]), type(a[3]), count(a[2], "tuple count"), count(a[1], "component count"),
                                    !in_attributes ? Where::kDataset : point_data ? Where::kPoints : Where::kCells,
                                    "FIELD array");
                }
            } else if (key == "scalars") {
                if (!in_attributes) fail("SCALARS outside POINT_DATA or CELL_DATA");
                if (k.size() < 3) fail("SCALARS needs a name and a type");
                const std::uint64_t comps = k.size() > 3 ? count(k[3], "component count") : 1;
                const LegacyType t = type(k[2]);
                if (peek_keyword() == "lookup_table") keyword_line();
                attribute_array(std::string(k[1]), t, attribute_count, comps, where_of(point_data), "SCALARS");
            } else if (key == "vectors" || key == "normals" || key == "tensors" || key == "tensors6") {
                if (!in_attributes) fail(key + " outside POINT_DATA or CELL_DATA");
                if (k.size() < 3) fail(key + " needs a name and a type");
                const std::uint64_t comps = key == "tensors" ? 9 : key == "tensors6" ? 6 : 3;
                attribute_array(std::string(k[1]), type(k[2]), attribute_count, comps, where_of(point_data), "attribute",
                                key == "normals" ? "normals (unit vectors)" : "");
            } else if (key == "texture_coordinates") {
                if (!in_attributes || k.size() < 4) fail("bad TEXTURE_COORDINATES");
                attribute_array(std::string(k[1]), type(k[3]), attribute_count, count(k[2], "dimension"), where_of(point_data),
                                "attribute", "texture coordinates");
            } else if (key == "global_ids" || key == "pedigree_ids") {
                if (!in_attributes || k.size() < 3) fail("bad " + key);
                attribute_array(std::string(k[1]), type(k[2]), attribute_count, 1, where_of(point_data), "attribute",
                                "ids (" + key + ")");
            } else if (key == "color_scalars") {
                if (!in_attributes || k.size() < 3) fail("bad COLOR_SCALARS");
                const std::uint64_t comps = count(k[2], "component count");
                if (comps > 1 << 16) fail("bad COLOR_SCALARS component count");
                skipped_.push_back({std::string(point_data ? "point" : "cell") + " array '" + std::string(k[1]) + "'",
                                    "colour scalars"});
                // Floats in ASCII files, unsigned chars in binary ones.
                skip({VtkScalarType::Float32, false}, attribute_count * comps, "COLOR_SCALARS", 1);
            } else if (key == "lookup_table") {
                if (k.size() < 3) fail("a LOOKUP_TABLE attribute needs a name and a size");
                skip({VtkScalarType::Float32, false}, count(k[2], "table size") * 4, "LOOKUP_TABLE", 1);
            } else if (key == "metadata") {
                while (auto l = line())
                    if (split(*l).empty()) break;
            } else {
                fail("unknown keyword '" + std::string(k[0]) + "'");
            }
        }
        name_cell_fields();
    }

    MappedFile map_;
    std::string subject_;
    ReadOptions options_;
    std::string_view text_;
    std::size_t pos_ = 0;
    int major_ = 0;
    bool binary_ = false;
    bool have_points_ = false, have_cells_ = false, have_types_ = false;
    std::vector<Vec3d> vertices_;
    CellArrays cells_;
    // One array read as a field: its values as the file holds them (a cell field for every
    // input cell, read_field drops those --skip-non-hex drops).
    struct ReadArray {
        MeshFileField field;
        std::string array;  // the name in the file
        std::vector<float> values;
    };
    static Where where_of(bool point_data) { return point_data ? Where::kPoints : Where::kCells; }
    std::vector<ReadArray> fields_;
    std::vector<SkippedArray> skipped_;
};

}  // namespace

std::unique_ptr<MeshFile> open_vtk_legacy(const std::filesystem::path& path, const ReadOptions& options) {
    return std::make_unique<LegacyFile>(path, options);
}

}  // namespace cylacc
