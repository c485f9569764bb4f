# libFuzzer targets (CYLACC_FUZZ=ON; clang only). format/'s libraries are instrumented for
# coverage and sanitizers so that the fuzzer sees inside the reader and the validator.
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCYLACC_FUZZ=ON -DCYLACC_BUILD_TESTS=OFF
#   ninja -C build-fuzz archive_fuzz archive_fuzz_seeds
#   build-fuzz/tests/fuzz/archive_fuzz_seeds corpus
#   build/preprocess/cylacc-bake synthetic:rotor:0.0005 --fields pressure --frames 0 -o corpus/baked_rotor.cylacc
#   build/preprocess/cylacc-bake synthetic:inlet:0.0005 --fields velocity --frames 0 --boundary \
#       --structures cyl-bvh,cart-grid -o corpus/baked_inlet.cylacc      (baked archives reach the content checks)
#   build/preprocess/cylacc-bake synthetic:inlet:0.0005 --positions two-float --fields pressure --frames 0 \
#       --structures cart-bvh -o corpus/baked_two_float.cylacc          (position_residuals, K065)
#   build-fuzz/tests/fuzz/archive_fuzz corpus -max_total_time=600 -max_len=1048576
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "CYLACC_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()
set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
foreach(layer cylacc_common cylacc_geometry cylacc_archive)
  target_compile_options(${layer} PRIVATE ${fuzz_flags})
endforeach()

# The fuzz targets read the tests' sample archives (tests/format/archive_samples.h).
cylacc_include_root(fuzz_tests_root ${PROJECT_SOURCE_DIR}/tests)

add_executable(archive_fuzz archive_fuzz.cpp)
target_include_directories(archive_fuzz PRIVATE ${fuzz_tests_root})
target_compile_options(archive_fuzz PRIVATE ${fuzz_flags})
target_link_options(archive_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(archive_fuzz PRIVATE cylacc_format cylacc_warnings)

add_executable(archive_fuzz_seeds archive_fuzz_seeds.cpp)
target_include_directories(archive_fuzz_seeds PRIVATE ${fuzz_tests_root})
target_link_options(archive_fuzz_seeds PRIVATE -fsanitize=address,undefined)
target_link_libraries(archive_fuzz_seeds PRIVATE cylacc_format cylacc_warnings)
