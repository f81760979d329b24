cmake_minimum_required(VERSION 3.25)
project(think2sing VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(THINK2SING_TESTS "Build the tests" ON)
option(THINK2SING_BENCH "Build the benchmarks" ON)
# Unity batches for the libtorch and CLI11 files (below): a fresh build takes less time, an edit to
# one of those files recompiles its batch. OFF for day-to-day development if that matters more.
option(T2S_UNITY_BUILD "Compile the libtorch and CLI11 files in unity batches" ON)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-restrict)

# ---- dependencies (all from Debian packages, see scripts/setup.sh) and the stages ----
include(cmake/t2s-common.cmake)
find_package(CLI11 CONFIG REQUIRED)
find_package(Torch REQUIRED)

# ---- the library: one folder per pipeline stage under src/ (T2S_STAGES, T2S_TORCH_STAGES) ----
# Development aid: leave stages out of a build (e.g. one being rewritten): -DT2S_EXCLUDE_STAGES=audio
set(T2S_EXCLUDE_STAGES "" CACHE STRING "Stages (src/ and tests/ folders) to leave out of this build")
list(REMOVE_ITEM T2S_STAGES ${T2S_EXCLUDE_STAGES})
t2s_stage_sources(T2S_SOURCES ${T2S_STAGES})

add_library(think2sing_lib STATIC ${T2S_SOURCES})
# tinygltf's implementation (8,000 lines) only checks an avatar once: unoptimised it compiles in
# 7 s instead of 13 s, and `make demo` builds it from a fresh clone.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/export/gltf-check.cpp PROPERTIES COMPILE_OPTIONS -O0)
target_include_directories(think2sing_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(think2sing_lib PUBLIC
  THINK2SING_VERSION="${PROJECT_VERSION}"
  THINK2SING_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(think2sing_lib PUBLIC ${T2S_DEPENDENCIES})

t2s_stage_sources(T2S_TORCH_SOURCES ${T2S_TORCH_STAGES})
add_library(think2sing_torch STATIC ${T2S_TORCH_SOURCES})
target_link_libraries(think2sing_torch PUBLIC think2sing_lib ${TORCH_LIBRARIES})

# Build time from a fresh clone (`make demo`): most of it is libtorch's headers (15 of the 22 CPU
# seconds of src/model/generator.cpp) and CLI11's (header-only: 9-13 s in each subcommand's file).
# The files that include them are compiled in a few unity batches, so each batch parses them once.
set(T2S_TORCH_UNITY_GROUPS
  "model/think2sing-net model/window-sampler model/generator model/script-encoder model/compute-device"
  "train/trainer train/process-group runtime/op-profile runtime/machine-info runtime/build-info")
set(T2S_GROUP 0)
foreach(group ${T2S_TORCH_UNITY_GROUPS})
  string(REPLACE " " ";" group ${group})
  foreach(file ${group})
    set_source_files_properties(${CMAKE_SOURCE_DIR}/src/${file}.cpp PROPERTIES UNITY_GROUP torch${T2S_GROUP})
  endforeach()
  math(EXPR T2S_GROUP "${T2S_GROUP} + 1")
endforeach()
set_target_properties(think2sing_torch PROPERTIES UNITY_BUILD ${T2S_UNITY_BUILD} UNITY_BUILD_MODE GROUP)

# ---- the one program ----
file(GLOB T2S_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
list(REMOVE_ITEM T2S_CLI_SOURCES ${CMAKE_SOURCE_DIR}/src/cli/main.cpp)
add_library(think2sing_cli STATIC ${T2S_CLI_SOURCES})
target_link_libraries(think2sing_cli PUBLIC think2sing_torch CLI11::CLI11)
set_target_properties(think2sing_cli PROPERTIES UNITY_BUILD ${T2S_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 8)
add_executable(think2sing ${CMAKE_SOURCE_DIR}/src/cli/main.cpp)
target_link_libraries(think2sing PRIVATE think2sing_cli)

# ---- the studio page (web/, three.js + Vite from npm) -> <build>/web, served by `think2sing serve` ----
# Built when Node.js and npm are present; without them the server runs with its JSON API only.
find_program(T2S_NPM npm)
find_program(T2S_NODE node)
if(T2S_NPM AND T2S_NODE)
  file(GLOB_RECURSE T2S_WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/src/*)
  set(T2S_WEB_STAMP ${CMAKE_BINARY_DIR}/web/index.html)
  # A failed npm step (e.g. offline without node_modules) is a warning, not a failed build.
  add_custom_command(OUTPUT ${T2S_WEB_STAMP}
    COMMAND sh -c "{ [ -f node_modules/.package-lock.json ] || \"$0\" ci --no-audit --no-fund --loglevel=error; } && \"$1\" node_modules/vite/bin/vite.js build --logLevel warn --emptyOutDir --outDir \"$2\" || echo 'warning: the studio page (web/) was not built: run scripts/setup.sh' >&2"
            ${T2S_NPM} ${T2S_NODE} ${CMAKE_BINARY_DIR}/web
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}/web
    DEPENDS ${CMAKE_SOURCE_DIR}/web/index.html ${CMAKE_SOURCE_DIR}/web/vite.config.js
            ${CMAKE_SOURCE_DIR}/web/package-lock.json ${T2S_WEB_SOURCES}
    COMMENT "Building the studio page (web/ -> ${CMAKE_BINARY_DIR}/web)"
    VERBATIM)
  add_custom_target(web ALL DEPENDS ${T2S_WEB_STAMP})
  add_dependencies(think2sing web)
else()
  message(STATUS "node/npm not found: the studio page (web/) is not built; `think2sing serve` offers the JSON API only")
endif()

if(THINK2SING_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- benchmarks: bench/<name>-bench.cpp -> bench_<name> (Google Benchmark); figures, not tests ----
if(THINK2SING_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB T2S_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*-bench.cpp)
  foreach(src ${T2S_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    string(REPLACE "-bench" "" name ${name})
    string(REPLACE "-" "_" name ${name})
    add_executable(bench_${name} ${src} ${CMAKE_SOURCE_DIR}/bench/bench-main.cpp)
    target_link_libraries(bench_${name} PRIVATE think2sing_cli benchmark::benchmark)
    target_include_directories(bench_${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  endforeach()
endif()
