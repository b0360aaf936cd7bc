# pmc_parallel: the codec's Concurrency (codec/include/pmc/codec/concurrency.hpp) on oneTBB, for
# the commands and the daemon. Apart from pmc_codec, which starts no threads and also builds
# for the browser.
add_library(pmc_parallel STATIC src/tbb_concurrency.cpp)
target_include_directories(pmc_parallel PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pmc_parallel PUBLIC pmc_codec pmc_sanitize PRIVATE pmc_warnings TBB::tbb)
