# libFuzzer targets for the UDP protocol parsers (DTrack2 ASCII, opentrack). libFuzzer needs
# clang, the project builds with g++: so each fuzzer is one clang command over its source and the
# parser's own translation unit, which needs nothing but the standard library, GLM and the
# tracking public headers. ctest runs each for a few seconds from the seed corpus committed under
# corpus/<name>/, writing what it finds to a fresh corpus in the build tree.
#
# Longer local runs: build-udp/tests/fuzz/FuzzDTrack -max_total_time=60 <build>/tests/fuzz/corpus/dtrack \
#   tests/fuzz/corpus/dtrack -dict=tests/fuzz/dtrack.dict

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
foreach(directory IN LISTS cw_glm_includes)
  if(directory AND NOT directory IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    list(APPEND cw_fuzz_includes -isystem ${directory})
  endif()
endforeach()

# cw_add_fuzzer(<Binary> <parser source, relative to the project> <name> [dictionary]): builds the
# binary <Binary> from <Binary>.cpp (target cw_fuzz_<name>) and adds the ctest test fuzz_<name>.
function(cw_add_fuzzer target parser corpus)
  set(binary ${CMAKE_CURRENT_BINARY_DIR}/${target})
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp ${PROJECT_SOURCE_DIR}/${parser})
  add_custom_command(OUTPUT ${binary}
    COMMAND ${CW_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined ${cw_fuzz_includes} -MD -MF ${binary}.d
            ${sources} -o ${binary}
    DEPENDS ${sources}
    DEPFILE ${binary}.d
    COMMENT "Building libFuzzer target ${target} with ${CW_CLANGXX}"
    VERBATIM)
  add_custom_target(cw_fuzz_${corpus} ALL DEPENDS ${binary})

  set(found ${CMAKE_CURRENT_BINARY_DIR}/corpus/${corpus})
  set(options -max_total_time=${cw_fuzz_time_s} -timeout=10 -print_final_stats=1 -create_missing_dirs=1
      -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${target}-)
  if(ARGC GREATER 3)
    list(APPEND options -dict=${CMAKE_CURRENT_SOURCE_DIR}/${ARGV3})
  endif()
  add_test(NAME fuzz_${corpus}_fresh_corpus COMMAND ${CMAKE_COMMAND} -E rm -rf ${found})
  add_test(NAME fuzz_${corpus} COMMAND ${binary} ${options} ${found} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(fuzz_${corpus}_fresh_corpus PROPERTIES FIXTURES_SETUP fuzz_${corpus}_corpus)
  set_tests_properties(fuzz_${corpus} PROPERTIES FIXTURES_REQUIRED fuzz_${corpus}_corpus
    TIMEOUT 120 LABELS fuzz)
endfunction()

cw_add_fuzzer(FuzzDTrack tracking/src/DTrackParser.cpp dtrack dtrack.dict)
cw_add_fuzzer(FuzzOpenTrack tracking/src/OpenTrackParser.cpp opentrack)
