# The `vdpm` command-line tool.
add_executable(vdpm vdpm/main.cc)
target_link_libraries(vdpm PRIVATE vdpm_codec)

# A minimal program embedding the decoder: one leaf at a time, incrementally.
add_executable(decode_progressively decode_progressively.cc)
target_link_libraries(decode_progressively PRIVATE vdpm_codec)

if(VDPM_BUILD_TESTS)
  add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:vdpm> ${CMAKE_SOURCE_DIR})
endif()

if(VDPM_BUILD_TESTS)
  add_test(NAME bad_input_corpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh $<TARGET_FILE:vdpm>)
  set_tests_properties(bad_input_corpus PROPERTIES WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()
