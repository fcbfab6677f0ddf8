# The fixture "tools": installs what the script tests run (setup.sh says what).
add_test(NAME tools.setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup.sh ${CMAKE_BINARY_DIR})
# COST: started first, so that its minutes (npm compiling better-sqlite3 on a
# fresh build tree) pass beside the other tests, not after them.
set_tests_properties(tools.setup PROPERTIES FIXTURES_SETUP tools TIMEOUT 1200 COST 10000)
