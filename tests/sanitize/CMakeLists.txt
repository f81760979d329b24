# ASan + UBSan build of the unit tests of the torch-free stages (issue 11; docs/RELIABILITY.md):
# `make test-sanitize` configures it into build-sanitize/ and runs every test_<stage> it makes.
# libtorch is not built with the sanitizers, so the stages that need it (T2S_TORCH_STAGES,
# cmake/t2s-common.cmake) and their tests are left out. Tests that run the real binary use the
# normal build's (T2S_BINARY).
cmake_minimum_required(VERSION 3.25)
project(think2sing_sanitize LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/t2s-common.cmake)
set(T2S_BINARY ${T2S_ROOT}/build/bin/think2sing CACHE FILEPATH "The normal build's think2sing, for tests that run it")
find_package(GTest REQUIRED)

set(T2S_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
add_compile_options(${T2S_SANITIZE} -Wall -Wextra -Wno-unused-parameter -Wno-restrict)
add_link_options(-fsanitize=address,undefined)

# The torch-free stages (T2S_STAGES, cmake/t2s-common.cmake).
t2s_stage_sources(sources ${T2S_STAGES})
add_library(t2s_san_lib STATIC ${sources})
target_include_directories(t2s_san_lib PUBLIC ${T2S_ROOT}/include)
target_compile_definitions(t2s_san_lib PUBLIC THINK2SING_VERSION="sanitize" THINK2SING_SOURCE_DIR="${T2S_ROOT}")
target_link_libraries(t2s_san_lib PUBLIC ${T2S_DEPENDENCIES})

set(T2S_TEST_WORK ${CMAKE_BINARY_DIR}/test-work)
file(MAKE_DIRECTORY ${T2S_TEST_WORK})
add_library(t2s_san_test_support STATIC ${T2S_ROOT}/tests/support/test-support.cpp)
target_include_directories(t2s_san_test_support PUBLIC ${T2S_ROOT}/tests/support)
target_link_libraries(t2s_san_test_support PRIVATE GTest::gtest)
target_compile_definitions(t2s_san_test_support PRIVATE T2S_TEST_WORK="${T2S_TEST_WORK}" T2S_BINARY="${T2S_BINARY}")

enable_testing()
include(GoogleTest)
foreach(stage ${T2S_STAGES})
  file(GLOB all CONFIGURE_DEPENDS ${T2S_ROOT}/tests/${stage}/*.cpp)
  list(FILTER all EXCLUDE REGEX "-(integration|slow)\\.cpp$")
  if(NOT all)
    continue()
  endif()
  add_executable(test_${stage} ${all})
  target_link_libraries(test_${stage} PRIVATE t2s_san_lib t2s_san_test_support GTest::gtest GTest::gtest_main)
  target_include_directories(test_${stage} PRIVATE ${T2S_ROOT}/src)
  target_compile_definitions(test_${stage} PRIVATE T2S_TEST_DATA="${T2S_ROOT}/tests/data" T2S_TEST_WORK="${T2S_TEST_WORK}"
    T2S_BINARY="${T2S_BINARY}" T2S_SOURCE_DIR="${T2S_ROOT}")
  gtest_discover_tests(test_${stage} WORKING_DIRECTORY ${T2S_TEST_WORK} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endforeach()
