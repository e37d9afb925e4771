find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per layer, mirroring src/ (tests/<layer>/*.cpp).
set(NCTD_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(layer core io gen search milp)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(srcs)
    add_executable(test_${layer} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(test_${layer} PRIVATE nctd_io nctd_gen nctd_search nctd_milp GTest::gtest_main GTest::gmock)
    target_compile_definitions(test_${layer} PRIVATE NCTD_TEST_DATA="${NCTD_TEST_DATA}"
      NCTD_BINARY="$<TARGET_FILE:nctd>" NCTD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    add_dependencies(test_${layer} nctd)
    gtest_discover_tests(test_${layer} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endforeach()
