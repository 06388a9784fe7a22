# The `vdpm` command-line tool.
add_executable(vdpm vdpm/main.cc)
target_link_libraries(vdpm PRIVATE vdpm_codec)
target_compile_definitions(vdpm PRIVATE VDPM_VERSION="${PROJECT_VERSION}")

# Mesh files with attributes in and out, without the codec (gltf_test.sh).
add_executable(mesh_convert mesh_convert.cc)
target_link_libraries(mesh_convert PRIVATE vdpm_codec)

# A minimal program embedding the decoder: one leaf at a time, incrementally.
add_executable(decode_progressively decode_progressively.cc)
target_link_libraries(decode_progressively PRIVATE vdpm_codec)

if(VDPM_BUILD_TESTS)
  # Crafts hostile .vdpm files with valid checksums for cli_test.sh.
  add_executable(craft_hierarchy craft_hierarchy.cc)
  target_link_libraries(craft_hierarchy PRIVATE vdpm_test_support)
  add_test(NAME cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:vdpm> ${CMAKE_SOURCE_DIR}
                                 $<TARGET_FILE:craft_hierarchy>)
endif()

if(VDPM_BUILD_TESTS)
  add_test(NAME bad_input_corpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.sh $<TARGET_FILE:vdpm>)
  set_tests_properties(bad_input_corpus PROPERTIES WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
endif()

if(VDPM_BUILD_TESTS)
  # glTF out through the Khronos validator, attribute warnings, glTF inputs.
  add_test(NAME gltf_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gltf_test.sh $<TARGET_FILE:vdpm> $<TARGET_FILE:mesh_convert>
                                  ${CMAKE_SOURCE_DIR})
endif()
