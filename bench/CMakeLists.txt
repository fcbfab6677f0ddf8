# Benchmarks: programs only, never run by ctest (speed has no place in tests).
add_executable(posesketch-bench-ingest-stages ingest_stages.cpp)
target_link_libraries(posesketch-bench-ingest-stages PRIVATE posesketch_core)
# Beside the other programs (build/posesketch-load, ...), where the scripts look.
set_target_properties(posesketch-bench-ingest-stages PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(posesketch-bench-fragmentation fragmentation.cpp)
target_link_libraries(posesketch-bench-fragmentation PRIVATE posesketch_core)
set_target_properties(posesketch-bench-fragmentation PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(quality)
add_subdirectory(search)
add_subdirectory(pictures)

add_executable(posesketch-bench-deep-chain deep_chain.cpp)
target_link_libraries(posesketch-bench-deep-chain PRIVATE posesketch_core)
set_target_properties(posesketch-bench-deep-chain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The write path statement by statement: links the loader's SQLite glue.
add_executable(posesketch-bench-ingest-writes ingest_writes.cpp)
target_link_libraries(posesketch-bench-ingest-writes PRIVATE posesketch_sqlite)
set_target_properties(posesketch-bench-ingest-writes PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
