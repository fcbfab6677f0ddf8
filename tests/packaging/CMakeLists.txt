# The install tree and the Debian package (deb_test.sh says what it checks);
# the fixture "tools" brings dpkg-shlibdeps, which cpack uses for Depends.
add_test(NAME packaging.deb
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_VERSION}
                 ${POSESKETCH_INSTALLED_PROGRAMS})
set_tests_properties(packaging.deb PROPERTIES FIXTURES_REQUIRED tools TIMEOUT 300)
