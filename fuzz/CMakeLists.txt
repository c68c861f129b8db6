# libFuzzer targets (CARBODY_FUZZ=ON, clang; tools/run-fuzz.sh runs them): every reader of user
# input, instrumented together with the libraries (-fsanitize=fuzzer-no-link in the top level).
function(carbody_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} carbody_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE CARBODY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

carbody_add_fuzzer(fuzz_model_yaml carbody::io)
carbody_add_fuzzer(fuzz_msh carbody::io)
carbody_add_fuzzer(fuzz_inp carbody::io)
carbody_add_fuzzer(fuzz_bdf carbody::io)
carbody_add_fuzzer(fuzz_ride carbody::ride)
carbody_add_fuzzer(fuzz_dva carbody::dva)
