# The Python package's pytest suite, one ctest entry per test function (like the Catch2 cases),
# run against the build tree's package (build/python) with the tools beside it. The first entry
# bakes the archives the others share.
set(python_env
  PYTHONPATH=${CYLACC_PYTHON_PATH}
  CYLACC_BUILD_DIR=${PROJECT_BINARY_DIR}
  CYLACC_TEST_DATA=${CMAKE_CURRENT_BINARY_DIR}/data
  MPLBACKEND=Agg)
set(pytest ${CYLACC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider --rootdir=${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME "python: bake the shared test archives"
         COMMAND ${CYLACC_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/conftest.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties("python: bake the shared test archives" PROPERTIES
                     ENVIRONMENT "${python_env}" FIXTURES_SETUP python_archives TIMEOUT 600)

file(GLOB test_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(file ${test_files})
  get_filename_component(module ${file} NAME_WE)
  file(STRINGS ${file} defs REGEX "^def test_[A-Za-z0-9_]+")
  foreach(def ${defs})
    string(REGEX REPLACE "^def (test_[A-Za-z0-9_]+).*" "\\1" name "${def}")
    add_test(NAME "python: ${module}::${name}" COMMAND ${pytest} ${file}::${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties("python: ${module}::${name}" PROPERTIES
                         ENVIRONMENT "${python_env}" FIXTURES_REQUIRED python_archives TIMEOUT 600)
  endforeach()
endforeach()
