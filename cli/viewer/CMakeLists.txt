# The browser viewer, gathered in BUILD/viewer (what `pmc serve` serves by default, installed
# to share/pmc/viewer): the page's own files from web/, and the decoder compiled to WebAssembly
# from the codec's sources by Debian's emscripten (wasm/), in its own build folder
# (BUILD/viewer-wasm), Release, whatever this build's type and sanitizers.
#   PMC_VIEWER_WASM=AUTO  build the decoder when emcmake is found (deploy/install-deps.sh
#                         installs emscripten), ON requires it, OFF never builds it.
set(PMC_VIEWER_WASM AUTO CACHE STRING "Build the viewer's WebAssembly decoder (AUTO, ON, OFF)")
set(PMC_VIEWER_OUTPUT ${PROJECT_BINARY_DIR}/viewer)

file(GLOB PMC_VIEWER_WEB CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(copied)
foreach(source ${PMC_VIEWER_WEB})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${PMC_VIEWER_OUTPUT}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${PMC_VIEWER_OUTPUT}/${name}
                     DEPENDS ${source} VERBATIM)
  list(APPEND copied ${PMC_VIEWER_OUTPUT}/${name})
endforeach()
add_custom_target(pmc_viewer_files ALL DEPENDS ${copied})

find_program(PMC_EMCMAKE emcmake)
if(PMC_VIEWER_WASM STREQUAL "ON" AND NOT PMC_EMCMAKE)
  message(FATAL_ERROR "PMC_VIEWER_WASM=ON but emcmake was not found (apt-get install emscripten)")
endif()
if(PMC_EMCMAKE AND NOT PMC_VIEWER_WASM STREQUAL "OFF")
  include(ExternalProject)
  # Debian's emscripten runs its JavaScript tools with node and finds their modules (acorn) in
  # /usr/share/nodejs, which a node not built by Debian does not search by itself.
  set(pmc_emenv ${CMAKE_COMMAND} -E env NODE_PATH=/usr/share/nodejs)
  ExternalProject_Add(pmc_viewer_wasm
    SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/wasm
    BINARY_DIR ${PROJECT_BINARY_DIR}/viewer-wasm
    CONFIGURE_COMMAND ${pmc_emenv} ${PMC_EMCMAKE} ${CMAKE_COMMAND} -S <SOURCE_DIR> -B <BINARY_DIR>
                      -G ${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=Release
                      -DPMC_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DPMC_VIEWER_OUTPUT=${PMC_VIEWER_OUTPUT}
    BUILD_COMMAND ${pmc_emenv} ${CMAKE_COMMAND} --build <BINARY_DIR>
    INSTALL_COMMAND ""
    BUILD_ALWAYS ON
    USES_TERMINAL_BUILD ON)
  message(STATUS "viewer: the WebAssembly decoder is built with ${PMC_EMCMAKE}")
else()
  message(STATUS "viewer: no emscripten; the page will say that its decoder is missing")
endif()

install(DIRECTORY ${PMC_VIEWER_OUTPUT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pmc/viewer)
