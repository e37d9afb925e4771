find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer, mirroring src/ (tests/<layer>/*.cpp), linked
# only against that layer so a layer's tests build without the layers above.
set(NCTD_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
# Shared fixtures and test-only solvers (e.g. an exhaustive solver), all of
# tests/support/*.cpp; they may use core, io (to build an Instance with its
# default travel-time provider) and search only.
file(GLOB support_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(nctd_test_support STATIC ${support_srcs})
target_include_directories(nctd_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nctd_test_support PUBLIC nctd_core nctd_io GTest::gtest GTest::gmock)
target_compile_definitions(nctd_test_support PRIVATE NCTD_BINARY="$<TARGET_FILE:nctd>")  # support/cli_run.h

set(deps_core nctd_core)
set(deps_io nctd_io)
set(deps_search nctd_search)
set(deps_gen nctd_gen)
set(deps_milp nctd_milp)
set(deps_apps nctd_io nctd_gen)
set(deps_golden nctd_io nctd_engine)
set(deps_engine nctd_engine)
set(deps_evo nctd_evo nctd_search)
set(deps_exact nctd_exact nctd_engine nctd_search)
set(deps_learn nctd_learn nctd_search)
set(deps_experiment nctd_experiment nctd_engine)
set(deps_report nctd_report nctd_engine)
set(deps_service nctd_service PkgConfig::HTTPLIB)
set(deps_learn_torch nctd_learn_torch nctd_search)
# The sanitized suite (NCTD_SANITIZE=ON): leaks inside Debian's COIN-OR are
# suppressed (tests/lsan.supp, only third-party frames; the CLI tests hand the
# variable on to the nctd binary they run). UB needs no option: that build
# does not recover from it. One variable only: gtest_discover_tests splits a
# list-valued ENVIRONMENT and keeps its first entry.
set(test_environment "")
if(NCTD_SANITIZE)
  set(test_environment "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()
foreach(layer core io search gen milp evo exact engine experiment report service learn learn_torch apps golden)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(srcs)
    add_executable(test_${layer} ${srcs})
    set_target_properties(test_${layer} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    target_link_libraries(test_${layer} PRIVATE ${deps_${layer}} nctd_test_support GTest::gtest_main)
    target_compile_definitions(test_${layer} PRIVATE NCTD_TEST_DATA="${NCTD_TEST_DATA}"
      NCTD_SOURCE_DIR="${CMAKE_SOURCE_DIR}" NCTD_BINARY="$<TARGET_FILE:nctd>")
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 ENVIRONMENT "${test_environment}")
  endif()
endforeach()
# The CLI tests run the nctd binary itself.
if(TARGET test_apps)
  add_dependencies(test_apps nctd)
endif()
