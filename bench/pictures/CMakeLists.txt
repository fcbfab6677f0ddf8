# The export and pictures benchmark (docs/pictures-bench.md): run it with bench/pictures.sh.
add_executable(posesketch-bench-pictures pictures_bench.cpp ../search/latency_stats.cpp)
target_include_directories(posesketch-bench-pictures PRIVATE ${CMAKE_SOURCE_DIR}/bench/search)
target_link_libraries(posesketch-bench-pictures PRIVATE posesketch_sqlite)
set_target_properties(posesketch-bench-pictures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
