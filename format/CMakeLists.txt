# format/: what every tool shares, in three layers, each its own library that sees only the
# layers below it. It links nothing heavy: zstd, xxHash, nlohmann-json, threads.
#   common/    errors, exit codes, files (atomic writes, memory maps), threads, progress, the
#              command-line table, work counters
#   geometry/  vectors, cells, the axis frame and (r, θ, h), cell bounds, the hex predicate, the
#              error model, the structures' plain-data layouts and their CPU traversal, and the
#              C++/GLSL layout macros (gpu_shared.h) through which the shaders read the same records
#   archive/   the .cylacc container (layout, codecs, checksums, reader, writer, validator) and
#              the scene archive that indexes its sections
cylacc_library(cylacc_common   common   DEPS Threads::Threads)
# The headers are C++20 (std::span, std::bit_cast): a program that includes them, through the
# installed package too, compiles as C++20.
target_compile_features(cylacc_common PUBLIC cxx_std_20)
# cylacc::version() (format/common/version.h) is written on every build from the git revision.
set(version_source ${PROJECT_BINARY_DIR}/generated/cylacc_version.cpp)
add_custom_target(cylacc_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DOUT=${version_source} -P ${PROJECT_SOURCE_DIR}/cmake/revision.cmake
  BYPRODUCTS ${version_source}
  VERBATIM)
target_sources(cylacc_common PRIVATE ${version_source})
add_dependencies(cylacc_common cylacc_revision)
cylacc_library(cylacc_geometry geometry DEPS cylacc_common)
cylacc_library(cylacc_archive  archive  DEPS cylacc_geometry PkgConfig::ZSTD PkgConfig::XXHASH nlohmann_json::nlohmann_json)

# All of format/, for the tools and tests that want the whole shared layer.
add_library(cylacc_format INTERFACE)
target_link_libraries(cylacc_format INTERFACE cylacc_archive)
