# shaders/: every *.comp is compiled by glslc to SPIR-V at build time, checked by spirv-val and
# embedded in the library cylacc_shaders as words: generated/shaders/<name>.spv.h declares
# `std::span<const std::uint32_t> cylacc::shaders::<name>()`. Shaders include shared headers by
# their path from the source root (`#include "format/geometry/gpu_shared.h"`); glslc's depfile makes an
# edit to any included header rebuild the shaders that include it. *.glsl and *.h here are
# include files, not compiled on their own.
#
# Each shader is also compiled without optimisation, which keeps the names of its structs and
# members, into the library cylacc_shader_reflection (`cylacc::shaders::<name>_reflection()`):
# tests/runtime/gpu_shared_test.cpp reads the layouts glslang gave every struct the shaders read
# from it. Optimisation does not move an Offset or ArrayStride, it only strips the names.
find_package(Vulkan REQUIRED COMPONENTS glslc)
find_program(CYLACC_SPIRV_VAL spirv-val REQUIRED)

# Vulkan 1.2 is the oldest target with buffer device address in core; the runtime asks for 1.2.
set(CYLACC_SPIRV_ENV vulkan1.2)

cylacc_include_root(shaders_root ${CMAKE_CURRENT_SOURCE_DIR})
cylacc_include_root(common_root ${PROJECT_SOURCE_DIR}/format/common)
cylacc_include_root(geometry_root ${PROJECT_SOURCE_DIR}/format/geometry)
set(shader_includes -I${shaders_root} -I${common_root} -I${geometry_root})

file(GLOB shader_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp)
set(gen_dir ${PROJECT_BINARY_DIR}/generated/shaders)
file(MAKE_DIRECTORY ${gen_dir})

# Variants: a shader compiled again with a define, embedded as <name>_<variant>. raycast.comp's
# two_float variant tests cells in double for archives with two-float positions; it alone needs
# the Float64 capability, so the plain module still runs on a device without shaderFloat64.
set(raycast_variants "two_float=CYLACC_TWO_FLOAT")

set(embedded_sources)
set(reflection_sources)
# Compiles shaders/<source> (with -D<define> unless empty) into <name>.spv and, without
# optimisation, <name>_reflection.spv, and embeds both.
function(cylacc_add_shader name source define)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  set(defines)
  if(define)
    set(defines -D${define})
  endif()
  set(spv ${gen_dir}/${name}.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND Vulkan::glslc --target-env=${CYLACC_SPIRV_ENV} -O -Werror ${shader_includes} ${defines}
            -MD -MF ${spv}.d -MT ${spv} -o ${spv} ${src}
    COMMAND ${CYLACC_SPIRV_VAL} --target-env ${CYLACC_SPIRV_ENV} ${spv}
    DEPENDS ${src}
    DEPFILE ${spv}.d
    COMMENT "glslc + spirv-val ${name} (${source} ${defines})"
    VERBATIM)
  add_custom_command(
    OUTPUT ${gen_dir}/${name}.spv.h ${gen_dir}/${name}.spv.cpp
    COMMAND ${CMAKE_COMMAND} -DSPV=${spv} -DNAME=${name} -DSOURCE=${source} -DOUT_DIR=${gen_dir}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    DEPENDS ${spv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    COMMENT "embed ${name}.spv"
    VERBATIM)
  set(embedded_sources ${embedded_sources} ${gen_dir}/${name}.spv.cpp PARENT_SCOPE)

  set(named_spv ${gen_dir}/${name}_reflection.spv)
  add_custom_command(
    OUTPUT ${named_spv}
    COMMAND Vulkan::glslc --target-env=${CYLACC_SPIRV_ENV} -O0 -Werror ${shader_includes} ${defines}
            -MD -MF ${named_spv}.d -MT ${named_spv} -o ${named_spv} ${src}
    DEPENDS ${src}
    DEPFILE ${named_spv}.d
    COMMENT "glslc -O0 ${name} (names kept for the layout test)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${gen_dir}/${name}_reflection.spv.h ${gen_dir}/${name}_reflection.spv.cpp
    COMMAND ${CMAKE_COMMAND} -DSPV=${named_spv} -DNAME=${name}_reflection -DSOURCE=${source}
            -DOUT_DIR=${gen_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    DEPENDS ${named_spv} ${CMAKE_CURRENT_SOURCE_DIR}/embed_spirv.cmake
    COMMENT "embed ${name}_reflection.spv"
    VERBATIM)
  set(reflection_sources ${reflection_sources} ${gen_dir}/${name}_reflection.spv.cpp PARENT_SCOPE)
endfunction()

foreach(src IN LISTS shader_sources)
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(source ${src} NAME)
  if(NOT name MATCHES "^[a-z][a-z0-9_]*$")
    message(FATAL_ERROR "shader ${src}: the name must be a C++ identifier in snake_case")
  endif()
  cylacc_add_shader(${name} ${source} "")
  foreach(variant IN LISTS ${name}_variants)
    string(REPLACE "=" ";" parts ${variant})
    list(GET parts 0 suffix)
    list(GET parts 1 define)
    cylacc_add_shader(${name}_${suffix} ${source} ${define})
  endforeach()
endforeach()

add_library(cylacc_shaders STATIC ${embedded_sources})
target_include_directories(cylacc_shaders PUBLIC ${PROJECT_BINARY_DIR}/generated)
add_library(cylacc_shader_reflection STATIC ${reflection_sources})
target_include_directories(cylacc_shader_reflection PUBLIC ${PROJECT_BINARY_DIR}/generated)
