# libFuzzer targets for every parser of user input (issue 11; docs/RELIABILITY.md). A project of its
# own, built with clang and -fsanitize=fuzzer,address,undefined from only the torch-free stages the
# parsers need; `make fuzz` configures it into build-fuzz/ and runs each target FUZZ_SECONDS:
#   cmake -S tests/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang
#   cmake --build build-fuzz && build-fuzz/lrc-fuzz -max_total_time=30 tests/fuzz/corpus/lrc
# (Not part of the top-level build: tests/CMakeLists.txt skips this folder.)
cmake_minimum_required(VERSION 3.25)
project(think2sing_fuzz LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/../../cmake/t2s-common.cmake)

set(T2S_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)

# The torch-free stages the parsers reach, plus the torch-free checkpoint container.
set(T2S_FUZZ_STAGES core io lyrics subtitles motion audio head annotate dataset retrieval reasoning export)
t2s_stage_sources(sources ${T2S_FUZZ_STAGES})
list(APPEND sources ${T2S_ROOT}/src/model/checkpoint-file.cpp ${T2S_ROOT}/src/model/model-config.cpp)
add_library(t2s_fuzz_lib STATIC ${sources})
target_include_directories(t2s_fuzz_lib PUBLIC ${T2S_ROOT}/include)
target_compile_definitions(t2s_fuzz_lib PUBLIC THINK2SING_VERSION="fuzz" THINK2SING_SOURCE_DIR="${T2S_ROOT}")
target_compile_options(t2s_fuzz_lib PUBLIC ${T2S_SANITIZE} -fsanitize=fuzzer-no-link)
target_link_libraries(t2s_fuzz_lib PUBLIC ${T2S_DEPENDENCIES})

# tests/fuzz/<name>-fuzz.cpp -> <name>-fuzz, seeds in tests/fuzz/corpus/<name>/
file(GLOB targets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*-fuzz.cpp)
foreach(src ${targets})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE t2s_fuzz_lib)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE ${T2S_SANITIZE} -fsanitize=fuzzer)
endforeach()
