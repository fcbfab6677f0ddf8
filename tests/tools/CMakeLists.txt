# The fixture "tools": installs what the script tests run (setup.sh says what).
add_test(NAME tools.setup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/setup.sh ${CMAKE_BINARY_DIR})
set_tests_properties(tools.setup PROPERTIES FIXTURES_SETUP tools TIMEOUT 1200)
