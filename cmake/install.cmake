# What `cmake --install` puts under the prefix, and the Debian packages `cpack -G DEB` makes of it.
# Two components, one package each:
#   tools  bin/cylacc-*  (cylacc_tool installs each), share/cylacc/: the archive specification,
#          its Kaitai Struct description and the JSON Schemas of the reports and scene files
#          -> cylacc_<version>_<arch>.deb
#   dev    the CMake package `cylacc` for programs that read archives: the static libraries of
#          format/ (cylacc::common, cylacc::geometry, cylacc::archive; cylacc::format is all of
#          them), their headers under include/cylacc/format/..., included as the build includes
#          them ("format/archive/archive_reader.h"), and lib/cmake/cylacc/
#          -> cylacc-dev_<version>_<arch>.deb
# Nothing installed refers back to the source or build tree: the shaders are compiled in, and no
# tool reads a file of its own at run time (tests/install checks every installed file).
include(CMakePackageConfigHelpers)

file(GLOB cylacc_json_schemas CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/*.schema.json)
install(FILES ${PROJECT_SOURCE_DIR}/schemas/ARCHIVE.md ${PROJECT_SOURCE_DIR}/schemas/cylacc.ksy
              ${cylacc_json_schemas}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cylacc COMPONENT tools)

set(cylacc_package_libraries cylacc_common cylacc_geometry cylacc_archive cylacc_format)
foreach(library IN LISTS cylacc_package_libraries)
  string(REGEX REPLACE "^cylacc_" "" export_name ${library})
  set_target_properties(${library} PROPERTIES EXPORT_NAME ${export_name})
endforeach()
install(TARGETS ${cylacc_package_libraries} EXPORT cylaccTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cylacc)
foreach(layer common geometry archive)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/format/${layer}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cylacc/format/${layer} COMPONENT dev
          FILES_MATCHING PATTERN "*.h" PATTERN "*.glsl")
endforeach()

set(cylacc_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/cylacc)
install(EXPORT cylaccTargets NAMESPACE cylacc:: DESTINATION ${cylacc_cmake_dir} COMPONENT dev)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/cylaccConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cylaccConfig.cmake INSTALL_DESTINATION ${cylacc_cmake_dir})
# 0.x: a minor version may change the interface, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cylaccConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cylaccConfig.cmake ${PROJECT_BINARY_DIR}/cylaccConfigVersion.cmake
        DESTINATION ${cylacc_cmake_dir} COMPONENT dev)

# The Debian packages. The tools' dependencies are the packages of the shared libraries they
# link (dpkg-shlibdeps, from dpkg-dev; CPack also needs `file`), and a Vulkan driver, which the
# loader libvulkan1 opens at run time and no library names: Mesa's lavapipe renders on the CPU,
# and the font cylacc-render's PNG legend is drawn with (fonts-dejavu-core's DejaVuSans.ttf).
# The static libraries of cylacc-dev need the headers and link libraries of zstd, xxHash and
# nlohmann-json, and pkg-config, through which cylaccConfig.cmake finds the first two. Each
# package's description begins with its own one-line summary (CPack prepends
# CPACK_PACKAGE_DESCRIPTION_SUMMARY to both when it is set, so it is not).
set(CPACK_PACKAGE_NAME cylacc)
set(CPACK_PACKAGE_VENDOR cylacc)
set(CPACK_PACKAGE_CONTACT "cylacc developers")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL tools dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME cylacc)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION science)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "mesa-vulkan-drivers | vulkan-icd, fonts-dejavu-core")
set(CPACK_DEBIAN_TOOLS_DESCRIPTION "point location and volume rendering of hexahedral CFD meshes
cylacc-bake bakes hexahedral meshes (VTK, VTU, PVD, VTKHDF, CGNS, a synthetic pump) into .cylacc archives with
grids and BVHs built in cylindrical and Cartesian coordinates; cylacc-validate checks an archive
from the bytes up; cylacc-render ray-casts it on a Vulkan device.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME cylacc-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libzstd-dev, libxxhash-dev, nlohmann-json3-dev, pkg-config")
set(CPACK_DEBIAN_DEV_DESCRIPTION "reader of cylacc archives, as a CMake package
find_package(cylacc CONFIG) gives cylacc::format: the reader of .cylacc archives and the plain
layouts of their records, as static libraries and headers.")
include(CPack)
