// `citywall bench repair`: a generated city of Aachen's size (seed 001 §2: 1.2 million unconnected
// building edges) broken into loose edges, repaired into footprints, matched against the truth.

#include "Commands.h"

#include <numbers>
#include <cw/generalization/polygon.h>
#include <cw/generalization/repair.h>
#include <cw/generalization/synthetic.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <unordered_map>
#include <vector>

#include <CLI/CLI.hpp>

namespace cw::app {
namespace {

using generalization::LineSegment;
using generalization::Point2;
using generalization::Polygon;
using generalization::Ring;

constexpr double kTarget_s = 10.0;
constexpr double kTargetRecovered = 0.99;

struct RepairBenchOptions {
    std::size_t edges = 1'200'000;
    double snapTolerance_m = 0.1;
    int runs = 1;
    std::uint64_t seed = 7;
};

// How the loose data is broken: the defects the repair has to undo, each below the snap tolerance
// where it must be (jitter and gaps) and well above it where it must be cut (overshoots).
struct Breakage {
    double jitter_m;        // each loose end moves up to this far (two ends of a corner: twice)
    double gap_m = 0.04;    // an edge stops this much short of its corner
    double overshoot_m = 0.6;
    double gapShare = 0.02;
    double overshootShare = 0.02;
    double duplicateShare = 0.02;
    double splitShare = 0.02;  // an edge drawn as two collinear pieces
};

std::size_t edgeCount(const generalization::CityModel& city) {
    std::size_t count = 0;
    for (const auto& building : city.buildings) {
        count += building.footprint.outer.size();
        for (const Ring& hole : building.footprint.holes) count += hole.size();
    }
    return count;
}

std::vector<LineSegment> breakIntoLooseEdges(const generalization::CityModel& city, const Breakage& breakage,
                                             std::uint64_t seed) {
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto jitter = [&](Point2 p) {
        const double r = breakage.jitter_m * std::sqrt(unit(random));
        const double a = 2.0 * std::numbers::pi * unit(random);
        return p + r * Point2(std::cos(a), std::sin(a));
    };
    std::vector<LineSegment> edges;
    edges.reserve(edgeCount(city) * 11 / 10);
    const auto breakRing = [&](const Ring& ring, std::int64_t source) {
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const Point2 a = ring[i];
            const Point2 b = ring[(i + 1) % ring.size()];
            const Point2 along = glm::normalize(b - a);
            Point2 ja = jitter(a);
            Point2 jb = jitter(b);
            const double defect = unit(random);
            double share = breakage.gapShare;
            if (defect < share) {
                jb -= along * breakage.gap_m;
            } else if (defect < (share += breakage.overshootShare)) {
                // Past the end or back past the start: where the neighbour overshoots too, they cross.
                if (unit(random) < 0.5) jb += along * breakage.overshoot_m;
                else ja -= along * breakage.overshoot_m;
            } else if (defect < (share += breakage.duplicateShare)) {
                edges.push_back({jitter(a), jitter(b), source});
            } else if (defect < (share += breakage.splitShare)) {
                const Point2 middle = a + (b - a) * (0.3 + 0.4 * unit(random));
                edges.push_back({ja, middle, source});
                ja = middle;
            }
            edges.push_back({ja, jb, source});
        }
    };
    for (std::size_t b = 0; b < city.buildings.size(); ++b) {
        const Polygon& footprint = city.buildings[b].footprint;
        breakRing(footprint.outer, static_cast<std::int64_t>(b));
        for (const Ring& hole : footprint.holes) breakRing(hole, static_cast<std::int64_t>(b));
    }
    std::shuffle(edges.begin(), edges.end(), random);
    return edges;
}

// A truth footprint is recovered when a repaired one has its centroid within 0.5 m and its area
// within 1 %.
std::size_t countRecovered(const std::vector<Polygon>& truth, const std::vector<Polygon>& repaired) {
    constexpr double kCell_m = 1.0;
    const auto key = [](Point2 p) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::floor(p.x / kCell_m))) << 32) |
               static_cast<std::uint32_t>(std::floor(p.y / kCell_m));
    };
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> byCell;
    std::vector<Point2> centroids(repaired.size());
    std::vector<double> areas(repaired.size());
    for (std::size_t i = 0; i < repaired.size(); ++i) {
        centroids[i] = generalization::centroidOf(repaired[i]);
        areas[i] = generalization::area_m2(repaired[i]);
        byCell[key(centroids[i])].push_back(i);
    }
    std::size_t recovered = 0;
    for (const Polygon& footprint : truth) {
        const Point2 c = generalization::centroidOf(footprint);
        const double area = generalization::area_m2(footprint);
        bool found = false;
        for (int dx = -1; dx <= 1 && !found; ++dx) {
            for (int dy = -1; dy <= 1 && !found; ++dy) {
                const auto it = byCell.find(key(c + Point2(dx * kCell_m, dy * kCell_m)));
                if (it == byCell.end()) continue;
                for (const std::size_t i : it->second) {
                    if (glm::length(centroids[i] - c) <= 0.5 && std::abs(areas[i] - area) <= 0.01 * area) {
                        found = true;
                        break;
                    }
                }
            }
        }
        if (found) ++recovered;
    }
    return recovered;
}

std::uint64_t centimetreKey(Point2 p) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::llround(p.x * 100.0))) << 32) |
           static_cast<std::uint32_t>(std::llround(p.y * 100.0));
}

// The seed's street defect: streets that stop short of crossings. A share of the street ends at a
// junction (a point another street also passes) is pulled back by `short_m`.
struct ShortenedStreets {
    std::vector<generalization::Road> roads;
    std::vector<Point2> junctions;  // the ends as they were
};

ShortenedStreets shortenStreetEnds(const std::vector<generalization::Road>& roads, double short_m, double share,
                                   std::uint64_t seed) {
    std::unordered_map<std::uint64_t, int> uses;
    for (const auto& road : roads) {
        for (const Point2& p : road.line) ++uses[centimetreKey(p)];
    }
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    ShortenedStreets result{roads, {}};
    for (auto& road : result.roads) {
        if (road.line.size() < 2) continue;
        Point2& end = road.line.back();
        const Point2 before = road.line[road.line.size() - 2];
        if (uses[centimetreKey(end)] < 2 || glm::length(end - before) < 3.0 * short_m || unit(random) >= share) continue;
        result.junctions.push_back(end);
        end -= glm::normalize(end - before) * short_m;
    }
    return result;
}

int runRepairBench(const RepairBenchOptions& options) {
    // Berlin's preset scaled to the wanted number of edges (its footprints have a fixed mix of shapes).
    generalization::SyntheticCitySpec spec = *generalization::syntheticCityPreset("berlin");
    const generalization::CityModel probe = generalization::generateSyntheticCity(spec);
    const double edgesPerBuilding = static_cast<double>(edgeCount(probe)) / static_cast<double>(probe.buildings.size());
    const double scale = static_cast<double>(options.edges) / (edgesPerBuilding * static_cast<double>(spec.buildings));
    spec.buildings = static_cast<int>(std::lround(spec.buildings * scale));
    spec.roadFeatures = static_cast<int>(std::lround(spec.roadFeatures * scale));
    const generalization::CityModel city = std::abs(scale - 1.0) < 0.02 ? probe : generalization::generateSyntheticCity(spec);

    Breakage breakage{};
    breakage.jitter_m = 0.2 * options.snapTolerance_m;
    const std::vector<LineSegment> edges = breakIntoLooseEdges(city, breakage, options.seed);
    generalization::RepairOptions repairOptions;
    repairOptions.snapTolerance_m = options.snapTolerance_m;
    repairOptions.nestedLoops = generalization::NestedLoopRule::Holes;  // the generator draws courtyards

    std::vector<Polygon> truth;
    truth.reserve(city.buildings.size());
    for (const auto& building : city.buildings) truth.push_back(building.footprint);

    double best_s = 0.0;
    generalization::FootprintRepair result;
    for (int run = 0; run < options.runs; ++run) {
        const auto start = std::chrono::steady_clock::now();
        generalization::FootprintRepair attempt = generalization::repairFootprints(edges, repairOptions);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::fprintf(stderr, "run %d: %.3f s\n", run + 1, seconds);
        if (run == 0 || seconds < best_s) {
            best_s = seconds;
            result = std::move(attempt);
        }
    }
    const std::size_t recovered = countRecovered(truth, result.footprints);
    const double share = truth.empty() ? 0.0 : static_cast<double>(recovered) / static_cast<double>(truth.size());
    const auto& report = result.report;
    using generalization::AmbiguityKind;
    using generalization::RepairKind;
    std::printf("citywall bench repair: %zu buildings of a synthetic city broken into %zu loose edges\n",
                truth.size(), edges.size());
    std::printf("  (jitter %.3f m, %.0f %% gaps of %.2f m, %.0f %% overshoots of %.2f m, %.0f %% duplicates, "
                "%.0f %% split edges; snap tolerance %.2f m)\n",
                breakage.jitter_m, 100 * breakage.gapShare, breakage.gap_m, 100 * breakage.overshootShare,
                breakage.overshoot_m, 100 * breakage.duplicateShare, 100 * breakage.splitShare, options.snapTolerance_m);
    std::printf("%-28s %12s %12s\n", "", "ours", "target");
    std::printf("%-28s %12.3f %12s\n", "repair time, s", best_s, "< 10");
    std::printf("%-28s %11.2f%% %12s\n", "footprints recovered", 100.0 * share, "> 99 %");
    std::printf("%-28s %12zu\n", "footprints out", result.footprints.size());
    std::printf("%-28s %12zu\n", "snapped endpoints", report.snappedEndpoints);
    std::printf("%-28s %12zu\n", "merged duplicates", report.count(RepairKind::MergedDuplicate));
    std::printf("%-28s %12zu\n", "cut at touches", report.count(RepairKind::SplitAtTouch));
    std::printf("%-28s %12zu\n", "cut at crossings", report.count(RepairKind::SplitAtCrossing));
    std::printf("%-28s %12zu\n", "redundant vertices removed", report.count(RepairKind::RemovedRedundantVertex));
    std::printf("%-28s %12zu\n", "dangling edges", report.count(AmbiguityKind::DanglingEdge));
    std::printf("%-28s %12zu\n", "nested loops reported", report.count(AmbiguityKind::NestedLoop));
    std::printf("%-28s %12zu\n", "slivers reported", report.count(AmbiguityKind::SliverLoop));

    // Streets: the same city's network with 10 % of the junction ends stopping 2 m short.
    const ShortenedStreets shortened = shortenStreetEnds(city.roads, 2.0, 0.1, options.seed);
    const auto streetStart = std::chrono::steady_clock::now();
    const generalization::StreetRepair streets = generalization::repairStreets(shortened.roads, {}, repairOptions);
    const double streets_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - streetStart).count();
    std::unordered_map<std::uint64_t, int> repairedNodes;
    for (const auto& road : streets.streets) {
        for (const Point2& p : road.line) ++repairedNodes[centimetreKey(p)];
    }
    std::size_t rejoined = 0;
    for (const Point2& junction : shortened.junctions) {
        bool found = false;
        for (int dx = -1; dx <= 1 && !found; ++dx) {
            for (int dy = -1; dy <= 1 && !found; ++dy) found = repairedNodes.count(centimetreKey(junction + Point2(dx, dy) * 0.01)) > 0;
        }
        if (found) ++rejoined;
    }
    std::printf("streets: %zu lines, %zu ends stopped 2 m short of a junction\n", shortened.roads.size(),
                shortened.junctions.size());
    std::printf("%-28s %12.3f\n", "street repair time, s", streets_s);
    std::printf("%-28s %11.2f%%\n", "short ends re-joined",
                shortened.junctions.empty() ? 100.0 : 100.0 * static_cast<double>(rejoined) / static_cast<double>(shortened.junctions.size()));
    std::printf("%-28s %12zu\n", "streets extended", streets.report.count(RepairKind::ExtendedStreet));
    std::printf("%-28s %12zu\n", "crossings cut", streets.report.count(RepairKind::SplitAtCrossing));
    std::printf("%-28s %12zu\n", "dead ends near a street", streets.report.count(AmbiguityKind::DeadEndNearStreet));
    const bool met = best_s < kTarget_s && share > kTargetRecovered;
    std::printf("targets %s\n", met ? "met" : "NOT met");
    return met ? 0 : 1;  // a missed target fails the run, so CI or a script notices
}

}  // namespace

CommandRunner addRepairBenchCommand(CLI::App& bench) {
    auto options = std::make_shared<RepairBenchOptions>();
    CLI::App* command = bench.add_subcommand(
        "repair", "Loose building edges of an Aachen-sized city repaired into footprints, against the truth");
    command->add_option("--edges", options->edges, "About this many loose edges")
        ->check(CLI::Range(1000, 50'000'000))
        ->capture_default_str();
    command->add_option("--snap", options->snapTolerance_m, "Snap tolerance, metres")
        ->check(CLI::Range(0.001, 10.0))
        ->capture_default_str();
    command->add_option("--runs", options->runs, "Runs; the fastest is reported")->check(CLI::Range(1, 100))->capture_default_str();
    command->add_option("--seed", options->seed, "Seed of the breakage")->capture_default_str();
    return [options]() { return runRepairBench(*options); };
}

}  // namespace cw::app
