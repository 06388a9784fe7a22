add_library(vdpm_bitstream STATIC
  byte_io.cc
  crc32c.cc
  symbol_coding.cc
  range_coder.cc
  container.cc
  packet.cc
)
# Only bitstream/ is visible from here: an #include "codec/..." cannot compile.
target_include_directories(vdpm_bitstream PUBLIC ${VDPM_INCLUDE_BITSTREAM})
target_link_libraries(vdpm_bitstream PUBLIC draco::draco)

if(VDPM_BUILD_TESTS)
  add_executable(bitstream_tests byte_io_test.cc crc32c_test.cc symbol_coding_test.cc range_coder_test.cc container_test.cc packet_test.cc)
  target_link_libraries(bitstream_tests PRIVATE vdpm_bitstream GTest::gtest_main)
  gtest_discover_tests(bitstream_tests)
endif()
