# The retrieval-quality benchmark (docs/quality-bench.md): run it with
# bench/quality/run.sh.
add_library(posesketch_quality STATIC
    deterministic_random.cpp
    query_generator.cpp
    quality_scores.cpp
    cell_boundary.cpp
    corpus.cpp
    query_set.cpp
    sequence_levels.cpp
    nearest_neighbour_scan.cpp
    core_search_backend.cpp
    sql_search_backend.cpp)
target_include_directories(posesketch_quality PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posesketch_quality PUBLIC posesketch_sqlite PRIVATE nlohmann_json::nlohmann_json)

add_executable(posesketch-bench-quality quality_bench.cpp)
target_link_libraries(posesketch-bench-quality PRIVATE posesketch_quality)
set_target_properties(posesketch-bench-quality PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# tests/bench/quality_queries_test.cpp tests this library. The test targets
# are made after bench/ is read, so the link is added once the top directory
# is done.
function(posesketch_link_quality_test)
  if(TARGET quality_queries_test)
    target_link_libraries(quality_queries_test PRIVATE posesketch_quality)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL posesketch_link_quality_test)
