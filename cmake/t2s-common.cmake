# What the three CMake projects share: the top level, tests/sanitize (ASan + UBSan) and tests/fuzz
# (libFuzzer). The torch-free dependencies (all Debian packages, scripts/setup.sh), the pipeline
# stages, and the sources of a list of stages. Include it after project().
get_filename_component(T2S_ROOT ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED)
# tinygltf (header only, Debian's libtinygltf-dev): checks the avatars export --avatar drives
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_package(SQLite3 REQUIRED)
# meshoptimizer (Debian's libmeshoptimizer-dev): the preview's lighter display mesh of a scanned head
find_package(meshoptimizer CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
pkg_check_modules(AUBIO REQUIRED IMPORTED_TARGET aubio)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
pkg_check_modules(RUBBERBAND REQUIRED IMPORTED_TARGET rubberband)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
pkg_check_modules(ESPEAKNG REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil libswscale)

# What a library of torch-free stages links.
set(T2S_DEPENDENCIES fmt::fmt nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads
  PkgConfig::SNDFILE PkgConfig::SAMPLERATE PkgConfig::AUBIO PkgConfig::FFTW3F PkgConfig::RUBBERBAND Eigen3::Eigen SQLite::SQLite3
  PkgConfig::HTTPLIB PkgConfig::LIBAV PkgConfig::FREETYPE PkgConfig::ESPEAKNG meshoptimizer::meshoptimizer)

# The folders of src/ in pipeline order. Sources that need libtorch live in T2S_TORCH_STAGES and are
# built into a separate library, so that the rest compiles fast (and can be sanitizer-built).
set(T2S_STAGES core io lyrics subtitles motion audio head render intensity annotate synth dataset report eval retrieval reasoning export)
set(T2S_TORCH_STAGES runtime model train pipeline server)

# t2s_stage_sources(VAR stage...): the .cpp files of src/<stage>/ for each stage, into VAR.
function(t2s_stage_sources var)
  set(out)
  foreach(stage ${ARGN})
    file(GLOB stage_sources CONFIGURE_DEPENDS ${T2S_ROOT}/src/${stage}/*.cpp)
    list(APPEND out ${stage_sources})
  endforeach()
  set(${var} ${out} PARENT_SCOPE)
endfunction()
