#include "preprocess/mesh/vtu_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>

#include <pugixml.hpp>

#include "format/common/error.h"
#include "preprocess/mesh/cell_assembly.h"
#include "format/common/mapped_file.h"
#include "preprocess/mesh/vtk_xml_data_array.h"

namespace cylacc {
namespace {

// Counts past this cannot be real (a 2^40-point mesh is 24 TiB of coordinates) and are rejected
// before any arithmetic on them can overflow; the data-size checks do the precise work.
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 40;

std::uint64_t count_attribute(const pugi::xml_node& node, const char* name, const std::string& subject) {
    const std::string s = node.attribute(name).as_string();
    std::uint64_t v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw InputError(subject, std::string("<Piece> has a missing or bad ") + name + " '" + s + "'");
    if (v > kMaxCount) throw InputError(subject, std::string("<Piece> declares an absurd ") + name + " " + s);
    return v;
}

class VtuFile final : public MeshFile {
public:
    VtuFile(const std::filesystem::path& path, const ReadOptions& options)
        : map_(path), subject_(map_.subject()), options_(options) {
        parse_xml();
        read_structure();
    }

    const std::string& subject() const override { return subject_; }

    HexMesh geometry() override {
        HexMesh mesh;
        mesh.name = std::filesystem::path(subject_).stem().string();
        if (points_.components != 3)
            throw InputError(subject_, "<Points> has " + std::to_string(points_.components) +
                                           " components, not 3");
        const std::vector<double> xyz = decode_array<double>(points_, encoding_, point_count_ * 3, subject_);
        mesh.vertices.resize(point_count_);
        for (std::size_t i = 0; i < point_count_; ++i) mesh.vertices[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};

        CellArrays cells;
        cells.ends = decode_array<std::int64_t>(offsets_, encoding_, cell_count_, subject_);
        cells.types = decode_array<std::int64_t>(types_, encoding_, cell_count_, subject_);
        const std::int64_t last = cells.ends.empty() ? 0 : cells.ends.back();
        if (last < 0 || static_cast<std::uint64_t>(last) > kMaxCount * 8)
            throw InputError(subject_, "the last cell offset " + std::to_string(last) + " is impossible");
        cells.connectivity = decode_array<std::int64_t>(connectivity_, encoding_, static_cast<std::size_t>(last),
                                                        subject_);
        assemble_cells(cells, point_count_, options_, subject_, mesh);
        return mesh;
    }

    std::vector<std::string> field_names() const override {
        std::vector<std::string> names;
        for (const Source& s : fields_) names.push_back(s.field.name);
        return names;
    }
    std::vector<MeshFileField> fields() const override {
        std::vector<MeshFileField> out;
        for (const Source& s : fields_) out.push_back(s.field);
        return out;
    }
    std::vector<SkippedArray> skipped_arrays() const override { return skipped_; }

    std::vector<float> read_field(const std::string& name) override {
        for (const Source& s : fields_) {
            if (s.field.name != name) continue;
            if (s.field.centre == FieldCentre::cell) {
                const std::size_t n = s.field.components;
                const std::vector<float> all = decode_array<float>(s.array, encoding_, cell_count_ * n, subject_);
                const std::vector<std::int64_t> types = decode_array<std::int64_t>(types_, encoding_, cell_count_, subject_);
                return gather_cell_values(all, kept_cell_indices(types), cell_count_, s.field.components, s.array.name,
                                          subject_);
            }
            if (s.array.components == 1 || s.field.components == 3)
                return decode_array<float>(s.array, encoding_, point_count_ * s.field.components, subject_);
            const std::vector<double> v = decode_array<double>(s.array, encoding_, point_count_ * 3, subject_);
            std::vector<float> out(point_count_);
            for (std::size_t i = 0; i < point_count_; ++i)
                out[i] = static_cast<float>(std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] +
                                                      v[3 * i + 2] * v[3 * i + 2]));
            return out;
        }
        throw InputError(subject_, "has no field '" + name + "'");
    }

private:
    struct Source {
        MeshFileField field;  // the cylacc field: its name, centre and components
        VtkXmlArray array;
    };

    void parse_xml() {
        const std::string_view text = map_.text();
        const std::size_t tag = text.find("<AppendedData");
        pugi::xml_parse_result r;
        if (tag == std::string_view::npos) {
            r = doc_.load_buffer(text.data(), text.size());
        } else {
            const std::size_t close = text.find('>', tag);
            if (close == std::string_view::npos) throw InputError(subject_, "the <AppendedData> tag is not closed");
            std::size_t underscore = close + 1;
            while (underscore < text.size() && std::strchr(" \t\r\n", text[underscore]) != nullptr &&
                   text[underscore] != '\0')
                ++underscore;
            if (underscore >= text.size() || text[underscore] != '_')
                throw InputError(subject_, "the appended data does not start with '_'");
            encoding_.appended = text.substr(underscore + 1);
            // pugixml gets only the text before the binary part, with the element closed again.
            std::string head(text.substr(0, close + 1));
            head += "</AppendedData></VTKFile>";
            r = doc_.load_buffer(head.data(), head.size());
        }
        if (!r)
            throw InputError(subject_, std::string("malformed XML at byte ") + std::to_string(r.offset) + ": " +
                                           r.description());
    }

    void read_structure() {
        const pugi::xml_node root = doc_.child("VTKFile");
        if (!root) throw InputError(subject_, "not a VTK XML file (no <VTKFile> element)");
        const std::string type = root.attribute("type").as_string();
        if (type != "UnstructuredGrid")
            throw InputError(subject_, "holds a VTK '" + type + "' data set; only UnstructuredGrid is supported");
        const std::string order = root.attribute("byte_order").as_string("LittleEndian");
        if (order == "BigEndian") encoding_.big_endian = true;
        else if (order != "LittleEndian") throw InputError(subject_, "unknown byte_order '" + order + "'");
        const std::string header = root.attribute("header_type").as_string("UInt32");
        if (header == "UInt64") encoding_.header64 = true;
        else if (header != "UInt32") throw InputError(subject_, "unsupported header_type '" + header + "'");
        const std::string compressor = root.attribute("compressor").as_string();
        if (compressor == "vtkZLibDataCompressor") encoding_.zlib = true;
        else if (!compressor.empty())
            throw InputError(subject_, "unsupported compressor '" + compressor + "' (only vtkZLibDataCompressor)");
        if (const pugi::xml_node app = root.child("AppendedData")) {
            const std::string enc = app.attribute("encoding").as_string();
            if (enc == "base64") encoding_.appended_base64 = true;
            else if (enc != "raw") throw InputError(subject_, "unknown <AppendedData> encoding '" + enc + "'");
        }

        const pugi::xml_node grid = root.child("UnstructuredGrid");
        if (!grid) throw InputError(subject_, "has no <UnstructuredGrid> element");
        const auto pieces = static_cast<std::size_t>(std::distance(grid.children("Piece").begin(), grid.children("Piece").end()));
        if (pieces != 1)
            throw InputError(subject_, "has " + std::to_string(pieces) + " <Piece> elements; cylacc reads exactly one");
        const pugi::xml_node piece = grid.child("Piece");
        point_count_ = static_cast<std::size_t>(count_attribute(piece, "NumberOfPoints", subject_));
        cell_count_ = static_cast<std::size_t>(count_attribute(piece, "NumberOfCells", subject_));

        const pugi::xml_node points = piece.child("Points").child("DataArray");
        if (!points) throw InputError(subject_, "has no <Points> array");
        points_ = parse_data_array(points, subject_);
        if (points_.name.empty()) points_.name = "Points";

        bool have[3] = {false, false, false};
        for (const pugi::xml_node a : piece.child("Cells").children("DataArray")) {
            const std::string name = a.attribute("Name").as_string();
            if (name == "connectivity") connectivity_ = parse_data_array(a, subject_), have[0] = true;
            else if (name == "offsets") offsets_ = parse_data_array(a, subject_), have[1] = true;
            else if (name == "types") types_ = parse_data_array(a, subject_), have[2] = true;
        }
        if (!have[0] || !have[1] || !have[2])
            throw InputError(subject_, "<Cells> lacks its connectivity, offsets or types array");

        const pugi::xml_node point_data = piece.child("PointData");
        // Normals are unit vectors by definition: their magnitude is no field.
        const std::string normals = point_data.attribute("Normals").as_string();
        std::vector<std::string> taken;
        for (const pugi::xml_node a : point_data.children("DataArray")) {
            VtkXmlArray array = parse_data_array(a, subject_);
            if (array.name.empty()) continue;
            std::string reason = unreadable_point_array_reason(is_integer(array.type), array.components,
                                                               options_.vector_magnitudes || options_.point_vectors);
            if (reason.empty() && array.name == normals) reason = "the Normals attribute (unit vectors)";
            const bool vector = array.components == 3 && options_.point_vectors;
            const std::string field = array.components == 1 || vector ? array.name : array.name + "_magnitude";
            if (reason.empty() && std::find(taken.begin(), taken.end(), field) != taken.end())
                reason = "a second point array named '" + field + "'";
            if (!reason.empty()) {
                skipped_.push_back({"point array '" + array.name + "'", reason});
                continue;
            }
            taken.push_back(field);
            fields_.push_back({{field, FieldCentre::vertex, vector ? 3u : 1u}, std::move(array)});
        }
        for (const pugi::xml_node a : piece.child("CellData").children("DataArray")) {
            VtkXmlArray array = parse_data_array(a, subject_);
            if (array.name.empty()) continue;
            std::string reason = unreadable_array_reason(is_integer(array.type), array.components);
            if (!reason.empty()) {
                skipped_.push_back({"cell array '" + array.name + "'", reason});
                continue;
            }
            const std::string field = cell_field_name(array.name, taken);
            taken.push_back(field);
            const auto components = static_cast<std::uint32_t>(array.components);
            fields_.push_back({{field, FieldCentre::cell, components}, std::move(array)});
        }
    }

    MappedFile map_;
    std::string subject_;
    ReadOptions options_;
    pugi::xml_document doc_;
    VtkXmlEncoding encoding_;
    std::size_t point_count_ = 0;
    std::size_t cell_count_ = 0;
    VtkXmlArray points_, connectivity_, offsets_, types_;
    std::vector<Source> fields_;
    std::vector<SkippedArray> skipped_;
};

}  // namespace

std::unique_ptr<MeshFile> open_vtu(const std::filesystem::path& path, const ReadOptions& options) {
    return std::make_unique<VtuFile>(path, options);
}

}  // namespace cylacc
