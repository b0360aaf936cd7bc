# pmc_storage: the catalog (SQLite or PostgreSQL), the stream store and the archiving step.
file(GLOB PMC_STORAGE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(PMC_STORAGE_SOURCES)
add_library(pmc_storage STATIC ${PMC_STORAGE_SOURCES})
target_include_directories(pmc_storage PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pmc_storage
  PUBLIC pmc_codec pmc_io pmc_sanitize
  PRIVATE pmc_warnings SQLite::SQLite3 PostgreSQL::PostgreSQL draco::draco PkgConfig::XXHASH)
endif()
