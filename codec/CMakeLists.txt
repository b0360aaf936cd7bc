# pmc_codec: the paper (no files, threads or logging). pmc_io: the strict mesh-file layer.
# Included by the root CMakeLists.txt and by the viewer's WebAssembly build
# (cli/viewer/wasm/CMakeLists.txt), so the browser decoder is these sources with these flags.

# Everything the decoder recomputes must give the same bits on every platform: no fused
# multiply-add contraction, no fast-math (see codec/src/format.hpp and the design notes).
add_library(pmc_strict_fp INTERFACE)
target_compile_options(pmc_strict_fp INTERFACE -ffp-contract=off -fno-fast-math)

file(GLOB PMC_CODEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pmc_codec STATIC ${PMC_CODEC_SOURCES})
target_include_directories(pmc_codec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(pmc_codec PRIVATE pmc_warnings pmc_strict_fp PUBLIC pmc_sanitize)
set_target_properties(pmc_codec PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB PMC_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/src/*.cpp)
add_library(pmc_io STATIC ${PMC_IO_SOURCES})
target_include_directories(pmc_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/io/include
                                  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io/src)
target_link_libraries(pmc_io PUBLIC pmc_codec pmc_sanitize PRIVATE pmc_warnings)
set_target_properties(pmc_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
