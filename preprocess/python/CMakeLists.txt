# The `cylacc` Python package: the extension cylacc._core (nanobind) and the pure-Python package
# beside it. The build tree's python/ folder is an importable copy of the package
# (build/python/cylacc: links to the .py files and the built extension), which the tests, the
# benchmark and scripts/build.sh's .pth in .venv use; `pip install .` (pyproject.toml,
# scikit-build-core) builds the same target and installs it with the same files.
#
# Python is the project's .venv where there is one (scripts/setup.sh installs nanobind there),
# else the one CMake finds (scikit-build-core passes its own).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
  set(Python_EXECUTABLE ${PROJECT_SOURCE_DIR}/.venv/bin/python)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
if(Python_FOUND AND NOT nanobind_DIR)
  execute_process(COMMAND ${Python_EXECUTABLE} -m nanobind --cmake_dir
                  OUTPUT_VARIABLE nanobind_cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE nanobind_result ERROR_QUIET)
  if(nanobind_result EQUAL 0)
    set(nanobind_DIR ${nanobind_cmake_dir} CACHE PATH "nanobind's CMake package" FORCE)
  endif()
endif()
if(Python_FOUND)
  find_package(nanobind CONFIG QUIET)
endif()
if(NOT nanobind_FOUND)
  message(STATUS "cylacc: Python module not built (no Python with nanobind; scripts/setup.sh installs it)")
  set(CYLACC_PYTHON_MODULE OFF CACHE INTERNAL "")
  return()
endif()
set(CYLACC_PYTHON_MODULE ON CACHE INTERNAL "")
set(CYLACC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")

set(package_dir ${PROJECT_BINARY_DIR}/python/cylacc)
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cylacc/*)
file(MAKE_DIRECTORY ${package_dir})
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  file(CREATE_LINK ${f} ${package_dir}/${name} SYMBOLIC)
endforeach()

file(GLOB module_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NOMINSIZE: the module's own code is optimised as the rest is (-O3, not nanobind's default -Os).
nanobind_add_module(_core NB_STATIC NOMINSIZE ${module_sources})
# nanobind's and Python's headers are third-party: included as SYSTEM, like the others.
set_target_properties(nanobind-static PROPERTIES SYSTEM ON)
target_link_libraries(_core PRIVATE cylacc_validate_passes cylacc_render cylacc_probe cylacc_warnings)
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
set(CYLACC_PYTHON_PATH ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")

install(TARGETS _core LIBRARY DESTINATION cylacc COMPONENT python)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cylacc/ DESTINATION cylacc COMPONENT python)
