# One GoogleTest executable per library folder; tests/support holds shared helpers
# (temporary directories, mesh comparison, the synthetic families live in pmc_io).
include(GoogleTest)

file(GLOB PMC_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(pmc_test_support STATIC ${PMC_TEST_SUPPORT})
target_include_directories(pmc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(pmc_test_support PUBLIC pmc_io pmc_codec GTest::gtest pmc_sanitize
                                       PRIVATE pmc_warnings)
target_compile_definitions(pmc_test_support PUBLIC
  PMC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PMC_BINARY_DIR="${PROJECT_BINARY_DIR}")

function(pmc_add_test_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE pmc_test_support GTest::gtest_main pmc_warnings ${ARGN})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

pmc_add_test_suite(pmc_codec_tests codec)
if(TARGET pmc_codec_tests)
  # White-box tests of the codec's internals (range coder, integer rotation).
  target_include_directories(pmc_codec_tests PRIVATE ${PROJECT_SOURCE_DIR}/codec/src)
endif()
pmc_add_test_suite(pmc_io_tests io)
if(TARGET pmc_parallel)
  pmc_add_test_suite(pmc_parallel_tests parallel pmc_parallel)
endif()
if(TARGET pmc_storage)
  # Fresh catalogs on either backend (tests/catalogs), for every suite that tests with a catalog.
  add_library(pmc_test_catalogs STATIC ${CMAKE_CURRENT_SOURCE_DIR}/catalogs/test_catalogs.cpp)
  target_include_directories(pmc_test_catalogs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/catalogs)
  target_link_libraries(pmc_test_catalogs PUBLIC pmc_storage pmc_test_support GTest::gtest
                                          PRIVATE pmc_warnings)
  pmc_add_test_suite(pmc_storage_tests storage pmc_storage pmc_test_catalogs draco::draco)
endif()
if(TARGET pmc_daemon)
  pmc_add_test_suite(pmc_daemon_tests daemon pmc_daemon pmc_test_catalogs)
endif()
if(TARGET pmc_cli)
  pmc_add_test_suite(pmc_cli_tests cli pmc_cli SQLite::SQLite3)
endif()

# The viewer in headless Chromium against `pmc serve` (tests/viewer; skipped, saying why, where
# Chromium, node, playwright-core or the WebAssembly decoder is missing). Its screenshot of the
# viewer is kept as BUILD/viewer-screenshot.png.
if(TARGET pmc)
  add_test(NAME viewer.browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/run-browser-test.sh $<TARGET_FILE:pmc>
                   ${PROJECT_BINARY_DIR}/viewer ${PROJECT_BINARY_DIR}/viewer-screenshot.png)
  set_tests_properties(viewer.browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
