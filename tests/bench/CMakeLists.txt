# Benchmarks: built with the tests, never run by ctest (they time, they do not check).
find_package(benchmark REQUIRED)

# Clipper vs GEOS on the block workload: backs the choice written in generalization/src/ClipperConvert.h.
add_executable(cw_boolean_ops_bench BooleanOpsBench.cpp)
target_include_directories(cw_boolean_ops_bench PRIVATE ${PROJECT_SOURCE_DIR}/generalization/src)
target_link_libraries(cw_boolean_ops_bench PRIVATE cw::generalization PkgConfig::CLIPPER GEOS::geos_c benchmark::benchmark)
cw_set_warnings(cw_boolean_ops_bench)

# The whole generalization on a Berlin-sized grid city, with per-LOA stage times.
add_executable(cw_generalize_bench GeneralizeBench.cpp)
target_link_libraries(cw_generalize_bench PRIVATE cw::generalization benchmark::benchmark)
cw_set_warnings(cw_generalize_bench)
