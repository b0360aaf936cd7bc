# pmc_daemon: watching, settling, scheduling; pmcd: the executable.
# Built only once pmc_storage exists (the storage layer is what the daemon drives).
file(GLOB PMC_DAEMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(PMC_DAEMON_SOURCES AND TARGET pmc_storage)
  add_library(pmc_daemon STATIC ${PMC_DAEMON_SOURCES})
  target_include_directories(pmc_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(pmc_daemon PUBLIC pmc_storage pmc_parallel pmc_sanitize TBB::tbb spdlog::spdlog
                                   Threads::Threads PRIVATE pmc_warnings)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
    add_executable(pmcd main.cpp)
    target_link_libraries(pmcd PRIVATE pmc_daemon pmc_warnings CLI11::CLI11)
    install(TARGETS pmcd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
