# GoogleTest executables per folder under tests/: tests/<stage>/*.cpp -> test_<stage>
# (ctest label `unit`); files named *-integration.cpp -> test_<stage>_integration
# (label `integration`); files named *-slow.cpp -> test_<stage>_slow (label `slow`).
# Run one label with `ctest -L unit`.
find_package(GTest REQUIRED)
include(GoogleTest)

set(T2S_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(T2S_TEST_WORK ${CMAKE_BINARY_DIR}/test-work)
file(MAKE_DIRECTORY ${T2S_TEST_WORK})

add_library(t2s_test_support STATIC support/test-support.cpp)
target_include_directories(t2s_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(t2s_test_support PRIVATE GTest::gtest)
target_compile_definitions(t2s_test_support PRIVATE
  T2S_TEST_WORK="${T2S_TEST_WORK}"
  T2S_BINARY="$<TARGET_FILE:think2sing>")

function(t2s_add_test_exe exe label)
  add_executable(${exe} ${ARGN})
  target_link_libraries(${exe} PRIVATE think2sing_cli t2s_test_support GTest::gtest GTest::gtest_main)
  target_include_directories(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(${exe} PRIVATE
    T2S_TEST_DATA="${T2S_TEST_DATA}"
    T2S_TEST_WORK="${T2S_TEST_WORK}"
    T2S_BINARY="$<TARGET_FILE:think2sing>"
    T2S_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(${exe} think2sing)
  gtest_discover_tests(${exe}
    WORKING_DIRECTORY ${T2S_TEST_WORK}
    PROPERTIES LABELS ${label}
    DISCOVERY_TIMEOUT 120)
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(stage ${dir} NAME)
  # fuzz/ is a project of its own (clang + libFuzzer; `make fuzz`)
  if(stage IN_LIST T2S_EXCLUDE_STAGES OR stage STREQUAL "support" OR stage STREQUAL "fuzz")
    continue()
  endif()
  file(GLOB all CONFIGURE_DEPENDS ${dir}/*.cpp)
  set(unit)
  set(integration)
  set(slow)
  foreach(src ${all})
    if(src MATCHES "-integration\\.cpp$")
      list(APPEND integration ${src})
    elseif(src MATCHES "-slow\\.cpp$")
      list(APPEND slow ${src})
    else()
      list(APPEND unit ${src})
    endif()
  endforeach()
  if(unit)
    t2s_add_test_exe(test_${stage} unit ${unit})
  endif()
  if(integration)
    t2s_add_test_exe(test_${stage}_integration integration ${integration})
  endif()
  if(slow)
    t2s_add_test_exe(test_${stage}_slow slow ${slow})
  endif()
endforeach()

# scripts/results-markdown.py (make results) on a hand-made report.
add_test(NAME ResultsMarkdown.ComparesAdherenceOnTheSameReference
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/python/results_markdown_test.py)
set_tests_properties(ResultsMarkdown.ComparesAdherenceOnTheSameReference PROPERTIES LABELS unit)
