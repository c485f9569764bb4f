#include "preprocess/mesh/pvd_reader.h"

#include <algorithm>
#include <charconv>
#include <memory>
#include <mutex>

#include <pugixml.hpp>

#include "format/common/error.h"
#include "format/common/mapped_file.h"
#include "preprocess/mesh/mesh_file.h"

namespace cylacc {
namespace {

struct Frame {
    double time = 0;
    std::filesystem::path file;
};

std::string point_text(const Vec3d& p) {
    return "(" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) + ")";
}

// Throws InputError(frame file, ...) unless `other` has exactly the geometry of `first`.
void check_same_geometry(const HexMesh& first, const HexMesh& other, const std::string& first_subject,
                         const std::string& subject) {
    const std::string where = " (the first frame, " + first_subject + ", has ";
    if (other.vertices.size() != first.vertices.size())
        throw InputError(subject, "geometry differs from the first frame: " + std::to_string(other.vertices.size()) +
                                      " points" + where + std::to_string(first.vertices.size()) + ")");
    if (other.hexes.size() != first.hexes.size() || other.input_cell_types != first.input_cell_types)
        throw InputError(subject, "geometry differs from the first frame: " + std::to_string(other.hexes.size()) +
                                      " hexahedra" + where + std::to_string(first.hexes.size()) +
                                      ", or the cell types differ)");
    for (std::size_t i = 0; i < first.vertices.size(); ++i)
        if (!(other.vertices[i] == first.vertices[i]))
            throw InputError(subject, "geometry differs from the first frame: point " + std::to_string(i) + " is " +
                                          point_text(other.vertices[i]) + where + point_text(first.vertices[i]) + ")");
    for (std::size_t c = 0; c < first.hexes.size(); ++c)
        if (other.hexes[c] != first.hexes[c])
            throw InputError(subject, "geometry differs from the first frame: hexahedron " + std::to_string(c) +
                                          " has other vertices than in " + first_subject);
}

// The frame files of a lazily read series; one opened file is kept for the next request,
// since bakes read every field of one frame before moving on.
struct LazySeries {
    std::vector<std::filesystem::path> files;
    ReadOptions options;
    std::mutex mutex;
    std::size_t open_index = static_cast<std::size_t>(-1);
    std::unique_ptr<MeshFile> open_file;

    void read(std::size_t frame, const std::string& field, std::span<float> out) {
        std::lock_guard lock(mutex);
        if (frame >= files.size())
            throw InputError(field, "frame " + std::to_string(frame) + " requested of " + std::to_string(files.size()));
        if (open_index != frame) {
            open_file.reset();
            open_file = open_mesh_file(files[frame], options);
            open_index = frame;
        }
        const std::vector<float> values = open_file->read_field(field);
        if (values.size() != out.size())
            throw InputError(open_file->subject(), "field '" + field + "' has " + std::to_string(values.size()) +
                                                       " values where the first frame has " + std::to_string(out.size()));
        std::copy(values.begin(), values.end(), out.begin());
    }
};

}  // namespace

HexMesh read_pvd(const std::filesystem::path& path, const ReadOptions& options) {
    const std::string subject = path.string();
    std::vector<Frame> frames;
    {
        const MappedFile map(path);
        pugi::xml_document doc;
        const pugi::xml_parse_result r = doc.load_buffer(map.text().data(), map.size());
        if (!r)
            throw InputError(subject, std::string("malformed XML at byte ") + std::to_string(r.offset) + ": " +
                                          r.description());
        const pugi::xml_node root = doc.child("VTKFile");
        if (!root || std::string(root.attribute("type").as_string()) != "Collection")
            throw InputError(subject, "not a ParaView collection (no <VTKFile type=\"Collection\">)");
        const pugi::xml_node collection = root.child("Collection");
        std::string part;
        bool first = true;
        for (const pugi::xml_node ds : collection.children("DataSet")) {
            const std::string file = ds.attribute("file").as_string();
            if (file.empty()) throw InputError(subject, "a <DataSet> has no file attribute");
            const std::string t = ds.attribute("timestep").as_string();
            Frame f;
            const auto tr = std::from_chars(t.data(), t.data() + t.size(), f.time);
            if (t.empty() || tr.ec != std::errc() || tr.ptr != t.data() + t.size() || !std::isfinite(f.time))
                throw InputError(subject, "the <DataSet> of " + file + " has a missing or bad timestep '" + t + "'");
            const std::string p = ds.attribute("part").as_string();
            if (first) part = p;
            else if (p != part)
                throw InputError(subject, "lists several parts ('" + part + "', '" + p +
                                              "'); cylacc reads a series of one part");
            first = false;
            const std::filesystem::path fp(file);
            f.file = fp.is_absolute() ? fp : path.parent_path() / fp;
            frames.push_back(std::move(f));
        }
    }
    if (frames.empty()) throw InputError(subject, "the collection lists no data sets");
    std::stable_sort(frames.begin(), frames.end(), [](const Frame& a, const Frame& b) { return a.time < b.time; });

    std::unique_ptr<MeshFile> file0 = open_mesh_file(frames[0].file, options);
    HexMesh mesh = file0->geometry();
    mesh.name = path.stem().string();
    const std::vector<MeshFileField> fields = file0->fields();
    mesh.skipped_arrays = file0->skipped_arrays();
    std::vector<std::size_t> value_counts;
    for (const MeshFileField& f : fields)
        value_counts.push_back(Field{f.name, 0, {}, f.centre, f.components}.value_count(mesh.vertices.size(),
                                                                                        mesh.hexes.size()));
    for (const Frame& f : frames) mesh.frame_times.push_back(f.time);

    // Eager mode keeps every frame; lazy mode only checks each frame and remembers the file.
    std::vector<std::vector<std::vector<float>>> eager(options.lazy_frames ? 0 : fields.size());
    auto take_frame = [&](MeshFile& file) {
        if (options.lazy_frames) return;
        for (std::size_t i = 0; i < fields.size(); ++i) {
            std::vector<float> v = file.read_field(fields[i].name);
            if (v.size() != value_counts[i])
                throw InputError(file.subject(), "field '" + fields[i].name + "' has " + std::to_string(v.size()) +
                                                     " values where " + std::to_string(value_counts[i]) +
                                                     " are expected");
            eager[i].push_back(std::move(v));
        }
    };
    take_frame(*file0);
    file0.reset();
    for (std::size_t k = 1; k < frames.size(); ++k) {
        std::unique_ptr<MeshFile> file = open_mesh_file(frames[k].file, options);
        check_same_geometry(mesh, file->geometry(), frames[0].file.string(), file->subject());
        const std::vector<MeshFileField> other = file->fields();
        if (other != fields) {
            const auto list = [](const std::vector<MeshFileField>& fs) {
                std::string out;
                for (const MeshFileField& f : fs)
                    out += (out.empty() ? "" : ", ") + f.name + (f.centre == FieldCentre::cell ? " (cell" : " (point") +
                           (f.components == 1 ? ")" : ", " + std::to_string(f.components) + " components)");
                return out;
            };
            throw InputError(file->subject(), "its fields [" + list(other) + "] differ from the first frame's [" +
                                                  list(fields) + "]");
        }
        take_frame(*file);
    }

    if (options.lazy_frames) {
        auto series = std::make_shared<LazySeries>();
        for (const Frame& f : frames) series->files.push_back(f.file);
        series->options = options;
        for (const MeshFileField& f : fields) {
            const std::string name = f.name;
            mesh.fields.push_back(Field{name, frames.size(),
                                        [series, name](std::size_t frame, std::span<float> out) {
                                            series->read(frame, name, out);
                                        },
                                        f.centre, f.components});
        }
    } else {
        for (std::size_t i = 0; i < fields.size(); ++i) {
            auto data = std::make_shared<std::vector<std::vector<float>>>(std::move(eager[i]));
            const std::string name = fields[i].name;
            mesh.fields.push_back(Field{name, frames.size(),
                                        [data, name](std::size_t frame, std::span<float> out) {
                                            if (frame >= data->size() || out.size() != (*data)[frame].size())
                                                throw InputError(name, "bad frame request");
                                            std::copy((*data)[frame].begin(), (*data)[frame].end(), out.begin());
                                        },
                                        fields[i].centre, fields[i].components});
        }
    }
    return mesh;
}

}  // namespace cylacc
