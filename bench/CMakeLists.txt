# Benchmarks are programs, not tests: they print the machine, their inputs, and figures as
# ratios against a baseline measured in the same run. Nothing here is run by ctest.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
cylacc_include_root(bench_root ${CMAKE_CURRENT_SOURCE_DIR})
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE cylacc_structures cylacc_synthetic cylacc_oracles cylacc_exact cylacc_mesh cylacc_runtime cylacc_probe cylacc_warnings)
  target_include_directories(${name} PRIVATE ${bench_root})
endforeach()
