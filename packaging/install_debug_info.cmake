# Run by `cmake --install` (component "debug") once per binary: copies the
# debug information of POSESKETCH_BINARY, the build tree's unstripped file,
# to lib/debug/.build-id/NN/REST.debug under the install prefix, NNREST being
# the binary's build ID, which the stripped installed copy keeps.
execute_process(COMMAND "${POSESKETCH_READELF}" --notes "${POSESKETCH_BINARY}"
                OUTPUT_VARIABLE notes RESULT_VARIABLE rc)
if(rc OR NOT notes MATCHES "Build ID: ([0-9a-f][0-9a-f])([0-9a-f]+)")
  message(FATAL_ERROR "${POSESKETCH_BINARY}: no build ID (link with --build-id)")
endif()
set(debug_file "$ENV{DESTDIR}${CMAKE_INSTALL_PREFIX}/lib/debug/.build-id/${CMAKE_MATCH_1}/${CMAKE_MATCH_2}.debug")
get_filename_component(debug_dir "${debug_file}" DIRECTORY)
file(MAKE_DIRECTORY "${debug_dir}")
message(STATUS "Installing: ${debug_file}")
execute_process(COMMAND "${POSESKETCH_OBJCOPY}" --only-keep-debug --compress-debug-sections
                        "${POSESKETCH_BINARY}" "${debug_file}"
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "objcopy --only-keep-debug ${POSESKETCH_BINARY}: ${rc}")
endif()
# Data, not a program (objcopy keeps the binary's mode).
execute_process(COMMAND chmod 644 "${debug_file}")
list(APPEND CMAKE_INSTALL_MANIFEST_FILES "${debug_file}")
