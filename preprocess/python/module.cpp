// cylacc._core: the extension module of the `cylacc` Python package.
#include "binding.h"

#include "format/common/error.h"

NB_MODULE(_core, m) {
    namespace nb = nanobind;
    m.doc() = "cylacc's C++ core; use the cylacc package, which wraps it.";
    // The tools' one-line messages, as Python exceptions: bad input (a file, a value) is a
    // ValueError, a wrong option (an unknown keyword, a value of the wrong form) a TypeError.
    nb::exception<cylacc::InputError>(m, "Error", PyExc_ValueError);
    nb::exception<cylacc::UsageError>(m, "UsageError", PyExc_TypeError);
    cylacc::python::bind_archive(m);
    cylacc::python::bind_tools(m);
}
