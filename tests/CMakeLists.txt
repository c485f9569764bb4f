# One Catch2 executable per area, mirroring the source folders (tests/bounds pins
# preprocess/bounds, and so on); every TEST_CASE is its own ctest entry.
find_package(Catch2 2 REQUIRED)
include(Catch)

# cylacc_test_suite(AREA DEPS...): tests/AREA/*_test.cpp -> AREA_tests.
function(cylacc_test_suite area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target ${area}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} Catch2::Catch2WithMain cylacc_warnings)
  target_compile_definitions(${target} PRIVATE
    CYLACC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CYLACC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/${area}/data"
    CYLACC_BAKE_EXE="$<TARGET_FILE:cylacc-bake>"
    CYLACC_VALIDATE_EXE="$<TARGET_FILE:cylacc-validate>"
    CYLACC_RENDER_EXE="$<TARGET_FILE:cylacc-render>")
  add_dependencies(${target} cylacc-bake cylacc-validate cylacc-render)
  catch_discover_tests(${target} TEST_PREFIX "${area}: " PROPERTIES TIMEOUT 600)
endfunction()

cylacc_test_suite(format     cylacc_format)
cylacc_test_suite(mesh       cylacc_mesh)
cylacc_test_suite(synthetic  cylacc_synthetic cylacc_bounds)
cylacc_test_suite(bounds     cylacc_bounds cylacc_synthetic cylacc_exact)
cylacc_test_suite(structures cylacc_structures cylacc_synthetic)
cylacc_test_suite(oracles    cylacc_oracles cylacc_structures cylacc_synthetic)
cylacc_test_suite(cli        cylacc_cli)
