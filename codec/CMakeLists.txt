# One room per stage of the pipeline; tests sit next to the code they test.
add_library(vdpm_codec STATIC
  # io/: mesh files in and out (OBJ, OFF, PLY, STL, glTF), repair, safe
  # output files, byte sources, the thesis's test shapes
  io/file_io.cc
  io/byte_source.cc
  io/mesh_io.cc
  io/mtl_io.cc
  io/gltf_io.cc
  io/mesh_repair.cc
  io/shapes.cc
  # partition/: the hierarchy's partitioning, per-leaf simplification, and
  # what the encoder measures about each node (error bounds, visibility)
  partition/partition.cc
  partition/simplify.cc
  partition/error_bounds.cc
  partition/node_visibility.cc
  # coding/: the bitstream's chunks (hierarchy, base, layers, vertex map)
  # and the encoder that writes them
  coding/leaf_mesh.cc
  coding/residual_frame.cc
  coding/attributes.cc
  coding/attribute_input.cc
  coding/base_layer.cc
  coding/layer_coding.cc
  coding/hierarchy.cc
  coding/materials.cc
  coding/vertex_map.cc
  coding/encoder.cc
  # decoding/: files and streams back into meshes, inspection, canonical form
  decoding/decoder.cc
  decoding/stream_decoder.cc
  decoding/inspect.cc
  decoding/canonical.cc
  # view/: view-dependent decisions, selections, transmission and serving
  view/view.cc
  view/selection.cc
  view/transmission.cc
  view/server.cc
)
target_include_directories(vdpm_codec PUBLIC ${VDPM_INCLUDE_CODEC})
find_package(Threads REQUIRED)
target_link_libraries(vdpm_codec PUBLIC vdpm_bitstream draco::draco Threads::Threads)
# glTF (io/gltf_io.cc): tinygltf for the container and JSON (Debian's
# libtinygltf-dev; its implementation compiled from the header in
# gltf_io.cc, since the packaged shared library's layout disagrees with the
# header), nlohmann::json (tinygltf's own JSON library) to rewrite
# documents before tinygltf sees them, meshoptimizer to decode
# EXT_meshopt_compression.
find_package(TinyGLTF CONFIG REQUIRED)          # for the header's presence (the .so is not linked)
find_package(nlohmann_json CONFIG REQUIRED)     # nlohmann_json::nlohmann_json
find_package(meshoptimizer CONFIG REQUIRED)     # meshoptimizer::meshoptimizer
target_link_libraries(vdpm_codec PRIVATE nlohmann_json::nlohmann_json meshoptimizer::meshoptimizer)

# Issue 14's hostile inputs, generated with valid checksums (not part of the
# library): for the tests, bench/hostile_check.sh and the fuzz seeds.
add_library(vdpm_hostile_inputs STATIC testing/hostile_inputs.cc)
target_link_libraries(vdpm_hostile_inputs PUBLIC vdpm_codec)
add_executable(make_hostile testing/make_hostile.cc)
target_link_libraries(make_hostile PRIVATE vdpm_hostile_inputs)

if(VDPM_BUILD_TESTS)
  add_library(vdpm_test_support STATIC testing/test_support.cc)
  target_link_libraries(vdpm_test_support PUBLIC vdpm_codec GTest::gtest)
  target_compile_definitions(vdpm_test_support PUBLIC VDPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(codec_tests
    io/mesh_io_test.cc
    io/gltf_io_test.cc
    io/mesh_repair_test.cc
    partition/partition_test.cc
    coding/leaf_mesh_test.cc
    coding/layer_coding_test.cc
    coding/residual_frame_test.cc
    partition/simplify_test.cc
    coding/codec_test.cc
    coding/attributes_test.cc
    coding/wedges_test.cc
    coding/materials_test.cc
    decoding/decoder_test.cc
    view/selection_test.cc
    view/transmission_test.cc
    coding/hierarchy_test.cc
    decoding/resilience_test.cc
    testing/hostile_test.cc
    io/file_io_test.cc
    testing/hostile_use_test.cc
    coding/vertex_map_test.cc
    partition/node_visibility_test.cc
    partition/error_bounds_test.cc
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
