#pragma once
// The pieces of the extension module cylacc._core (preprocess/python/module.cpp), each binding
// one part of cylacc; the pure-Python package (preprocess/python/cylacc/) wraps them with type
// hints, docstrings and the conversions from keyword arguments to the tools' options.
#include <cstddef>
#include <mutex>
#include <type_traits>
#include <utility>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include "format/archive/scene_archive.h"

namespace cylacc::python {

namespace nb = nanobind;

// What cylacc._core.Archive holds: the mapped archive, checked at open.
struct ArchiveHandle {
    explicit ArchiveHandle(SceneArchive s) : scene(std::move(s)) {}
    SceneArchive scene;
    std::mutex cold_frames;  // SceneArchive decodes a cold field frame on first use, once
};

// An archive and its sections (archive_binding.cpp): the memory-mapped SceneArchive, views of
// its sections, locate and probe.
void bind_archive(nb::module_& m);
// bake, bake of arrays, validate and render (tools_binding.cpp).
void bind_tools(nb::module_& m);

// A new numpy array of Scalar that owns `values` (moved into it, no copy), of the given shape:
// a std::vector or an OutputArray of Scalar, or of records of Scalars (Vec3f as (n, 3) float32).
template <class Scalar, class Container>
nb::ndarray<nb::numpy, Scalar> owned_array(Container&& values, std::vector<std::size_t> shape) {
    using Owned = std::remove_cvref_t<Container>;
    static_assert(sizeof(*values.data()) % sizeof(Scalar) == 0);
    auto* owned = new Owned(std::move(values));
    nb::capsule owner(owned, [](void* p) noexcept { delete static_cast<Owned*>(p); });
    return nb::ndarray<nb::numpy, Scalar>(reinterpret_cast<Scalar*>(owned->data()), shape.size(), shape.data(), owner);
}

}  // namespace cylacc::python
