# The libFuzzer targets (configure with clang and -DPMC_FUZZ=ON; deploy/run-fuzzers.sh does):
#   pmc_fuzz_decode, pmc_fuzz_inspect   hostile streams, CRCs rewritten (fuzz_support.cpp)
#   pmc_fuzz_mesh_readers               OFF, OBJ, PLY readers and the writers' round trip
#   pmc_fuzz_roundtrip                  encode -> decode must restore the mesh exactly
#   pmc_fuzz_seeds                      writes the generated seed corpora
# The codec and the mesh files are built with coverage instrumentation (fuzzer-no-link), ASan
# and UBSan through pmc_sanitize (see the top-level CMakeLists.txt).
add_library(pmc_fuzz_support STATIC fuzz_support.cpp)
# White-box: the checksum rewriting needs the stream format's reader and writer, and the mesh
# readers' target the head checks.
target_include_directories(pmc_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                           PRIVATE ${PROJECT_SOURCE_DIR}/codec/src)
target_link_libraries(pmc_fuzz_support PUBLIC pmc_codec pmc_io pmc_sanitize PRIVATE pmc_warnings)

foreach(target decode inspect mesh_readers roundtrip)
  add_executable(pmc_fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(pmc_fuzz_${target} PRIVATE pmc_fuzz_support pmc_warnings)
  target_link_options(pmc_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_include_directories(pmc_fuzz_mesh_readers PRIVATE ${PROJECT_SOURCE_DIR}/codec/io/src)

add_executable(pmc_fuzz_seeds make_seeds.cpp)
target_link_libraries(pmc_fuzz_seeds PRIVATE pmc_io pmc_codec pmc_sanitize pmc_warnings)
