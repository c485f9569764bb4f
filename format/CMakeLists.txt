# format/: the archive, the plain-data layouts every tool shares, the geometry arithmetic the
# shaders mirror, and the small CLI helpers. It links nothing heavy: zstd, xxHash, threads.
cylacc_library(cylacc_format . DEPS PkgConfig::ZSTD PkgConfig::XXHASH Threads::Threads nlohmann_json::nlohmann_json)
