# libFuzzer targets (clang only; scripts/fuzz.sh builds the "fuzz" preset and runs them).
# They link a small library of just the readers, built with the fuzzer instrumentation and
# ASan + UBSan, rather than the whole pipeline.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "BSC_BUILD_FUZZERS needs clang (CC=clang CXX=clang++ cmake --preset fuzz); not building them")
  return()
endif()

set(BSC_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
set(P ${CMAKE_SOURCE_DIR}/pipeline)
add_library(bsc_fuzz_readers STATIC
  ${P}/gltf_bones.cpp ${P}/gltf_import.cpp ${P}/rig.cpp ${P}/mesh.cpp ${P}/topology.cpp ${P}/atomic_file.cpp
  ${P}/off_reader.cpp
  ${P}/rig_outputs.cpp ${P}/skeleton.cpp ${P}/validation.cpp ${P}/mesh_io.cpp ${P}/mesh_headers.cpp
  ${P}/obj_reader.cpp ${P}/json_file.cpp ${P}/skinning.cpp)
# Two translation units of about equal cost, one per core (the glTF files in the first, the
# JSON and mesh readers in the second): each header's templates (json, tinygltf, Eigen) are
# generated once per unit instead of once per file (the fuzz build 111 -> 73 s on two cores).
if(BSC_UNITY_BUILD)
  set_target_properties(bsc_fuzz_readers PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 7)
  # Alone, so that the readers' use of its weight helpers does not pull in its smoothing
  # solver (the Laplacian and Cholesky files, which the readers do not need).
  set_source_files_properties(${P}/skinning.cpp TARGET_DIRECTORY bsc_fuzz_readers
                              PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
target_include_directories(bsc_fuzz_readers PUBLIC ${P} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(bsc_fuzz_readers PUBLIC ${BSC_FUZZ_FLAGS} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(bsc_fuzz_readers PUBLIC -fsanitize=address,undefined)
target_compile_definitions(bsc_fuzz_readers PUBLIC BSC_VERSION="${PROJECT_VERSION}")
target_link_libraries(bsc_fuzz_readers
  PUBLIC Eigen3::Eigen Threads::Threads nlohmann_json::nlohmann_json
  PRIVATE OpenMeshCore TinyGLTF::TinyGLTF)

add_custom_target(fuzzers)
function(bsc_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE bsc_fuzz_readers)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzzers ${name})
endfunction()

foreach(format obj off ply stl xyz)
  bsc_add_fuzzer(fuzz_mesh_${format} fuzz_mesh.cpp)
  target_compile_definitions(fuzz_mesh_${format} PRIVATE BSC_FUZZ_EXTENSION="${format}")
endforeach()
bsc_add_fuzzer(fuzz_mesh_header fuzz_mesh_header.cpp)
bsc_add_fuzzer(fuzz_skeleton fuzz_skeleton.cpp)
bsc_add_fuzzer(fuzz_skeletons_json fuzz_skeletons_json.cpp)
bsc_add_fuzzer(fuzz_rig_gltf fuzz_rig_gltf.cpp)
