add_library(vdpm_codec STATIC
  file_io.cc
  mesh_io.cc
  mesh_repair.cc
  partition.cc
  simplify.cc
  leaf_mesh.cc
  residual_frame.cc
  base_layer.cc
  layer_coding.cc
  hierarchy.cc
  encoder.cc
  byte_source.cc
  decoder.cc
  inspect.cc
  selection.cc
  view.cc
  transmission.cc
  stream_decoder.cc
  server.cc
  canonical.cc
  shapes.cc
)
target_include_directories(vdpm_codec PUBLIC ${VDPM_INCLUDE_CODEC})
find_package(Threads REQUIRED)
target_link_libraries(vdpm_codec PUBLIC vdpm_bitstream draco::draco Threads::Threads)

if(VDPM_BUILD_TESTS)
  add_library(vdpm_test_support STATIC test_support.cc)
  target_link_libraries(vdpm_test_support PUBLIC vdpm_codec GTest::gtest)
  target_compile_definitions(vdpm_test_support PUBLIC VDPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_executable(codec_tests
    mesh_io_test.cc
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
    file_io_test.cc
    hostile_use_test.cc
  )
  target_link_libraries(codec_tests PRIVATE vdpm_test_support GTest::gtest_main)
  gtest_discover_tests(codec_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
