#pragma once
// Reading back the colour of an OpenEXR image, such as cylacc-render wrote: what a new render is
// compared with (cylacc-render --compare).
#include <filesystem>

#include "runtime/image/image.h"

namespace cylacc {

// The R, G, B, A channels of the image at `path` (any pixel type OpenEXR converts to float; a
// missing channel is an error, not zero), row 0 at the top; the other channels are not read.
// Every failure (no such file, not OpenEXR, a missing channel, an empty or huge data window) is
// an InputError(path, problem).
Image read_exr_rgba(const std::filesystem::path& path);

}  // namespace cylacc
