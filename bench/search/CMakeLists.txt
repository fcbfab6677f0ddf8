# The search benchmark (docs/search-bench.md): run it with bench/search.sh.
add_executable(posesketch-bench-search
    search_bench.cpp
    bench_sketches.cpp
    brute_force_query.cpp
    latency_stats.cpp)
# posesketch_quality: the frontal projection of a frame, as the quality bench draws it.
target_link_libraries(posesketch-bench-search PRIVATE posesketch_sqlite posesketch_quality)
set_target_properties(posesketch-bench-search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
