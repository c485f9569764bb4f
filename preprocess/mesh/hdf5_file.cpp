#include "preprocess/mesh/hdf5_file.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "format/common/error.h"

namespace cylacc {
namespace {

// Datasets of more values than this cannot be real (2^40 doubles are 8 TiB) and are refused
// before any size arithmetic can overflow.
constexpr std::uint64_t kMaxValues = std::uint64_t{1} << 40;

// Deflate, the filter VTK writes with, expands at most ~1032:1; a dataset that declares more
// bytes than this many times what it stores (a huge extent over unallocated chunks, say) would
// make the reader allocate memory for data the file does not hold.
constexpr std::uint64_t kMaxExpansion = 1100;

// Switches HDF5's automatic error-stack printing off for the calling thread, so that a failed
// call prints nothing and the reader's one InputError line is all the user sees.
void silence_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string where(const std::string& path) { return "'" + path + "'"; }

}  // namespace

std::recursive_mutex& hdf5_lock() {
    static std::recursive_mutex m;
    return m;
}

H5Id& H5Id::operator=(H5Id&& o) noexcept {
    if (this != &o) {
        if (id_ >= 0 && close_) close_(id_);
        id_ = o.id_;
        close_ = o.close_;
        o.id_ = H5I_INVALID_HID;
    }
    return *this;
}

H5Id::~H5Id() {
    if (id_ >= 0 && close_) close_(id_);
}

std::uint64_t Hdf5File::DatasetShape::columns() const {
    std::uint64_t c = 1;
    for (std::size_t i = 1; i < dims.size(); ++i) c *= dims[i];
    return c;
}

Hdf5File::Hdf5File(const std::string& path) : subject_(path) {
    silence_hdf5();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw InputError(subject_, "cannot open: no such file");
    const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
    if (is_hdf5 <= 0) throw InputError(subject_, "is not an HDF5 file (no HDF5 signature)");
    file_ = H5Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!file_.valid()) throw InputError(subject_, "HDF5 cannot open the file (truncated or damaged)");
}

bool Hdf5File::exists(const std::string& path) const {
    // H5Lexists fails rather than answers when an intermediate group is missing: walk down.
    std::string prefix;
    std::size_t at = 1;
    while (at <= path.size()) {
        const std::size_t slash = std::min(path.find('/', at), path.size());
        prefix = path.substr(0, slash);
        if (H5Lexists(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        if (H5Oexists_by_name(file_.get(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
        at = slash + 1;
    }
    return true;
}

std::vector<std::string> Hdf5File::children(const std::string& path) const {
    const H5Id group(H5Gopen2(file_.get(), path.c_str(), H5P_DEFAULT), H5Gclose);
    if (!group.valid()) throw InputError(subject_, "has no HDF5 group " + where(path));
    H5G_info_t info;
    if (H5Gget_info(group.get(), &info) < 0) throw InputError(subject_, "cannot list HDF5 group " + where(path));
    if (info.nlinks > 100000) throw InputError(subject_, "HDF5 group " + where(path) + " has an absurd number of members");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t n = H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        if (n < 0 || n > 4096) throw InputError(subject_, "cannot read a member name of HDF5 group " + where(path));
        std::string name(static_cast<std::size_t>(n) + 1, '\0');
        H5Lget_name_by_idx(group.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
        name.resize(static_cast<std::size_t>(n));
        names.push_back(std::move(name));
    }
    return names;
}

std::optional<std::string> Hdf5File::string_attribute(const std::string& object, const std::string& name) const {
    if (H5Aexists_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
    const H5Id attr(H5Aopen_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const H5Id type(H5Aget_type(attr.get()), H5Tclose);
    const std::string what = "attribute " + name + " of " + where(object);
    if (!attr.valid() || !type.valid()) throw InputError(subject_, "cannot read the " + what);
    if (H5Tget_class(type.get()) != H5T_STRING) throw InputError(subject_, "the " + what + " is not a string");
    const H5Id space(H5Aget_space(attr.get()), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.get()) != 1) throw InputError(subject_, "the " + what + " is not one string");
    if (H5Tis_variable_str(type.get()) > 0) {
        const H5Id memory(H5Tcopy(H5T_C_S1), H5Tclose);
        H5Tset_size(memory.get(), H5T_VARIABLE);
        char* text = nullptr;
        if (H5Aread(attr.get(), memory.get(), &text) < 0 || text == nullptr)
            throw InputError(subject_, "cannot read the " + what);
        std::string value(text);
        H5free_memory(text);
        return value;
    }
    const std::size_t size = H5Tget_size(type.get());
    if (size == 0 || size > 65536) throw InputError(subject_, "the " + what + " has an impossible size");
    std::string value(size, '\0');
    if (H5Aread(attr.get(), type.get(), value.data()) < 0) throw InputError(subject_, "cannot read the " + what);
    value.resize(std::min(value.find('\0'), value.size()));
    while (!value.empty() && value.back() == ' ') value.pop_back();  // H5T_STR_SPACEPAD
    return value;
}

std::optional<std::vector<std::int64_t>> Hdf5File::integer_attribute(const std::string& object,
                                                                     const std::string& name) const {
    if (H5Aexists_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
    const H5Id attr(H5Aopen_by_name(file_.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const H5Id type(H5Aget_type(attr.get()), H5Tclose);
    const std::string what = "attribute " + name + " of " + where(object);
    if (!attr.valid() || !type.valid()) throw InputError(subject_, "cannot read the " + what);
    if (H5Tget_class(type.get()) != H5T_INTEGER) throw InputError(subject_, "the " + what + " is not an integer");
    const H5Id space(H5Aget_space(attr.get()), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    if (n < 1 || n > 64) throw InputError(subject_, "the " + what + " has " + std::to_string(n) + " values");
    std::vector<std::int64_t> values(static_cast<std::size_t>(n));
    if (H5Aread(attr.get(), H5T_NATIVE_INT64, values.data()) < 0) throw InputError(subject_, "cannot read the " + what);
    return values;
}

H5Id Hdf5File::open_dataset(const std::string& path) const {
    if (!exists(path)) throw InputError(subject_, "has no dataset " + where(path));
    H5Id ds(H5Dopen2(file_.get(), path.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.valid()) throw InputError(subject_, where(path) + " is not a dataset");
    return ds;
}

Hdf5File::DatasetShape Hdf5File::shape(const std::string& path) const {
    const H5Id ds = open_dataset(path);
    const H5Id space(H5Dget_space(ds.get()), H5Sclose);
    const H5Id type(H5Dget_type(ds.get()), H5Tclose);
    if (!space.valid() || !type.valid()) throw InputError(subject_, "cannot read the shape of dataset " + where(path));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0 || rank > 2)
        throw InputError(subject_, "dataset " + where(path) + " has rank " + std::to_string(rank) + " (expected 1 or 2)");
    hsize_t dims[2] = {1, 1};
    H5Sget_simple_extent_dims(space.get(), dims, nullptr);
    DatasetShape s;
    s.dims.assign(dims, dims + rank);
    std::uint64_t values = 1;
    for (std::uint64_t d : s.dims) {
        if (d > kMaxValues || (d != 0 && values > kMaxValues / d))
            throw InputError(subject_, "dataset " + where(path) + " declares an absurd size");
        values *= d;
    }
    const H5T_class_t c = H5Tget_class(type.get());
    s.number_class = c == H5T_INTEGER ? H5NumberClass::integer : c == H5T_FLOAT ? H5NumberClass::floating : H5NumberClass::other;
    return s;
}

template <class T>
void Hdf5File::read_rows(const std::string& path, H5NumberClass expect, hid_t memory_type, std::uint64_t first,
                         std::uint64_t count, std::vector<T>& out) const {
    silence_hdf5();  // a lazy field's frames may be read on another thread than the file was opened on
    const DatasetShape s = shape(path);
    if (s.number_class != expect)
        throw InputError(subject_, "dataset " + where(path) + " holds " +
                                       (s.number_class == H5NumberClass::integer    ? "integers"
                                        : s.number_class == H5NumberClass::floating ? "floating-point numbers"
                                                                                    : "neither integers nor floating-point numbers") +
                                       ", expected " + (expect == H5NumberClass::integer ? "integers" : "floating-point numbers"));
    if (s.dims.empty()) throw InputError(subject_, "dataset " + where(path) + " is a scalar, expected an array");
    if (first > s.rows() || count > s.rows() - first)
        throw InputError(subject_, "dataset " + where(path) + " has " + std::to_string(s.rows()) + " rows; rows [" +
                                       std::to_string(first) + ", " + std::to_string(first + count) + ") are needed");
    const std::uint64_t columns = s.columns();
    const H5Id ds = open_dataset(path);
    const H5Id type(H5Dget_type(ds.get()), H5Tclose);
    const std::uint64_t declared = s.rows() * columns * H5Tget_size(type.get());
    const std::uint64_t stored = H5Dget_storage_size(ds.get());
    if (declared > kMaxExpansion * stored + 4096)
        throw InputError(subject_, "dataset " + where(path) + " declares " + std::to_string(declared) +
                                       " bytes but stores only " + std::to_string(stored));
    out.assign(count * columns, T{});
    if (count == 0) return;
    const H5Id file_space(H5Dget_space(ds.get()), H5Sclose);
    const hsize_t start[2] = {first, 0};
    const hsize_t extent[2] = {count, columns};
    const int rank = static_cast<int>(s.dims.size());
    const H5Id memory_space(H5Screate_simple(rank, extent, nullptr), H5Sclose);
    if (H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, extent, nullptr) < 0 ||
        H5Dread(ds.get(), memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, out.data()) < 0)
        throw InputError(subject_, "cannot read dataset " + where(path) + " (truncated or damaged file)");
}

std::vector<double> Hdf5File::read_doubles(const std::string& path, std::uint64_t first, std::uint64_t count) const {
    std::vector<double> out;
    read_rows(path, H5NumberClass::floating, H5T_NATIVE_DOUBLE, first, count, out);
    return out;
}

std::vector<std::int64_t> Hdf5File::read_integers(const std::string& path, std::uint64_t first,
                                                  std::uint64_t count) const {
    std::vector<std::int64_t> out;
    read_rows(path, H5NumberClass::integer, H5T_NATIVE_INT64, first, count, out);
    return out;
}

std::vector<std::int64_t> Hdf5File::read_integers(const std::string& path) const {
    return read_integers(path, 0, shape(path).rows());
}

}  // namespace cylacc
