# The viewer's decoder as WebAssembly: pmc_codec from codec/CMakeLists.txt (the same sources and
# floating-point flags as the native build) plus decoder_api.cpp, compiled by emscripten. Run by
# cli/viewer/CMakeLists.txt through emcmake as an external project in its own build folder,
# always Release and without sanitizers. Writes pmc_decoder.js and pmc_decoder.wasm into
# PMC_VIEWER_OUTPUT.
cmake_minimum_required(VERSION 3.25)
project(pmc_viewer_wasm LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT PMC_SOURCE_DIR OR NOT PMC_VIEWER_OUTPUT)
  message(FATAL_ERROR "set PMC_SOURCE_DIR (the repository) and PMC_VIEWER_OUTPUT")
endif()

# The native build's flag targets that pmc_codec links: no sanitizers in the browser, and the
# warnings are the native build's business.
add_library(pmc_warnings INTERFACE)
add_library(pmc_sanitize INTERFACE)
add_subdirectory(${PMC_SOURCE_DIR}/codec codec EXCLUDE_FROM_ALL)

set(exports _pmc_buffer _pmc_decode _pmc_triangulate _pmc_error _pmc_lod _pmc_lod_count _pmc_vertex_count
            _pmc_face_count _pmc_positions _pmc_triangle_count _pmc_triangles)
list(JOIN exports "," exports)
add_executable(pmc_decoder decoder_api.cpp)
target_link_libraries(pmc_decoder PRIVATE pmc_codec)
target_compile_options(pmc_decoder PRIVATE -ffp-contract=off -fno-fast-math)
target_link_options(pmc_decoder PRIVATE
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createPmcDecoder -sENVIRONMENT=web,worker,node
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2GB -sFILESYSTEM=0
  -sEXPORTED_FUNCTIONS=${exports} -sEXPORTED_RUNTIME_METHODS=UTF8ToString)
set_target_properties(pmc_decoder PROPERTIES SUFFIX ".js"
                      RUNTIME_OUTPUT_DIRECTORY ${PMC_VIEWER_OUTPUT})
