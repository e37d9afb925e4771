cmake_minimum_required(VERSION 3.20)
project(nctd LANGUAGES CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NCTD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NCTD_WERROR "Treat warnings as errors" OFF)
option(NCTD_BUILD_TESTS "Build the test suite" ON)
option(NCTD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(NCTD_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; fuzz/run.sh sets this)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# GCC 12 reports a false -Wrestrict inside std::string concatenation (GCC PR 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(NCTD_WERROR)
  add_compile_options(-Werror)
endif()
if(NCTD_SANITIZE)
  # No recovery: the first UB report aborts, so a sanitized test fails on it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(NCTD_FUZZ)
  # Every layer instrumented for libFuzzer's coverage and for ASan+UBSan; any
  # undefined behaviour aborts, so the fuzzer records it as a crash.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# The binary lands directly in build/ so the README can say ./build/nctd.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
find_package(Threads REQUIRED)

# Where the bundled data (town centroids) lives; NCTD_DATA_DIR in the
# environment overrides it at run time.
add_compile_definitions(NCTD_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
# One version string for `nctd --version` and the label sets' headers.
add_compile_definitions(NCTD_VERSION="${PROJECT_VERSION}")

# One static library per layer (ARCHITECTURE.md); sources are globbed so a new
# file in a layer needs no CMake edit.
function(nctd_layer name)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  list(FILTER srcs EXCLUDE REGEX "/src/${name}/torch/")  # a layer's LibTorch part is a library of its own
  if(srcs)
    add_library(nctd_${name} STATIC ${srcs})
    target_include_directories(nctd_${name} PUBLIC ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(nctd_${name} PUBLIC ${ARGN})
  else()  # a layer not written yet
    add_library(nctd_${name} INTERFACE)
    target_include_directories(nctd_${name} INTERFACE ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(nctd_${name} INTERFACE ${ARGN})
  endif()
endfunction()

nctd_layer(core)
# Geodesic travel times are an io provider (io/travel_providers.h); core only
# stores finished matrices, so only io sees GeographicLib.
nctd_layer(io nctd_core nlohmann_json::nlohmann_json ${GeographicLib_LIBRARIES} Threads::Threads)
target_include_directories(nctd_io PRIVATE ${GeographicLib_INCLUDE_DIRS})
nctd_layer(search nctd_core Threads::Threads)
nctd_layer(gen nctd_core nctd_io nctd_search)
nctd_layer(milp nctd_core nctd_io nctd_search PkgConfig::CBC)
nctd_layer(evo nctd_core)
# What a dispatcher prints and other tools read (issue 14): the HTML report, GeoJSON and the CSV schedule.
nctd_layer(report nctd_core nctd_io fmt::fmt nlohmann_json::nlohmann_json)
nctd_layer(exact nctd_core nctd_search nctd_milp)
nctd_layer(engine nctd_core nctd_search nctd_milp nctd_evo nctd_exact nctd_io fmt::fmt)
# `nctd serve` (issue 15): Debian's cpp-httplib (a shared library there, with its pkg-config file).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
nctd_layer(service nctd_core nctd_io nctd_engine nctd_report PkgConfig::HTTPLIB Threads::Threads)
# Experiment campaigns (issue 13): SQLite stores, and the commit each row was made by (generated at build time).
find_package(SQLite3 REQUIRED)
add_custom_target(nctd_commit_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/nctd_commit.h
          -P ${CMAKE_SOURCE_DIR}/cmake/commit.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/nctd_commit.h)
nctd_layer(experiment nctd_core nctd_io nctd_gen nctd_engine SQLite::SQLite3 Threads::Threads)
target_include_directories(nctd_experiment PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(nctd_experiment nctd_commit_header)
# The learned dispatcher (issue 9): nctd_learn is its torch-free part
# (features, decoding state and masks, label sets and the labelling runner);
# the policy, training and inference need LibTorch (Debian libtorch-dev, CPU)
# and are nctd_learn_torch, from src/learn/torch/ only, whose headers compile
# slowly.
nctd_layer(learn nctd_core nctd_io nctd_search nctd_gen nctd_engine Threads::Threads ${CMAKE_DL_LIBS})
find_package(Torch REQUIRED)
find_package(ZLIB REQUIRED)  # the model files' CRC-32 of their weights (learn/torch/checkpoint.h)
file(GLOB learn_torch_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/learn/torch/*.cpp)
list(FILTER learn_torch_srcs EXCLUDE REGEX "/plugin\\.cpp$")
# Compiled once, position-independent, for both of its uses: the static
# library that tests and benchmarks link, and the plugin the nctd binary loads
# on demand (learn/torch_plugin.h: linking LibTorch into nctd would cost every
# command ~0.8 s of start-up).
add_library(nctd_learn_torch_objects OBJECT ${learn_torch_srcs})
set_target_properties(nctd_learn_torch_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(nctd_learn_torch_objects PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(nctd_learn_torch_objects PUBLIC ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json fmt::fmt
                      ZLIB::ZLIB)
add_library(nctd_learn_torch STATIC $<TARGET_OBJECTS:nctd_learn_torch_objects>)
target_include_directories(nctd_learn_torch PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(nctd_learn_torch PUBLIC nctd_learn ${TORCH_LIBRARIES} fmt::fmt)
# The plugin holds only the LibTorch part; nctd's own functions (evaluator,
# masks, repair, search) come from the executable, which exports them.
add_library(nctd_torch MODULE $<TARGET_OBJECTS:nctd_learn_torch_objects> ${CMAKE_SOURCE_DIR}/src/learn/torch/plugin.cpp)
target_include_directories(nctd_torch PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(nctd_torch PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB)
set_target_properties(nctd_torch PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} PREFIX "lib")

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/apps/*.cpp)
add_executable(nctd ${app_srcs})
# Every object of nctd's layers is linked in and exported, so the plugin finds
# whatever it calls.
set_target_properties(nctd PROPERTIES ENABLE_EXPORTS ON)
target_link_libraries(nctd PRIVATE
  -Wl,--whole-archive nctd_core nctd_io nctd_search nctd_gen nctd_milp nctd_evo nctd_exact nctd_engine nctd_learn
  nctd_experiment nctd_report nctd_service -Wl,--no-whole-archive
  CLI11::CLI11 fmt::fmt ${CMAKE_DL_LIBS})
add_dependencies(nctd nctd_torch)

if(NCTD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NCTD_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(NCTD_FUZZ)
  add_subdirectory(fuzz)
endif()
