# cw_add_module(<name> SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates the static library cw_<name> with alias cw::<name>. <name>/include is the public include
# path, <name>/src the private one, so another module can never reach a private header.
function(cw_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(cw_${name} STATIC ${ARG_SOURCES})
  add_library(cw::${name} ALIAS cw_${name})
  target_include_directories(cw_${name}
    PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cw_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  cw_set_warnings(cw_${name})
endfunction()

function(cw_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endfunction()
