add_library(vdpm_codec STATIC
  file_io.cc
  mesh_io.cc
  gltf_io.cc
  mesh_repair.cc
  partition.cc
  simplify.cc
  leaf_mesh.cc
  residual_frame.cc
  base_layer.cc
  layer_coding.cc
  hierarchy.cc
  error_bounds.cc
  encoder.cc
  byte_source.cc
  decoder.cc
  inspect.cc
  selection.cc
  view.cc
  node_visibility.cc
  transmission.cc
  stream_decoder.cc
  server.cc
  canonical.cc
  vertex_map.cc
  shapes.cc
)
target_include_directories(vdpm_codec PUBLIC ${VDPM_INCLUDE_CODEC})
find_package(Threads REQUIRED)
target_link_libraries(vdpm_codec PUBLIC vdpm_bitstream draco::draco Threads::Threads)
# glTF (gltf_io.cc): tinygltf for the container and JSON (Debian's
# libtinygltf-dev, a shared library built without Draco), nlohmann::json
# (tinygltf's own JSON library) to patch EXT_meshopt_compression's fallback
# buffers, meshoptimizer to decode EXT_meshopt_compression.
find_package(TinyGLTF CONFIG REQUIRED)          # TinyGLTF::TinyGLTF
find_package(nlohmann_json CONFIG REQUIRED)     # nlohmann_json::nlohmann_json
find_package(meshoptimizer CONFIG REQUIRED)     # meshoptimizer::meshoptimizer
target_link_libraries(vdpm_codec PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)

# Issue 14's hostile inputs, generated with valid checksums (not part of the
# library): for the tests, bench/hostile_check.sh and the fuzz seeds.
add_library(vdpm_hostile_inputs STATIC hostile_inputs.cc)
target_link_libraries(vdpm_hostile_inputs PUBLIC vdpm_codec)
add_executable(make_hostile make_hostile.cc)
target_link_libraries(make_hostile PRIVATE vdpm_hostile_inputs)

if(VDPM_BUILD_TESTS)
  add_library(vdpm_test_support STATIC test_support.cc)
  target_link_libraries(vdpm_test_support PUBLIC vdpm_codec GTest::gtest)
  target_compile_definitions(vdpm_test_support PUBLIC VDPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(codec_tests
    mesh_io_test.cc
    gltf_io_test.cc
    mesh_repair_test.cc
    partition_test.cc
    leaf_mesh_test.cc
    layer_coding_test.cc
    residual_frame_test.cc
    simplify_test.cc
    codec_test.cc
    decoder_test.cc
    selection_test.cc
    transmission_test.cc
    hierarchy_test.cc
    resilience_test.cc
    hostile_test.cc
    file_io_test.cc
    hostile_use_test.cc
    vertex_map_test.cc
    node_visibility_test.cc
    error_bounds_test.cc
  )
  target_link_libraries(codec_tests PRIVATE vdpm_test_support vdpm_hostile_inputs GTest::gtest_main
                                            nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)
  gtest_discover_tests(codec_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

  # Issue 14's hostile inputs through every CLI command, each under a memory
  # limit: prlimit, or ASan's own limit in a sanitizer build.
  set(hostile_check_mode "")
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
    set(hostile_check_mode --asan)
  endif()
  add_test(NAME hostile_inputs COMMAND ${CMAKE_SOURCE_DIR}/bench/hostile_check.sh ${CMAKE_BINARY_DIR} ${hostile_check_mode})
  set_tests_properties(hostile_inputs PROPERTIES TIMEOUT 1200)
endif()
