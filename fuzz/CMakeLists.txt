# libFuzzer targets (fuzz/run.sh builds them with clang into build-fuzz/).
# The top-level CMakeLists instruments every layer for coverage and
# ASan+UBSan when NCTD_FUZZ is on; only these executables link libFuzzer's main.
foreach(target fuzz_instance fuzz_solution fuzz_travel_table fuzz_request)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE nctd_io nctd_core)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
target_link_libraries(fuzz_instance PRIVATE nctd_search)  # the generators' feasibility proof
target_link_libraries(fuzz_request PRIVATE nctd_service)  # the HTTP request path, without a socket
