# libFuzzer targets (clang only; configured by -DWEDGESHIFT_FUZZ=ON, see cmake/sanitize.cmake
# and .ci/fuzz). Each <name>_fuzz.cc defines LLVMFuzzerTestOneInput for one reader; the
# libraries are built with -fsanitize=fuzzer-no-link,address,undefined, the targets link
# libFuzzer's main. Seeds: seeds/<name>/ plus the shipped data/ files (.ci/fuzz).
file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
add_custom_target(fuzz_targets)
foreach(src ${FUZZ_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE wedgeshift_io)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE WEDGESHIFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzz_targets ${name})
endforeach()
