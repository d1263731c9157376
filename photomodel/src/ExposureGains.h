#pragma once
// Exposure levelling across photos: where two photos see the same texel they should agree, so per
// channel every pair's median log ratio over their shared texels becomes one equation
// log g_i - log g_j = -median(log c_i / c_j), weighted by how many texels they share, solved in
// least squares with a faint pull of every log gain towards 0 (it fixes the gauge: the gains'
// geometric mean stays 1, also for photos that share no texels with any other).

#include <vector>

#include <glm/glm.hpp>

namespace cw::photomodel::detail {

class ExposureGains {
public:
    explicit ExposureGains(int photos);

    /// Linear colours of one texel in photos i and j (both seen well there).
    void addPair(int i, int j, const glm::dvec3& colour_i, const glm::dvec3& colour_j);

    /// Per photo, the linear gain per channel. Pairs with fewer than `minSamples` shared texels are
    /// ignored.
    std::vector<glm::dvec3> solve(int minSamples = 64) const;

private:
    int m_photos;
    std::vector<std::vector<glm::dvec3>> m_logRatios;  // [i * photos + j], i < j: log(c_i / c_j)
};

}  // namespace cw::photomodel::detail
