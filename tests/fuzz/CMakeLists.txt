# The libFuzzer targets (clang only), one executable each, included from the
# top level when POSESKETCH_FUZZ is ON (which instruments the whole build):
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -DPOSESKETCH_FUZZ=ON
#   cmake --build build-fuzz --target ingest_fuzz
#   build-fuzz/ingest_fuzz -max_total_time=600 <corpus dir>
# scripts/fuzz.sh builds them all and runs each with seeds from
# tests/fuzz/inputs and the shared corpus.
set(POSESKETCH_FUZZ_TARGETS bvh_reader ingest sketch search_options index_config role_overrides index_image)
foreach(target ${POSESKETCH_FUZZ_TARGETS})
  add_executable(${target}_fuzz ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_main.cpp
                 ${CMAKE_SOURCE_DIR}/tests/fuzz/${target}_fuzz.cpp ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_support.cpp)
  target_compile_definitions(${target}_fuzz PRIVATE POSESKETCH_FUZZ_TARGET=${target})
  target_link_libraries(${target}_fuzz PRIVATE posesketch_sqlite)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets)
foreach(target ${POSESKETCH_FUZZ_TARGETS})
  add_dependencies(fuzz_targets ${target}_fuzz)
endforeach()
