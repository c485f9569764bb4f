#pragma once
// The one version string of cylacc: what every tool's --version prints and what an archive's
// bake_metadata records as its writer (tool_version). It is the project version, then, in a
// git checkout, "+git." and the source revision (12 hex digits), and ".dirty" when tracked files
// differ from that revision: "0.1.0+git.6c12664e1f2a". A source tree without git history gives
// the project version alone. Written at build time by cmake/revision.cmake (docs/DESIGN.md §7).
#include <string_view>

namespace cylacc {

std::string_view version();

}  // namespace cylacc
