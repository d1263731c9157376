cw_add_test_executable(cw_core_tests
  SOURCES
    AtomicFileTest.cpp
    ClockTest.cpp
    ContractTest.cpp
    ErrorTest.cpp
  DEPS cw::core
)
