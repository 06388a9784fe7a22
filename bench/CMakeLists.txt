find_package(benchmark CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)  # meshoptimizer::meshoptimizer (Debian libmeshoptimizer-dev)

add_library(vdpm_repaired_input STATIC repaired_input.cc)
target_link_libraries(vdpm_repaired_input PUBLIC vdpm_codec)
add_library(vdpm_draco_peer STATIC draco_peer.cc)
add_library(vdpm_surface_distance STATIC surface_distance.cc)
target_link_libraries(vdpm_surface_distance PUBLIC vdpm_codec)
target_link_libraries(vdpm_draco_peer PUBLIC vdpm_codec draco::draco)
add_library(vdpm_zstd_bytes STATIC zstd_bytes.cc)
target_link_libraries(vdpm_zstd_bytes PRIVATE zstd::libzstd_shared)
add_library(vdpm_meshopt_peer STATIC meshopt_peer.cc)
target_link_libraries(vdpm_meshopt_peer PUBLIC vdpm_codec vdpm_zstd_bytes PRIVATE meshoptimizer::meshoptimizer)
add_library(vdpm_openmesh_peer STATIC openmesh_peer.cc)
target_link_libraries(vdpm_openmesh_peer PUBLIC vdpm_codec PRIVATE OpenMeshCore OpenMeshTools)
# OpenMesh's headers trip -Wmaybe-uninitialized at -O2 (see NOTES-deps).
target_compile_options(vdpm_openmesh_peer PRIVATE -Wno-maybe-uninitialized -Wno-deprecated-copy)

add_executable(codec_bench codec_bench.cc)
target_link_libraries(codec_bench PRIVATE vdpm_draco_peer vdpm_meshopt_peer vdpm_openmesh_peer vdpm_repaired_input vdpm_zstd_bytes
  benchmark::benchmark)
target_compile_definitions(codec_bench PRIVATE VDPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Draco and OpenMesh .pm sizes for sizes.sh.
add_executable(peer_sizes peer_sizes.cc)
target_link_libraries(peer_sizes PRIVATE vdpm_draco_peer vdpm_meshopt_peer vdpm_openmesh_peer vdpm_repaired_input vdpm_zstd_bytes)

# Bytes against geometric error, beside Draco and OpenMesh (bench/rate_distortion.sh).
add_executable(rate_distortion rate_distortion.cc)
target_link_libraries(rate_distortion PRIVATE vdpm_draco_peer vdpm_openmesh_peer vdpm_surface_distance vdpm_repaired_input vdpm_zstd_bytes)

# The thesis's tables under both readings of its rules, for thesis_experiment.sh.
add_executable(thesis_tables thesis_tables.cc)
target_link_libraries(thesis_tables PRIVATE vdpm_codec)

# The hierarchy's errors checked as bounds against dense sampling.
add_executable(error_bounds error_bounds.cc)
target_link_libraries(error_bounds PRIVATE vdpm_surface_distance)

# Each layer's attribute error beside its geometric bound (issue 15).
add_library(vdpm_attribute_distance STATIC attribute_distance.cc)
target_link_libraries(vdpm_attribute_distance PUBLIC vdpm_codec)
add_executable(attribute_error attribute_error.cc)
target_link_libraries(attribute_error PRIVATE vdpm_attribute_distance)

# Surface distance where the viewer looks, for thesis_experiment.sh.
add_executable(view_quality view_quality.cc)
target_link_libraries(view_quality PRIVATE vdpm_surface_distance)

# Decisions from the hierarchy (cones, visibility data) against the vertices'.
add_executable(hierarchy_decisions hierarchy_decisions.cc)
target_link_libraries(hierarchy_decisions PRIVATE vdpm_codec)

if(VDPM_BUILD_TESTS)
  # The thesis experiment runs in CI on the small models (MUSHROOM comes from
  # the mesh cache that scripts/test.sh fills).
  add_test(NAME thesis_experiment COMMAND ${CMAKE_SOURCE_DIR}/bench/thesis_experiment.sh)
  set_tests_properties(thesis_experiment PROPERTIES
    PASS_REGULAR_EXPRESSION "BALL +after change of view"
    FAIL_REGULAR_EXPRESSION "missing|rror")
  add_test(NAME size_regression COMMAND ${CMAKE_SOURCE_DIR}/bench/check_sizes.sh)
  # The figures README.md and docs/thesis.md quote, against what the code
  # produces now (the thesis experiment's tables, the size table).
  add_test(NAME readme_figures COMMAND ${CMAKE_SOURCE_DIR}/bench/readme_figures.sh)
  # Format 2's errors are bounds (issue 16): on the bundled cow, no layer's
  # bound is below the sampled distance (error_bounds fails on an undershoot).
  add_test(NAME error_bounds_hold COMMAND error_bounds --strict cow=${CMAKE_SOURCE_DIR}/data/cow.off)
  # The screen-space criterion on screen: headless Chromium and three.js.
  add_test(NAME render_check COMMAND ${CMAKE_SOURCE_DIR}/bench/render_check.sh)
  add_executable(bench_peer_tests openmesh_peer_test.cc)
  target_link_libraries(bench_peer_tests PRIVATE vdpm_openmesh_peer vdpm_repaired_input GTest::gtest_main)
  target_compile_definitions(bench_peer_tests PRIVATE VDPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(bench_peer_tests DISCOVERY_TIMEOUT 60)
  add_executable(bench_attribute_tests attribute_distance_test.cc)
  target_link_libraries(bench_attribute_tests PRIVATE vdpm_attribute_distance GTest::gtest_main)
  gtest_discover_tests(bench_attribute_tests DISCOVERY_TIMEOUT 60)
endif()

# Encode time and peak memory, one process per encode (bench/encode_cost.sh).
add_executable(encode_cost encode_cost.cc)
target_link_libraries(encode_cost PRIVATE vdpm_draco_peer vdpm_openmesh_peer vdpm_repaired_input)

# Peak heap of a full decode against Draco's, same run (issue 5's 3x target).
add_executable(decode_memory decode_memory.cc)
target_link_libraries(decode_memory PRIVATE vdpm_draco_peer vdpm_repaired_input)
