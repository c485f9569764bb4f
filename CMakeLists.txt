cmake_minimum_required(VERSION 3.25)
project(cylacc VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the caller asks otherwise: the structures and the pump generator are
# meant to be measured, and a Debug build is ten times slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CYLACC_WERROR "Treat warnings as errors" OFF)
option(CYLACC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CYLACC_BUILD_TESTS "Build the Catch2 test suite" ON)
option(CYLACC_BUILD_BENCH "Build the benchmark programs under bench/" ON)
option(CYLACC_FUZZ "Build the libFuzzer targets under tests/fuzz (clang only)" OFF)
option(CYLACC_PYTHON "Build the Python module (preprocess/python) where Python and nanobind are found" ON)

# Warnings apply to cylacc's own targets only (see cylacc_target_defaults), never to
# third-party headers, which are included as SYSTEM.
add_library(cylacc_warnings INTERFACE)
target_compile_options(cylacc_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wimplicit-fallthrough
  # GCC 12 reports impossible overlaps in inlined std::string concatenation ("x" + std::string),
  # GCC bug 105329; the warning finds nothing real in cylacc's code and is off until GCC 13.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  $<$<BOOL:${CYLACC_WERROR}>:-Werror>)
if(CYLACC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

# The Python module links the static libraries into a shared object, which needs them compiled
# position-independent (free on x86-64: the executables are position-independent already).
if(CYLACC_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# cylacc_include_root(OUT FOLDER): the include root that exposes FOLDER (an absolute path inside
# the source tree) and nothing else: include_roots/<id>/<FOLDER's path> in the build tree is a
# link to FOLDER, so code that can see this root writes `#include "format/geometry/vec3.h"` and
# can reach no sibling folder through it.
function(cylacc_include_root out folder)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${folder})
  string(MAKE_C_IDENTIFIER "${rel}" id)
  set(root ${PROJECT_BINARY_DIR}/include_roots/${id})
  get_filename_component(parent ${root}/${rel} DIRECTORY)
  file(MAKE_DIRECTORY ${parent})
  file(REMOVE ${root}/${rel})
  file(CREATE_LINK ${folder} ${root}/${rel} SYMBOLIC)
  set(${out} ${root} PARENT_SCOPE)
endfunction()

# cylacc_library(NAME DIR [DEPS ...]): one static library per folder, its sources found by glob
# so that adding a file needs no CMake edit. The DEPS of each call are the dependency graph, and
# the build enforces it: a library publishes only its own folder's include root, so a header of a
# library that is not among a target's (transitive) DEPS is "No such file" there (runtime/ cannot
# include preprocess/, format/ cannot include tests/ or shaders/; tests/layering checks this).
# A folder that holds only headers so far becomes an INTERFACE library.
function(cylacc_library name dir)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  cylacc_include_root(root ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
  # The include roots are the build tree's (BUILD_INTERFACE): an installed library's headers
  # are found where cmake/install.cmake puts them.
  set(roots $<BUILD_INTERFACE:${root}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${roots})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE $<BUILD_INTERFACE:cylacc_warnings>)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${roots})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# cylacc_tool(NAME SOURCE DEPS...): one of the command-line programs, installed into bin/ as part
# of the Debian package cylacc (cmake/install.cmake).
function(cylacc_tool name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} cylacc_warnings)
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
endfunction()

add_subdirectory(format)
add_subdirectory(preprocess)
add_subdirectory(shaders)
add_subdirectory(runtime)
if(CYLACC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installed: the tools, the specification and schemas, the cylacc::format CMake package; and
# the Debian packages that `cpack -G DEB` makes of them.
include(cmake/install.cmake)

if(CYLACC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CYLACC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
