find_package(benchmark REQUIRED)
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  target_link_libraries(${name} PRIVATE nctd_io nctd_gen nctd_engine benchmark::benchmark)
endforeach()
# The LibTorch policy's benchmarks.
target_link_libraries(bench_policy PRIVATE nctd_learn_torch)
target_link_libraries(bench_model_eval PRIVATE nctd_learn_torch fmt::fmt)
target_link_libraries(bench_rl_eval PRIVATE nctd_learn_torch fmt::fmt)
# The service's load test talks HTTP to the nctd binary.
target_link_libraries(bench_serve_load PRIVATE PkgConfig::HTTPLIB Threads::Threads)
