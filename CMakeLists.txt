cmake_minimum_required(VERSION 3.20)
project(vdpm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(VDPM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VDPM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(VDPM_WERROR "Treat compiler warnings as errors" OFF)
option(VDPM_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)

find_package(draco CONFIG REQUIRED)      # draco::draco
find_package(zstd CONFIG REQUIRED)       # zstd::libzstd_shared

add_compile_options(-Wall -Wextra)
# The canonical form (spec section 13) computes origin + q * step with two
# binary64 roundings; a fused multiply-add would round once. GCC fuses by
# default wherever the target has FMA instructions.
add_compile_options(-ffp-contract=off)
if(VDPM_WERROR)
  add_compile_options(-Werror)
endif()

# Layering: bitstream/ must not see codec/. Each layer compiles against an
# include root that holds only the layers below it, so an upward #include
# fails to compile instead of relying on review.
set(VDPM_INCLUDE_BITSTREAM ${CMAKE_BINARY_DIR}/include_roots/bitstream_only)
set(VDPM_INCLUDE_CODEC ${CMAKE_BINARY_DIR}/include_roots/codec)
file(MAKE_DIRECTORY ${VDPM_INCLUDE_BITSTREAM} ${VDPM_INCLUDE_CODEC})
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/bitstream ${VDPM_INCLUDE_BITSTREAM}/bitstream SYMBOLIC)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/bitstream ${VDPM_INCLUDE_CODEC}/bitstream SYMBOLIC)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/codec ${VDPM_INCLUDE_CODEC}/codec SYMBOLIC)

if(VDPM_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(bitstream)
add_subdirectory(codec)
add_subdirectory(examples)
add_subdirectory(conformance/refdec)
add_subdirectory(conformance/tools)
if(VDPM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VDPM_BUILD_FUZZERS)
  add_subdirectory(conformance/fuzz)
endif()
