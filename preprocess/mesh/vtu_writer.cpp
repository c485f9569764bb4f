#include "preprocess/mesh/vtu_writer.h"

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "format/common/atomic_file.h"
#include "format/common/error.h"
#include "format/common/xml_escape.h"

namespace cylacc {
namespace {

static_assert(sizeof(Vec3d) == 3 * sizeof(double), "points are written straight from the vertex array");
static_assert(sizeof(Hex) == 8 * sizeof(std::uint32_t), "connectivity is read as one flat index array");

using Sink = std::function<void(const char*, std::size_t)>;

// One DataArray of the appended section: its XML attributes and a producer that streams its
// bytes (without header) into a sink in chunks.
struct ArrayOut {
    std::string attributes;
    std::uint64_t bytes = 0;
    std::function<void(const Sink&)> produce;
    std::vector<char> encoded;  // header + compressed blocks, compressed mode only
    std::uint64_t offset = 0;
    std::uint64_t encoded_size() const { return encoded.empty() ? 8 + bytes : encoded.size(); }
};

template <class T, class Value>
void produce_converted(std::size_t count, const Value& value, const Sink& sink) {
    constexpr std::size_t kChunk = 1 << 16;
    std::vector<T> buffer;
    buffer.reserve(kChunk);
    for (std::size_t i = 0; i < count;) {
        buffer.clear();
        const std::size_t end = std::min(count, i + kChunk);
        for (; i < end; ++i) buffer.push_back(value(i));
        sink(reinterpret_cast<const char*>(buffer.data()), buffer.size() * sizeof(T));
    }
}

// Connectivity and offsets in the narrowest of Int32/Int64 that holds them.
template <class Index>
void add_cells(const HexMesh& mesh, std::vector<ArrayOut>& arrays, const char* type_name) {
    const std::size_t n = mesh.hexes.size();
    arrays.push_back({std::string("type=\"") + type_name + "\" Name=\"connectivity\"", std::uint64_t{n} * 8 * sizeof(Index),
                      [&mesh](const Sink& sink) {
                          const std::uint32_t* ids = mesh.hexes.empty() ? nullptr : mesh.hexes.front().data();
                          produce_converted<Index>(mesh.hexes.size() * 8, [ids](std::size_t i) {
                              return static_cast<Index>(ids[i]);
                          }, sink);
                      }, {}, 0});
    arrays.push_back({std::string("type=\"") + type_name + "\" Name=\"offsets\"", std::uint64_t{n} * sizeof(Index),
                      [n](const Sink& sink) {
                          produce_converted<Index>(n, [](std::size_t i) { return static_cast<Index>(8 * (i + 1)); }, sink);
                      }, {}, 0});
}

// Compresses one array into VTK's block layout, UInt64 header words.
std::vector<char> compress_array(const ArrayOut& a, const VtuWriteOptions& options, const std::string& subject) {
    const std::size_t block = options.block_size == 0 ? std::size_t{1} << 15 : options.block_size;
    std::vector<std::uint64_t> sizes;
    std::vector<char> packed;
    std::vector<char> pending;
    pending.reserve(block);
    auto flush = [&] {
        uLongf len = compressBound(static_cast<uLong>(pending.size()));
        const std::size_t at = packed.size();
        packed.resize(at + len);
        const int rc = compress2(reinterpret_cast<Bytef*>(packed.data() + at), &len,
                                 reinterpret_cast<const Bytef*>(pending.data()), static_cast<uLong>(pending.size()),
                                 options.compression_level);
        if (rc != Z_OK) throw InputError(subject, std::string("zlib compression failed: ") + zError(rc));
        packed.resize(at + len);
        sizes.push_back(len);
        pending.clear();
    };
    a.produce([&](const char* data, std::size_t size) {
        while (size > 0) {
            const std::size_t take = std::min(size, block - pending.size());
            pending.insert(pending.end(), data, data + take);
            data += take;
            size -= take;
            if (pending.size() == block) flush();
        }
    });
    const std::uint64_t last = pending.size();
    if (!pending.empty()) flush();
    std::vector<std::uint64_t> header = {sizes.size(), block, last};
    header.insert(header.end(), sizes.begin(), sizes.end());
    std::vector<char> out(header.size() * 8 + packed.size());
    std::memcpy(out.data(), header.data(), header.size() * 8);
    std::memcpy(out.data() + header.size() * 8, packed.data(), packed.size());
    return out;
}

}  // namespace

void write_vtu(const HexMesh& mesh, const std::filesystem::path& path, const VtuWriteOptions& options) {
    const std::string subject = path.string();
    const std::size_t nv = mesh.vertices.size();
    const std::size_t nc = mesh.hexes.size();

    std::vector<std::vector<float>> frames;
    for (const Field& f : mesh.fields) {
        if (options.frame >= f.frame_count)
            throw InputError(subject, "frame " + std::to_string(options.frame) + " requested but field '" + f.name +
                                          "' has " + std::to_string(f.frame_count) + " frames");
        frames.push_back(f.frame(options.frame, nv, nc));
    }
    // Point fields go to <PointData>, cell fields to <CellData>, each in mesh order.
    std::vector<std::size_t> point_fields, cell_fields;
    for (std::size_t i = 0; i < mesh.fields.size(); ++i)
        (mesh.fields[i].centre == FieldCentre::cell ? cell_fields : point_fields).push_back(i);
    const auto field_array = [&](std::size_t i) {
        const Field& f = mesh.fields[i];
        const std::vector<float>& v = frames[i];
        const std::string components =
            f.components == 1 ? std::string() : " NumberOfComponents=\"" + std::to_string(f.components) + "\"";
        return ArrayOut{"type=\"Float32\" Name=\"" + xml_escape(f.name) + "\"" + components, std::uint64_t{v.size()} * 4,
                        [&v](const Sink& sink) { sink(reinterpret_cast<const char*>(v.data()), v.size() * 4); }, {}, 0};
    };

    std::vector<ArrayOut> arrays;
    const bool has_time = options.frame < mesh.frame_times.size();
    if (has_time) {
        const double t = mesh.frame_times[options.frame];
        arrays.push_back({"type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\"", 8,
                          [t](const Sink& sink) { sink(reinterpret_cast<const char*>(&t), 8); }, {}, 0});
    }
    for (std::size_t i : point_fields) arrays.push_back(field_array(i));
    arrays.push_back({"type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"", std::uint64_t{nv} * 24,
                      [&mesh](const Sink& sink) {
                          sink(reinterpret_cast<const char*>(mesh.vertices.data()), mesh.vertices.size() * 24);
                      }, {}, 0});
    if (std::uint64_t{nc} * 8 <= static_cast<std::uint64_t>(std::numeric_limits<std::int32_t>::max()) &&
        nv <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        add_cells<std::int32_t>(mesh, arrays, "Int32");
    else
        add_cells<std::int64_t>(mesh, arrays, "Int64");
    arrays.push_back({"type=\"UInt8\" Name=\"types\"", nc, [nc](const Sink& sink) {
                          const std::vector<char> types(nc, static_cast<char>(kVtkHexahedron));
                          sink(types.data(), types.size());
                      }, {}, 0});
    for (std::size_t i : cell_fields) arrays.push_back(field_array(i));

    std::uint64_t offset = 0;
    for (ArrayOut& a : arrays) {
        if (options.compress) a.encoded = compress_array(a, options, subject);
        a.offset = offset;
        offset += a.encoded_size();
    }

    auto element = [&](const ArrayOut& a, const char* indent) {
        return std::string(indent) + "<DataArray " + a.attributes + " format=\"appended\" offset=\"" +
               std::to_string(a.offset) + "\"/>\n";
    };
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                      "byte_order=\"LittleEndian\" header_type=\"UInt64\"";
    if (options.compress) xml += " compressor=\"vtkZLibDataCompressor\"";
    xml += ">\n  <UnstructuredGrid>\n";
    std::size_t k = 0;
    if (has_time) xml += "    <FieldData>\n" + element(arrays[k++], "      ") + "    </FieldData>\n";
    xml += "    <Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" + std::to_string(nc) + "\">\n";
    xml += "      <PointData>\n";
    for (std::size_t n = 0; n < point_fields.size(); ++n) xml += element(arrays[k++], "        ");
    xml += "      </PointData>\n      <Points>\n" + element(arrays[k++], "        ") + "      </Points>\n";
    xml += "      <Cells>\n";
    for (int i = 0; i < 3; ++i) xml += element(arrays[k++], "        ");
    xml += "      </Cells>\n";
    if (!cell_fields.empty()) {
        xml += "      <CellData>\n";
        for (std::size_t n = 0; n < cell_fields.size(); ++n) xml += element(arrays[k++], "        ");
        xml += "      </CellData>\n";
    }
    xml += "    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";

    AtomicFile out(path);
    out.write(xml.data(), xml.size());
    for (const ArrayOut& a : arrays) {
        if (!a.encoded.empty()) {
            out.write(a.encoded.data(), a.encoded.size());
            continue;
        }
        out.write(&a.bytes, 8);
        std::uint64_t written = 0;
        a.produce([&](const char* data, std::size_t size) {
            out.write(data, size);
            written += size;
        });
        if (written != a.bytes) throw InputError(subject, "internal size mismatch writing an array");
    }
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    out.write(tail.data(), tail.size());
    out.commit();
}

}  // namespace cylacc
