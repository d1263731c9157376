# End-to-end: the citywall executable on synthetic cities and every real file of ../shared/data.
cw_add_test_executable(cw_app_tests
  SOURCES
    PreprocessCommandTest.cpp
    ViewCommandTest.cpp
  DEPS cw::render nlohmann_json::nlohmann_json
)
add_dependencies(cw_app_tests citywall)
target_compile_definitions(cw_app_tests PRIVATE CW_CITYWALL_EXE="$<TARGET_FILE:citywall>")
