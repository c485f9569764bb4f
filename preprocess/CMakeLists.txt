# preprocess/: everything that reads meshes and writes archives. Only here do CGAL, Embree and
# OpenMesh appear, each in its own folder so that the rest compiles without them.
find_package(CGAL REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)  # CGAL's FindOpenMesh breaks a plain call; use the config
# The solver formats' libraries (Debian's libhdf5-dev and libcgns-dev): HDF5 through its
# pkg-config file, the CGNS library, which ships none, by its header and library.
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
find_path(CGNS_INCLUDE_DIR cgnslib.h REQUIRED)
find_library(CGNS_LIBRARY cgns REQUIRED)
add_library(cylacc_cgns INTERFACE)
target_include_directories(cylacc_cgns SYSTEM INTERFACE ${CGNS_INCLUDE_DIR})
target_link_libraries(cylacc_cgns INTERFACE ${CGNS_LIBRARY} PkgConfig::HDF5)

cylacc_library(cylacc_mesh       mesh       DEPS cylacc_format ZLIB::ZLIB pugixml::pugixml PkgConfig::HDF5 cylacc_cgns)
cylacc_library(cylacc_synthetic  synthetic  DEPS cylacc_mesh)
cylacc_library(cylacc_bounds     bounds     DEPS cylacc_format cylacc_mesh CGAL::CGAL)  # CGAL: intervals certify validity
cylacc_library(cylacc_structures structures DEPS cylacc_bounds)
cylacc_library(cylacc_exact      exact      DEPS cylacc_bounds CGAL::CGAL)
cylacc_library(cylacc_oracles    oracles    DEPS cylacc_bounds embree OpenMeshCore)
cylacc_library(cylacc_periodic   periodic   DEPS cylacc_mesh)
cylacc_library(cylacc_cli        cli        DEPS cylacc_mesh cylacc_synthetic cylacc_bounds cylacc_structures cylacc_periodic)

cylacc_library(cylacc_bake       bake       DEPS cylacc_cli cylacc_oracles)
cylacc_library(cylacc_validate_passes validate DEPS cylacc_bake cylacc_exact cylacc_oracles)

cylacc_tool(cylacc-bake     tools/cylacc_bake.cpp     cylacc_bake)
cylacc_tool(cylacc-validate tools/cylacc_validate.cpp cylacc_validate_passes)

# python/: the `cylacc` Python package, its nanobind extension linking bake, validate, the probe
# and the renderer. It sits at the top of the dependency graph, so it lives here and not in
# runtime/, which never links CGAL, Embree or OpenMesh.
if(CYLACC_PYTHON)
  add_subdirectory(python)
endif()
