# pmc and pmc-get: thin commands over the libraries.
# serve/ is `pmc serve`'s HTTP layer (Boost.Beast); viewer/ the browser viewer and its
# WebAssembly decoder (built by viewer/CMakeLists.txt).
file(GLOB PMC_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/serve/*.cpp)
list(FILTER PMC_CLI_SOURCES EXCLUDE REGEX ".*/(pmc_main|pmc_get_main)\\.cpp$")
if(PMC_CLI_SOURCES)
add_library(pmc_cli STATIC ${PMC_CLI_SOURCES})
# Asio's scheduler, inlined into the server, trips GCC 12's -Wnull-dereference (a false alarm in
# Boost's own code, not ours).
set_source_files_properties(serve/http_server.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
target_include_directories(pmc_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pmc_cli PUBLIC pmc_storage pmc_io pmc_codec pmc_parallel CLI11::CLI11 pmc_sanitize
                              spdlog::spdlog Boost::headers Threads::Threads
                              PRIVATE pmc_warnings draco::draco OpenMeshCore OpenMeshTools)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pmc_main.cpp)
  add_executable(pmc pmc_main.cpp)
  target_link_libraries(pmc PRIVATE pmc_cli pmc_warnings)
  install(TARGETS pmc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pmc_get_main.cpp)
  add_executable(pmc-get pmc_get_main.cpp)
  target_link_libraries(pmc-get PRIVATE pmc_cli pmc_warnings)
  install(TARGETS pmc-get RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

add_subdirectory(viewer)
