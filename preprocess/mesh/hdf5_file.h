#pragma once
// A thin, checked layer over the HDF5 C library for the VTKHDF reader: handles that close
// themselves, and dataset reads that refuse what a hostile file could use against the reader
// (wrong type class, wrong rank, rows out of range, sizes the stored bytes cannot hold). Every
// failure is an InputError naming the file and the object; HDF5's own error stack printing is
// switched off, so that line is the only output.
//
// The Debian HDF5 library is not built thread-safe: every call goes through hdf5_lock(), which
// is recursive so that a reader holding it may read a field's first frame through Field::read.
#include <hdf5.h>

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace cylacc {

std::recursive_mutex& hdf5_lock();

// An HDF5 identifier closed by its matching H5*close on destruction.
class H5Id {
public:
    using Closer = herr_t (*)(hid_t);
    H5Id() = default;
    H5Id(hid_t id, Closer close) : id_(id), close_(close) {}
    H5Id(H5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
    H5Id& operator=(H5Id&& o) noexcept;
    H5Id(const H5Id&) = delete;
    H5Id& operator=(const H5Id&) = delete;
    ~H5Id();
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }

private:
    hid_t id_ = H5I_INVALID_HID;
    Closer close_ = nullptr;
};

// What kind of numbers a dataset holds.
enum class H5NumberClass { integer, floating, other };

// One opened HDF5 file, read only. `subject` (the path) names it in every error.
class Hdf5File {
public:
    // Throws InputError(path, ...) if the file cannot be opened or is not HDF5.
    explicit Hdf5File(const std::string& path);
    const std::string& subject() const { return subject_; }

    // Whether the group or dataset at `path` ("/VTKHDF/Steps") exists; every component is checked.
    bool exists(const std::string& path) const;
    // The names of the links in group `path`, in HDF5's name order.
    std::vector<std::string> children(const std::string& path) const;
    // A string attribute (fixed or variable length), or nullopt when absent.
    std::optional<std::string> string_attribute(const std::string& object, const std::string& name) const;
    // An integer attribute's values, or nullopt when absent.
    std::optional<std::vector<std::int64_t>> integer_attribute(const std::string& object, const std::string& name) const;

    struct DatasetShape {
        std::vector<std::uint64_t> dims;
        H5NumberClass number_class = H5NumberClass::other;
        std::uint64_t rows() const { return dims.empty() ? 1 : dims[0]; }
        // Values per row: the product of the dimensions after the first.
        std::uint64_t columns() const;
    };
    // Throws InputError if `path` is not a dataset.
    DatasetShape shape(const std::string& path) const;

    // Rows [first, first + count) of a dataset of rank 1 or 2, converted to double or int64.
    // Throws InputError naming the dataset if it is missing, of another number class than
    // `expect`, has too few rows, or stores too few bytes for what it declares.
    std::vector<double> read_doubles(const std::string& path, std::uint64_t first, std::uint64_t count) const;
    std::vector<std::int64_t> read_integers(const std::string& path, std::uint64_t first, std::uint64_t count) const;
    // The whole of a rank-1 integer dataset.
    std::vector<std::int64_t> read_integers(const std::string& path) const;

private:
    H5Id open_dataset(const std::string& path) const;
    // Reads rows [first, first + count) into `out` (resized to count x columns) as `memory_type`.
    template <class T>
    void read_rows(const std::string& path, H5NumberClass expect, hid_t memory_type, std::uint64_t first,
                   std::uint64_t count, std::vector<T>& out) const;

    std::string subject_;
    H5Id file_;
};

}  // namespace cylacc
