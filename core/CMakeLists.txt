# The leaf every module may use: atomic files, the one error type, contract macros, angles and the
# injectable clock. Standard library only, so that linking it costs nothing.
cw_add_module(core
  SOURCES
    src/AtomicFile.cpp
    src/Clock.cpp
    src/Contract.cpp
    src/Error.cpp
    src/Srgb.cpp
)
