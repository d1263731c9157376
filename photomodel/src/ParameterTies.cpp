#include "ParameterTies.h"

#include <cmath>
#include <numeric>

#include <cw/core/Error.h>
#include <cw/photomodel/Geometry.h>

namespace cw::photomodel::detail {

ParameterTies tieParameters(const Project& project) {
    const std::vector<int> offsets = parameterOffsets(project);
    const auto flatIndex = [&](ParameterRef ref) { return offsets[static_cast<std::size_t>(ref.block)] + ref.param; };
    const auto count = static_cast<std::size_t>(offsets.back());
    std::vector<int> root(count);
    std::iota(root.begin(), root.end(), 0);
    const auto find = [&](int i) {
        while (root[static_cast<std::size_t>(i)] != i) i = root[static_cast<std::size_t>(i)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
        return i;
    };
    for (const auto& [a, b] : project.equal) root[static_cast<std::size_t>(find(flatIndex(a)))] = find(flatIndex(b));

    if (project.fixed.empty())
        throw Error(project.source.string(), "nothing fixes the scale: fix one block parameter (\"fixed\": {\"body.width_m\": 20})");
    std::vector<double> classValue(count, std::nan(""));
    std::vector<int> classFixedBy(count, -1);
    for (std::size_t f = 0; f < project.fixed.size(); ++f) {
        const auto& [ref, value] = project.fixed[f];
        const auto r = static_cast<std::size_t>(find(flatIndex(ref)));
        if (classFixedBy[r] >= 0 && std::abs(classValue[r] - value) > 1e-12 * std::abs(value))
            throw Error(project.source.string(), "fixed: " + parameterLabel(project, ref) + " is tied (equal) to " +
                                                     parameterLabel(project, project.fixed[static_cast<std::size_t>(classFixedBy[r])].first) +
                                                     ", which is fixed to another value");
        classValue[r] = value;
        classFixedBy[r] = static_cast<int>(f);
    }

    ParameterTies ties;
    ties.freeIndex.assign(count, -1);
    ties.fixedValue.assign(count, 0.0);
    std::vector<int> unknownOfClass(count, -1);
    for (std::size_t i = 0; i < count; ++i) {
        const auto r = static_cast<std::size_t>(find(static_cast<int>(i)));
        if (classFixedBy[r] >= 0) {
            ties.fixedValue[i] = classValue[r];
            continue;
        }
        if (unknownOfClass[r] < 0) {
            unknownOfClass[r] = ties.freeCount++;
            ties.representative.push_back(static_cast<int>(i));
        }
        ties.freeIndex[i] = unknownOfClass[r];
    }
    return ties;
}

}  // namespace cw::photomodel::detail
