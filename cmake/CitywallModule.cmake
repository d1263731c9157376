# Precompiled headers. A fresh build spends about a third of each translation unit parsing the same
# standard library and GLM headers (about 100 000 lines before a line of ours), so each target
# parses them once. Only third-party headers go in: one of ours would rebuild the whole target on
# every edit. The header checks (tests/headers) and the small modules (core: standard library only, by
# design) never use one, so a missing #include still fails there.
option(CW_PRECOMPILED_HEADERS "Precompile the standard library, GLM and per-target third-party headers" ON)
set(CW_PRECOMPILED_COMMON
  <algorithm> <array> <chrono> <cmath> <cstdint> <cstdio> <filesystem> <fstream> <functional>
  <limits> <map> <memory> <optional> <span> <sstream> <string> <string_view> <utility> <vector>
  <glm/glm.hpp> <glm/gtc/matrix_transform.hpp> <glm/gtc/quaternion.hpp>)

# cw_precompile_headers(<target> [extra headers...]): the common set plus `extra` for <target>.
function(cw_precompile_headers target)
  if(CW_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${CW_PRECOMPILED_COMMON} ${ARGN})
  endif()
endfunction()

# cw_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...]
#               [PRECOMPILED_HEADERS [PRECOMPILED_EXTRA <header>...]])
# Creates the static library cw_<name> with alias cw::<name>. <name>/include is the public include
# path, <name>/src the private one, so another module can never reach a private header.
# PRECOMPILED_HEADERS: the module's sources use the common precompiled set plus PRECOMPILED_EXTRA
# (third-party headers many of them include). Worth it from about ten sources; a small module
# would spend more building the header than it saves.
function(cw_add_module name)
  cmake_parse_arguments(ARG "PRECOMPILED_HEADERS" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS;PRECOMPILED_EXTRA" ${ARGN})
  add_library(cw_${name} STATIC ${ARG_SOURCES})
  add_library(cw::${name} ALIAS cw_${name})
  target_include_directories(cw_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cw_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  cw_set_warnings(cw_${name})
  if(ARG_PRECOMPILED_HEADERS)
    cw_precompile_headers(cw_${name} ${ARG_PRECOMPILED_EXTRA})
  endif()
endfunction()

function(cw_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()
