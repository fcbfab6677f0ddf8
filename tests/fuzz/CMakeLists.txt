# libFuzzer target for the BVH reader (clang only). Included from the top
# level when POSESKETCH_FUZZ is ON:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DPOSESKETCH_FUZZ=ON
#   cmake --build build-fuzz --target bvh_reader_fuzz
#   build-fuzz/bvh_reader_fuzz -max_total_time=120 <corpus dir>
option(POSESKETCH_FUZZ "Build the libFuzzer targets (clang only)" OFF)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "POSESKETCH_FUZZ needs clang (libFuzzer); configure with CXX=clang++")
endif()

# The reader's own sources are compiled into the target so that they carry the
# fuzzer's coverage instrumentation, whatever the rest of the build uses.
add_executable(bvh_reader_fuzz
  ${CMAKE_SOURCE_DIR}/tests/fuzz/bvh_reader_fuzz.cpp
  ${CMAKE_SOURCE_DIR}/core/bvh_reader.cpp
  ${CMAKE_SOURCE_DIR}/core/bvh_writer.cpp
  ${CMAKE_SOURCE_DIR}/core/byte_source.cpp
  ${CMAKE_SOURCE_DIR}/core/sha256.cpp
  ${CMAKE_SOURCE_DIR}/core/skeleton.cpp)
target_include_directories(bvh_reader_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/core)
target_compile_definitions(bvh_reader_fuzz PRIVATE GLM_FORCE_XYZW_ONLY)
target_link_libraries(bvh_reader_fuzz PRIVATE glm::glm)
target_compile_options(bvh_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(bvh_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
