#pragma once
// The unknowns of the structure: block parameters after `equal` ties (one unknown per tied class)
// and `fixed` values (no unknown at all).

#include <vector>

#include <cw/photomodel/Project.h>

namespace cw::photomodel::detail {

struct ParameterTies {
    std::vector<int> freeIndex;       ///< per flat parameter: its unknown, or -1 when fixed
    std::vector<double> fixedValue;   ///< per flat parameter: the value where freeIndex is -1
    std::vector<int> representative;  ///< per unknown: one flat parameter it stands for
    int freeCount = 0;

    /// The flat parameter vector from the unknowns.
    template <typename T>
    std::vector<T> expand(const T* unknowns) const {
        std::vector<T> flat(freeIndex.size());
        for (std::size_t i = 0; i < flat.size(); ++i) flat[i] = freeIndex[i] >= 0 ? unknowns[freeIndex[i]] : T(fixedValue[i]);
        return flat;
    }
};

/// \throws cw::Error when two tied parameters are fixed to different values, or nothing is fixed.
ParameterTies tieParameters(const Project& project);

}  // namespace cw::photomodel::detail
