# One test per SQLite client a user loads posesketch.so into
# (run_client_test.sh says what each does).
foreach(client sqlite3_shell python_sqlite3 apsw sqlite_utils better_sqlite3 libsql)
  add_test(NAME clients.${client}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_client_test.sh ${client} ${CMAKE_BINARY_DIR})
  set_tests_properties(clients.${client} PROPERTIES FIXTURES_REQUIRED tools TIMEOUT 120)
endforeach()
