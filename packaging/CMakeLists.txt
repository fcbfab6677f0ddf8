# Installation and the Debian package.
#   cmake --install build --prefix P    the extension, the programs, the SQL files
#   cd build && cpack -G DEB            the same tree as packages for /usr
#
# The build stays RelWithDebInfo (-O2 -g: the code of a Release build, with
# symbols for profilers and crash reports), and what is installed is stripped:
# posesketch.so is 16 MB with its debug information and about 1 MB without.
# That information is installed apart (component "debug"), under
# lib/debug/.build-id/NN/REST.debug, where gdb looks for it by the binary's
# build ID (with the prefix /usr, as the package installs it; elsewhere
# `set debug-file-directory P/lib/debug`). Two packages come of it:
# posesketch and posesketch-dbgsym, as Debian splits its own.

# A plugin, not a library that programs link: a folder of its own, where
# `.load P/lib/posesketch/posesketch` finds it (SQLite derives the entry
# point sqlite3_posesketch_init from the file name).
set(extension_dir lib/posesketch)
set(sql_dir share/posesketch)

set(programs posesketch-load posesketch-demo-clips)
if(TARGET posesketch-serve)
  list(APPEND programs posesketch-serve)
endif()
set(installed)
foreach(program ${programs})
  if(TARGET ${program})
    list(APPEND installed ${program})
  endif()
endforeach()
# What the packaging test checks, one --version and --help per program.
set(POSESKETCH_INSTALLED_PROGRAMS ${installed} PARENT_SCOPE)

# Installs TARGET into DESTINATION stripped, and its debug information into
# the debug component.
function(posesketch_install_stripped target destination kind)
  install(TARGETS ${target} ${kind} DESTINATION ${destination} COMPONENT runtime)
  install(CODE "execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-unneeded
                  \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${destination}/$<TARGET_FILE_NAME:${target}>\"
                  RESULT_VARIABLE rc)
                if(rc)
                  message(FATAL_ERROR \"strip ${target}: \${rc}\")
                endif()"
          COMPONENT runtime)
  install(CODE "set(POSESKETCH_BINARY \"$<TARGET_FILE:${target}>\")
                set(POSESKETCH_OBJCOPY \"${CMAKE_OBJCOPY}\")
                set(POSESKETCH_READELF \"${CMAKE_READELF}\")
                include(\"${CMAKE_CURRENT_SOURCE_DIR}/install_debug_info.cmake\")"
          COMPONENT debug)
endfunction()

posesketch_install_stripped(posesketch ${extension_dir} LIBRARY)
foreach(program ${installed})
  posesketch_install_stripped(${program} bin RUNTIME)
endforeach()

install(FILES ${CMAKE_SOURCE_DIR}/sql/schema.sql DESTINATION ${sql_dir} COMPONENT runtime)
file(GLOB stats_queries ${CMAKE_SOURCE_DIR}/sql/stats_*.sql)
install(FILES ${stats_queries} DESTINATION ${sql_dir} COMPONENT runtime)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/sql/examples DESTINATION ${sql_dir} COMPONENT runtime
        FILES_MATCHING PATTERN "*.sql")
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION share/doc/posesketch COMPONENT runtime)

# --- cpack -G DEB --------------------------------------------------------------
set(CPACK_PACKAGE_NAME posesketch)
set(CPACK_PACKAGE_VENDOR posesketch)
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "SQLite extension: find motion-capture clips by drawing a stick figure")
set(CPACK_PACKAGE_CONTACT "posesketch maintainers <posesketch@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime debug)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION database)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME posesketch)
# Depends from the binaries themselves (dpkg-shlibdeps: libc, libstdc++,
# libsqlite3 for the programs); the shell is what most users load it into.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# The extension is loaded into the host's SQLite, which the binaries' own
# dependencies cannot say: it needs sqlite3_vtab_in (3.38.0, README's SQLite
# versions). dpkg-shlibdeps's list is appended to this one.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "libsqlite3-0 (>= 3.38.0)")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS sqlite3)
set(CPACK_DEBIAN_DEBUG_PACKAGE_NAME posesketch-dbgsym)
set(CPACK_DEBIAN_DEBUG_PACKAGE_SECTION debug)
set(CPACK_DEBIAN_DEBUG_PACKAGE_DEPENDS "posesketch (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_DEBUG_DESCRIPTION "debug information of the posesketch extension and programs")
include(CPack)
