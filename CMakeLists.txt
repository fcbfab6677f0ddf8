cmake_minimum_required(VERSION 3.16)
project(posesketch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(POSESKETCH_TESTS "Build the tests" ON)
option(POSESKETCH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(POSESKETCH_NO_FILE_ACCESS "Build the extension without file access (servers)" OFF)
option(POSESKETCH_BENCH "Build the benchmark programs (bench/)" ON)
option(POSESKETCH_FUZZ "Build the libFuzzer targets (clang only; tests/fuzz/)" OFF)

if(POSESKETCH_SANITIZE)
  # Undefined behaviour stops the program, so that a test that meets it fails.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(POSESKETCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "POSESKETCH_FUZZ needs clang (libFuzzer); configure with CC=clang CXX=clang++")
  endif()
  # Everything carries the fuzzer's coverage instrumentation and the
  # sanitizers, so that the fuzzers see and check the code they call.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  set(POSESKETCH_TESTS OFF)
  set(POSESKETCH_BENCH OFF)
endif()
if(POSESKETCH_NO_FILE_ACCESS)
  # A server's build: the extension only. The loader, the tests and the
  # benchmarks read files, which is what this build leaves out.
  set(POSESKETCH_TESTS OFF)
  set(POSESKETCH_BENCH OFF)
endif()
add_compile_options(-Wall -Wextra)

find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)

# --- core: pure C++ (BVH, kinematics, features, keys, search); no SQLite ----
# One folder per stage (core/bvh, core/features, core/index, core/query, ...);
# core/ is the include root, so that every include names its stage:
# #include "index/segment_index.h".
file(GLOB POSESKETCH_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/*/*.cpp)
add_library(posesketch_core STATIC ${POSESKETCH_CORE_SOURCES})
target_include_directories(posesketch_core PUBLIC ${CMAKE_SOURCE_DIR}/core)
# Hidden in posesketch.so too: calls inside it need no PLT, and it exports only its entry point.
set_target_properties(posesketch_core PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# GCC's -O2 vectorizes only loops that need no epilogue; the shape ranking's
# bound over many runs (DrawingBounds::add_arc_distances) is one that pays.
target_compile_options(posesketch_core PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=cheap>)
target_link_libraries(posesketch_core PUBLIC glm::glm Threads::Threads PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(posesketch_core PUBLIC GLM_FORCE_XYZW_ONLY)
if(POSESKETCH_NO_FILE_ACCESS)
  target_compile_definitions(posesketch_core PUBLIC POSESKETCH_NO_FILE_ACCESS)
endif()
# The version, from project() above: version() and every --version read it.
configure_file(${CMAKE_SOURCE_DIR}/core/base/project_version.h.in
               ${CMAKE_BINARY_DIR}/generated/project_version.h @ONLY)
target_include_directories(posesketch_core PRIVATE ${CMAKE_BINARY_DIR}/generated)

# --- the schema, embedded from sql/schema.sql (the one source of truth) ------
file(READ ${CMAKE_SOURCE_DIR}/sql/schema.sql POSESKETCH_SCHEMA_SQL)
configure_file(${CMAKE_SOURCE_DIR}/extension/schema_sql.h.in
               ${CMAKE_BINARY_DIR}/generated/schema_sql.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sql/schema.sql)

# --- SQLite glue, compiled twice from the same sources ----------------------
# posesketch.so calls SQLite through the loadable-extension API table and is
# never linked against libsqlite3; the loader links libsqlite3 and compiles the
# same glue with SQLITE_CORE, so both ingest through one code path.
file(GLOB POSESKETCH_GLUE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/extension/*.cpp)

add_library(posesketch MODULE ${POSESKETCH_GLUE_SOURCES})
set_target_properties(posesketch PROPERTIES PREFIX "" OUTPUT_NAME posesketch
                      CXX_VISIBILITY_PRESET hidden)
target_include_directories(posesketch PRIVATE ${CMAKE_SOURCE_DIR}/extension ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(posesketch PRIVATE posesketch_core nlohmann_json::nlohmann_json Threads::Threads)
target_link_options(posesketch PRIVATE -Wl,--no-undefined)

find_package(SQLite3 REQUIRED)
add_library(posesketch_sqlite STATIC ${POSESKETCH_GLUE_SOURCES})
target_compile_definitions(posesketch_sqlite PUBLIC SQLITE_CORE)
target_include_directories(posesketch_sqlite PUBLIC ${CMAKE_SOURCE_DIR}/extension ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(posesketch_sqlite PUBLIC posesketch_core SQLite::SQLite3 Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json)

# --- programs ----------------------------------------------------------------
file(GLOB POSESKETCH_LOADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/loader/*.cpp)
if(POSESKETCH_LOADER_SOURCES AND NOT POSESKETCH_NO_FILE_ACCESS)
  add_executable(posesketch-load ${POSESKETCH_LOADER_SOURCES})
  target_link_libraries(posesketch-load PRIVATE posesketch_sqlite)
endif()

file(GLOB POSESKETCH_DEMO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/demo/*.cpp)
if(POSESKETCH_DEMO_SOURCES)
  add_executable(posesketch-demo-clips ${POSESKETCH_DEMO_SOURCES})
  target_link_libraries(posesketch-demo-clips PRIVATE posesketch_core)
endif()

# --- posesketch-serve: the sketch page and its JSON API (server/) -------------
# cpp-httplib from Debian (libcpp-httplib-dev): its pkg-config file carries the
# definitions its compiled library was built with, which the header must see.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# The page's files, embedded as the schema is: one entry per file of server/page/.
file(GLOB POSESKETCH_PAGE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/page/*)
list(SORT POSESKETCH_PAGE_FILES)
set(POSESKETCH_PAGE_ENTRIES "")
foreach(page_file ${POSESKETCH_PAGE_FILES})
  get_filename_component(page_name ${page_file} NAME)
  get_filename_component(page_ext ${page_file} LAST_EXT)
  if(page_ext STREQUAL ".html")
    set(page_type "text/html; charset=utf-8")
  elseif(page_ext STREQUAL ".css")
    set(page_type "text/css; charset=utf-8")
  elseif(page_ext STREQUAL ".js")
    set(page_type "text/javascript; charset=utf-8")
  elseif(page_ext STREQUAL ".svg")
    set(page_type "image/svg+xml")
  else()
    message(FATAL_ERROR "server/page/${page_name}: no content type for ${page_ext} files")
  endif()
  file(READ ${page_file} page_content)
  string(FIND "${page_content}" ")ps_page\"" page_clash)
  if(NOT page_clash EQUAL -1)
    message(FATAL_ERROR "server/page/${page_name} holds the text )ps_page\", which ends the embedded string")
  endif()
  string(APPEND POSESKETCH_PAGE_ENTRIES
         "    {\"/${page_name}\", \"${page_type}\", R\"ps_page(${page_content})ps_page\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${page_file})
endforeach()
configure_file(${CMAKE_SOURCE_DIR}/server/page_assets.cpp.in
               ${CMAKE_BINARY_DIR}/generated/page_assets.cpp @ONLY)
file(GLOB POSESKETCH_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/server/*.cpp)
add_executable(posesketch-serve ${POSESKETCH_SERVER_SOURCES} ${CMAKE_BINARY_DIR}/generated/page_assets.cpp)
target_include_directories(posesketch-serve PRIVATE ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(posesketch-serve PRIVATE posesketch_sqlite nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB)

if(POSESKETCH_FUZZ)
  include(${CMAKE_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
endif()

if(POSESKETCH_BENCH)
  add_subdirectory(bench)
endif()

# --- install and package (packaging/), after every program it installs --------
add_subdirectory(packaging)

# --- tests: one executable per test file, mirroring the module it tests ------
if(POSESKETCH_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  get_filename_component(POSESKETCH_SHARED_DIR ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)
  set(POSESKETCH_TEST_DEFS
      POSESKETCH_SHARED_DIR="${POSESKETCH_SHARED_DIR}"
      POSESKETCH_BUILD_DIR="${CMAKE_BINARY_DIR}"
      POSESKETCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # tests/<group>/<module>_test.cpp, and the core's by stage as core/ is:
  # tests/core/<stage>/<module>_test.cpp. A test is named <group>.<Suite>.<Case>.
  file(GLOB POSESKETCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*/*_test.cpp
       ${CMAKE_SOURCE_DIR}/tests/core/*/*_test.cpp)
  if(NOT POSESKETCH_BENCH)
    # tests/bench tests the benchmarks' own code, which is built only with them.
    list(FILTER POSESKETCH_TEST_SOURCES EXCLUDE REGEX "/tests/bench/")
  endif()
  # Tests read the SVG pictures with a real XML parser.
  find_package(tinyxml2 REQUIRED)
  file(GLOB POSESKETCH_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/support/*.cpp)
  add_library(posesketch_test_support STATIC ${POSESKETCH_TEST_SUPPORT} ${CMAKE_SOURCE_DIR}/tests/support/test_data.h)
  set_target_properties(posesketch_test_support PROPERTIES LINKER_LANGUAGE CXX)
  target_include_directories(posesketch_test_support PUBLIC ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(posesketch_test_support PUBLIC ${POSESKETCH_TEST_DEFS})
  target_link_libraries(posesketch_test_support PUBLIC posesketch_sqlite GTest::gtest tinyxml2::tinyxml2)
  foreach(test_source ${POSESKETCH_TEST_SOURCES})
    get_filename_component(test_name ${test_source} NAME_WE)
    file(RELATIVE_PATH test_path ${CMAKE_SOURCE_DIR}/tests ${test_source})
    string(REGEX REPLACE "/.*" "" test_group ${test_path})
    add_executable(${test_name} ${test_source})
    target_link_libraries(${test_name} PRIVATE posesketch_test_support GTest::gtest_main)
    gtest_discover_tests(${test_name} TEST_PREFIX "${test_group}." DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "POSESKETCH_EXTENSION=$<TARGET_FILE:posesketch>")
  endforeach()
  # The loader's VFS and new-database file are tested on their own, each
  # compiled into its test.
  if(TARGET write_behind_vfs_test)
    target_sources(write_behind_vfs_test PRIVATE ${CMAKE_SOURCE_DIR}/loader/write_behind_vfs.cpp)
    target_include_directories(write_behind_vfs_test PRIVATE ${CMAKE_SOURCE_DIR}/loader)
  endif()
  if(TARGET new_database_file_test)
    target_sources(new_database_file_test PRIVATE ${CMAKE_SOURCE_DIR}/loader/new_database_file.cpp)
    target_include_directories(new_database_file_test PRIVATE ${CMAKE_SOURCE_DIR}/loader)
  endif()
  # Tests that run a built program build it with them (every test already
  # builds posesketch.so, named in its ENVIRONMENT above).
  if(TARGET posesketch-demo-clips)
    add_dependencies(demo_clips_test posesketch-demo-clips)
    add_dependencies(picture_screenshot_test posesketch-demo-clips)
    add_dependencies(readme_pictures_test posesketch-demo-clips)
    add_dependencies(sketch_sequence_test posesketch-demo-clips)
  endif()
  # The server's test talks to it with cpp-httplib's client.
  target_link_libraries(posesketch_serve_test PRIVATE PkgConfig::CPP_HTTPLIB)
  add_dependencies(posesketch_serve_test posesketch-serve posesketch-load posesketch-demo-clips)
  # The sketch page in headless chromium (tests/browser/): a script, not a
  # GoogleTest program; 77 is its "skipped" (no node, chromium or npm).
  add_test(NAME browser.sketch_page
           COMMAND ${CMAKE_SOURCE_DIR}/tests/browser/run_sketch_page_test.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(browser.sketch_page PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  if(TARGET posesketch-load)
    add_dependencies(posesketch_load_test posesketch-load)
    add_dependencies(corpus_import_test posesketch-load)
    add_dependencies(corpus_export_test posesketch-load)
    add_dependencies(pose_sketch_corpus_test posesketch-load)
    add_dependencies(picture_screenshot_test posesketch-load)
    add_dependencies(readme_pictures_test posesketch-load)
    add_dependencies(sketch_sequence_test posesketch-load)
  endif()
  # The fuzz targets' inputs kept in tests/fuzz/inputs, replayed through the
  # targets themselves in every build.
  file(GLOB POSESKETCH_FUZZ_TARGET_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/fuzz/*_fuzz.cpp)
  target_sources(fuzz_regressions_test PRIVATE ${POSESKETCH_FUZZ_TARGET_SOURCES}
                 ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_support.cpp)
  # Script tests, each folder registering its own: the SQLite clients, the
  # install tree and the Debian package, Litestream replication; tests/tools
  # installs what they run (the fixture "tools"). Not in a sanitizer build:
  # they test the clients and the package, which the C++ tests do not, and
  # the clients are not built to host a sanitized module.
  if(NOT POSESKETCH_SANITIZE)
    foreach(script_tests tools clients packaging replication)
      add_subdirectory(tests/${script_tests})
    endforeach()
  endif()
endif()
