find_package(benchmark CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)

add_library(vdpm_draco_peer STATIC draco_peer.cc)
target_link_libraries(vdpm_draco_peer PUBLIC vdpm_codec draco::draco)

add_executable(codec_bench codec_bench.cc)
target_link_libraries(codec_bench PRIVATE vdpm_draco_peer benchmark::benchmark)
target_compile_definitions(codec_bench PRIVATE VDPM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Draco and OpenMesh .pm sizes for sizes.sh.
add_executable(peer_sizes peer_sizes.cc)
target_link_libraries(peer_sizes PRIVATE vdpm_draco_peer OpenMeshCore OpenMeshTools zstd::libzstd_shared)
# OpenMesh's headers trip -Wmaybe-uninitialized at -O2 (see NOTES-deps).
target_compile_options(peer_sizes PRIVATE -Wno-maybe-uninitialized -Wno-deprecated-copy)
