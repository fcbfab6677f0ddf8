# Litestream replication of a library database (litestream_test.sh says
# what it checks); the fixture "tools" installs Litestream.
add_test(NAME replication.litestream
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/litestream_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(replication.litestream PROPERTIES FIXTURES_REQUIRED tools TIMEOUT 180)
