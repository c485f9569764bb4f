# One Catch2 executable per area, mirroring the source folders (tests/bounds pins
# preprocess/bounds, and so on); every TEST_CASE is its own ctest entry.
find_package(Catch2 2 REQUIRED)
include(Catch)

# cylacc_test_suite(AREA DEPS...): tests/AREA/*_test.cpp -> AREA_tests. Only the suites that
# run the built tools as a user would (cli, and install, which installs them) depend on them, so
# the others build without them.
# Tests include their shared headers by path ("tests/bounds/corpus.h") through the tests' own
# include root, beside the roots of the libraries they link; the runtime tests also read the
# shaders' C++/GLSL headers ("shaders/section_gather.h").
cylacc_include_root(cylacc_tests_root ${CMAKE_CURRENT_SOURCE_DIR})
cylacc_include_root(cylacc_shaders_root ${PROJECT_SOURCE_DIR}/shaders)

function(cylacc_test_suite area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target ${area}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} Catch2::Catch2WithMain cylacc_warnings)
  target_include_directories(${target} PRIVATE ${cylacc_tests_root} ${cylacc_shaders_root})
  target_compile_definitions(${target} PRIVATE
    CYLACC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CYLACC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/${area}/data")
  if(area STREQUAL "cli" OR area STREQUAL "install")
    target_compile_definitions(${target} PRIVATE
      CYLACC_BAKE_EXE="$<TARGET_FILE:cylacc-bake>"
      CYLACC_VALIDATE_EXE="$<TARGET_FILE:cylacc-validate>"
      CYLACC_RENDER_EXE="$<TARGET_FILE:cylacc-render>")
    add_dependencies(${target} cylacc-bake cylacc-validate cylacc-render)
  endif()
  set(labels)
  if(area STREQUAL "install")
    # `cmake --install` of this build, and CMake projects configured and built against it.
    target_compile_definitions(${target} PRIVATE
      CYLACC_BUILD_DIR="${PROJECT_BINARY_DIR}"
      CYLACC_CMAKE_COMMAND="${CMAKE_COMMAND}"
      CYLACC_CMAKE_GENERATOR="${CMAKE_GENERATOR}"
      CYLACC_MAKE_PROGRAM="${CMAKE_MAKE_PROGRAM}"
      CYLACC_CXX_COMPILER="${CMAKE_CXX_COMPILER}"
      # Instrumented static libraries link only into programs built with the same sanitizers.
      CYLACC_EXTERNAL_FLAGS="$<$<BOOL:${CYLACC_SANITIZE}>:-fsanitize=address,undefined>")
    set(labels LABELS install)
  endif()
  catch_discover_tests(${target} TEST_PREFIX "${area}: " PROPERTIES TIMEOUT 600 ${labels})
endfunction()

# The stiff and extreme geometry corpus of tests/bounds, reused by the structures tests.
add_library(cylacc_test_corpus STATIC bounds/corpus.cpp)
target_link_libraries(cylacc_test_corpus PUBLIC cylacc_bounds PRIVATE cylacc_warnings)
target_include_directories(cylacc_test_corpus PUBLIC ${cylacc_tests_root})

cylacc_test_suite(format     cylacc_format)
cylacc_test_suite(mesh       cylacc_mesh)
cylacc_test_suite(synthetic  cylacc_synthetic cylacc_bounds)
cylacc_test_suite(bounds     cylacc_bounds cylacc_synthetic cylacc_exact cylacc_test_corpus)
cylacc_test_suite(structures cylacc_structures cylacc_synthetic cylacc_test_corpus)
cylacc_test_suite(oracles    cylacc_oracles cylacc_structures cylacc_synthetic cylacc_mesh cylacc_test_corpus)
cylacc_test_suite(cli        cylacc_cli cylacc_runtime cylacc_cgns)  # cgns: which CGNS files the bake reads
cylacc_test_suite(bake       cylacc_bake cylacc_probe)
cylacc_test_suite(validate   cylacc_validate_passes)
cylacc_test_suite(runtime    cylacc_runtime cylacc_shader_reflection)
cylacc_test_suite(render     cylacc_runtime)
cylacc_test_suite(render_gpu cylacc_runtime cylacc_structures cylacc_synthetic cylacc_bake)  # bake: a two-float archive
cylacc_test_suite(install    cylacc_format)
cylacc_test_suite(periodic   cylacc_validate_passes cylacc_runtime)

# The layering tests compile one-line sources with the include flags each library's own sources
# get: one flags file per library, written at generate time.
set(layering_dir ${CMAKE_CURRENT_BINARY_DIR}/layering)
foreach(lib cylacc_common cylacc_geometry cylacc_archive cylacc_vulkan cylacc_image cylacc_render
            cylacc_mesh cylacc_bounds cylacc_structures)
  file(GENERATE OUTPUT ${layering_dir}/${lib}.flags
       CONTENT "-I$<JOIN:$<TARGET_PROPERTY:${lib},INCLUDE_DIRECTORIES>,\n-I>\n")
endforeach()
cylacc_test_suite(layering cylacc_format)
target_compile_definitions(layering_tests PRIVATE CYLACC_LAYERING_DIR="${layering_dir}"
                                                  CYLACC_CXX_COMPILER="${CMAKE_CXX_COMPILER}")

# The third-party view of the archive: the parser the Kaitai Struct compiler generates from
# schemas/cylacc.ksy reads archives written by format/ and must see what the C++ reader sees, and
# a reader written from schemas/ARCHIVE.md alone must locate points as the C++ locator does.
# Needs node with schemas/tools/node_modules (scripts/setup.sh) and the project's virtualenv.
add_executable(archive_dump format/archive_dump.cpp format/archive_dump_records.cpp format/archive_dump_locate.cpp)
target_link_libraries(archive_dump PRIVATE cylacc_format ZLIB::ZLIB cylacc_warnings)
target_include_directories(archive_dump PRIVATE ${cylacc_tests_root})
find_program(CYLACC_NODE node)
set(cylacc_venv_python ${PROJECT_SOURCE_DIR}/.venv/bin/python)
if(CYLACC_NODE AND EXISTS ${cylacc_venv_python}
   AND EXISTS ${PROJECT_SOURCE_DIR}/schemas/tools/node_modules/kaitai-struct-compiler)
  foreach(check IN ITEMS ksy_parse spec_reader)
    set(name_ksy_parse "format: ksy parses real archives as the C++ reader does")
    set(name_spec_reader "format: a reader written from the spec locates points as the C++ locator does")
    add_test(NAME "${name_${check}}"
      COMMAND ${cylacc_venv_python} ${CMAKE_CURRENT_SOURCE_DIR}/format/${check}_test.py
        --node ${CYLACC_NODE} --source-dir ${PROJECT_SOURCE_DIR}
        --dump-exe $<TARGET_FILE:archive_dump> --bake-exe $<TARGET_FILE:cylacc-bake>
        --work-dir ${CMAKE_CURRENT_BINARY_DIR}/${check})
    # Labelled so that the sanitizer rerun of scripts/test.sh, which builds the suites alone and
    # not the tools these drive, can leave them out.
    set_tests_properties("${name_${check}}" PROPERTIES TIMEOUT 120 LABELS spec-readers)
  endforeach()
else()
  message(STATUS "ksy parse and spec reader tests skipped: needs node, schemas/tools/node_modules and ${cylacc_venv_python}")
endif()

# The Python package (preprocess/python) under pytest, where the module is built.
if(CYLACC_PYTHON_MODULE)
  add_subdirectory(python)
endif()
