// Times generalize() on a Berlin-sized grid city (seed Table 1: 61,792 buildings, 12,854 roads).
// Not run by ctest: `cw_generalize_bench` prints per-LOA stage times once, then Google Benchmark's.
// With CW_BENCH_INPUT=<file or synthetic:name> it generalizes that input instead of the grid city.
#include "GridCity.h"

#include <cw/generalization/generalize.h>
#include <cw/generalization/import.h>

#include <cstdlib>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

namespace {

void printOnce(const cw::generalization::CityModel& city) {
    const cw::generalization::GeneralizedCity result = cw::generalization::generalize(city, {});
    std::printf("%zu buildings, %zu roads, %zu LOAs, %zu warnings\n", city.buildings.size(), city.roads.size(),
                result.loas.size(), result.warnings.size());
    for (const cw::generalization::Loa& loa : result.loas)
        std::printf("LOA%d streets %zu cells %zu blocks %zu landmarks %zu slivers %zu shrunk %zu coverage %.2f | "
                    "arr %.3f pip %.3f buf %.3f bool %.3f total %.3f s\n",
                    loa.level, loa.streets, loa.cells.size(), loa.blocks.size(), loa.landmarks.size(), loa.slivers,
                    loa.shrunkCells, loa.coverage, loa.seconds.arrangement_s, loa.seconds.pointInPolygon_s,
                    loa.seconds.buffering_s, loa.seconds.booleanOps_s, loa.seconds.total_s);
    std::map<std::string, int> reasons;
    for (const cw::generalization::Warning& warning : result.warnings) ++reasons[warning.reason];
    for (const auto& [reason, count] : reasons) std::printf("  warning x%d: %s\n", count, reason.c_str());
    std::printf("hierarchy levels %zu, dynamic landmarks %zu\n", result.hierarchy.levels.size(), result.dynamicLandmarks.size());
}

void BM_GeneralizeGridCity(benchmark::State& state) {
    static const cw::generalization::CityModel city = [] {
        const char* input = std::getenv("CW_BENCH_INPUT");
        cw::generalization::CityModel made =
            input ? cw::generalization::importInputs(std::vector<std::string>{input}, {}) : cw::bench::makeGridCity();
        printOnce(made);
        return made;
    }();
    for (auto _ : state) benchmark::DoNotOptimize(cw::generalization::generalize(city, {}));
}
BENCHMARK(BM_GeneralizeGridCity)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
