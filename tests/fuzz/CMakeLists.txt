# libFuzzer targets for every parser of outside input (UDP protocols, replay and HID recordings,
# camera.json, the scene file, wall files, camera paths, CAD manifests, manual joins, photo-model
# projects, the cluster's frame state). libFuzzer
# needs clang, the project builds with g++: so each fuzzer is one clang command over its source and
# the parser's own translation units, which need nothing but the standard library, GLM,
# nlohmann-json, zlib and the modules' headers. ctest runs each for a few seconds from the seed
# corpus committed under corpus/<name>/, writing what it finds to a fresh corpus in the build tree.
#
# Longer local runs, one at a time (the 5-minute runs of issue 11):
#   nice -n 10 build/tests/fuzz/FuzzWallConfig -max_total_time=300 -print_final_stats=1 \
#     -dict=tests/fuzz/wall.dict build/tests/fuzz/corpus/wall_config tests/fuzz/corpus/wall_config

set(cw_fuzz_time_s 5)

if(NOT CW_CLANGXX)
  # Reported as skipped, with the reason, rather than silently missing.
  add_test(NAME fuzz_parsers
    COMMAND sh -c "echo 'fuzz targets skipped: no clang++ (CW_CLANGXX) was found; install clang-14'; exit 77")
  set_tests_properties(fuzz_parsers PROPERTIES SKIP_RETURN_CODE 77)
  return()
endif()

# GLM's include directory, unless it is one the compiler searches anyway (passing /usr/include
# explicitly breaks libstdc++'s #include_next).
get_target_property(cw_glm_includes glm::glm INTERFACE_INCLUDE_DIRECTORIES)
set(cw_fuzz_includes -I${PROJECT_SOURCE_DIR}/tracking/include -I${PROJECT_SOURCE_DIR}/core/include)
# cw::core, which the parsers use for their errors, clocks and atomic writes: std only.
set(cw_fuzz_core core/src/AtomicFile.cpp core/src/Clock.cpp core/src/Contract.cpp core/src/Error.cpp)
foreach(directory IN LISTS cw_glm_includes)
  if(directory AND NOT directory IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    list(APPEND cw_fuzz_includes -isystem ${directory})
  endif()
endforeach()

# cw_add_fuzzer(<Binary> NAME <name> SOURCES <parser sources, relative to the project>...
#               [INCLUDES <directories, relative to the project>...] [LIBS <linker flags>...]
#               [DICT <dictionary>]): builds the binary <Binary> from <Binary>.cpp and the parser's
# sources (target cw_fuzz_<name>) and adds the ctest test fuzz_<name> over corpus/<name>/.
function(cw_add_fuzzer target)
  cmake_parse_arguments(PARSE_ARGV 1 fuzz "" "NAME;DICT" "SOURCES;INCLUDES;LIBS")
  set(corpus ${fuzz_NAME})
  set(binary ${CMAKE_CURRENT_BINARY_DIR}/${target})
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  foreach(source IN LISTS fuzz_SOURCES)
    list(APPEND sources ${PROJECT_SOURCE_DIR}/${source})
  endforeach()
  set(includes ${cw_fuzz_includes})
  foreach(directory IN LISTS fuzz_INCLUDES)
    list(APPEND includes -I${PROJECT_SOURCE_DIR}/${directory})
  endforeach()
  add_custom_command(OUTPUT ${binary}
    COMMAND ${CW_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined ${includes} -MD -MF ${binary}.d
            ${sources} ${fuzz_LIBS} -o ${binary}
    DEPENDS ${sources}
    DEPFILE ${binary}.d
    COMMENT "Building libFuzzer target ${target} with ${CW_CLANGXX}"
    VERBATIM)
  add_custom_target(cw_fuzz_${corpus} ALL DEPENDS ${binary})

  set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${corpus})
  set(options -max_total_time=${cw_fuzz_time_s} -timeout=10 -print_final_stats=1 -create_missing_dirs=1
      -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${target}-)
  if(fuzz_DICT)
    list(APPEND options -dict=${CMAKE_CURRENT_SOURCE_DIR}/${fuzz_DICT})
  endif()
  # What a run finds goes to a fresh folder of its own, removed afterwards: two runs of the suite
  # at once never share (or delete) one; artifacts of a crash stay in the build tree.
  add_test(NAME fuzz_${corpus}
    COMMAND sh -c "found=$(mktemp -d) && trap 'rm -rf \"$found\"' EXIT && \"$0\" \"$@\" \"$found\" ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}"
            ${binary} ${options})
  set_tests_properties(fuzz_${corpus} PROPERTIES TIMEOUT 120 LABELS fuzz)
endfunction()

# Tracking: the UDP protocols and the files a tracker replays or reads.
cw_add_fuzzer(FuzzDTrack NAME dtrack SOURCES tracking/src/DTrackParser.cpp DICT dtrack.dict)
cw_add_fuzzer(FuzzOpenTrack NAME opentrack SOURCES tracking/src/OpenTrackParser.cpp)
cw_add_fuzzer(FuzzReplay NAME replay
  SOURCES tracking/src/Replay.cpp tracking/src/PlaybackClock.cpp tracking/src/TrackerSpec.cpp ${cw_fuzz_core}
  INCLUDES tracking/src DICT replay.dict)
cw_add_fuzzer(FuzzHidRecording NAME hid_recording SOURCES tracking/src/HidRecording.cpp ${cw_fuzz_core} INCLUDES tracking/src)
cw_add_fuzzer(FuzzCameraJson NAME camera_json SOURCES tracking/src/CameraModel.cpp ${cw_fuzz_core} DICT camera_json.dict)

# Render: the baked scene, the wall description and camera paths.
cw_add_fuzzer(FuzzSceneFile NAME scene_file SOURCES scene/src/SceneFile.cpp ${cw_fuzz_core} INCLUDES scene/include LIBS -lz)
cw_add_fuzzer(FuzzWallConfig NAME wall_config SOURCES render/src/WallConfig.cpp render/src/StereoViews.cpp ${cw_fuzz_core}
  INCLUDES render/include scene/include DICT wall.dict)
cw_add_fuzzer(FuzzCameraPath NAME camera_path SOURCES render/src/CameraPath.cpp ${cw_fuzz_core}
  INCLUDES render/include scene/include DICT camera_path.dict)

# Generalization: the CAD manifest and the manual joins of `citywall repair --joins`.
cw_add_fuzzer(FuzzCadManifest NAME cad_manifest SOURCES generalization/src/import/CadManifest.cpp ${cw_fuzz_core}
  INCLUDES generalization/include generalization/src/import DICT cad_manifest.dict)
cw_add_fuzzer(FuzzManualJoins NAME manual_joins SOURCES generalization/src/repair/readManualJoins.cpp ${cw_fuzz_core}
  INCLUDES generalization/include DICT manual_joins.dict)

# Photomodel: the project file of `citywall model solve` (issue 15).
cw_add_fuzzer(FuzzPhotomodelProject NAME photomodel_project SOURCES photomodel/src/ProjectFile.cpp tracking/src/CameraModel.cpp
  ${cw_fuzz_core} INCLUDES photomodel/include DICT photomodel_project.dict)

# App: the frame state a cluster's rank 0 broadcasts every frame (issue 16).
cw_add_fuzzer(FuzzFrameState NAME frame_state SOURCES app/src/FrameState.cpp render/src/StereoViews.cpp ${cw_fuzz_core}
  INCLUDES app/src render/include scene/include)
