#include "ExposureGains.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace cw::photomodel::detail {
namespace {

constexpr double kDarkest = 0.01;  // below this, a ratio is mostly noise and JPEG quantisation
constexpr double kGaugeWeight = 1e-3;

}  // namespace

ExposureGains::ExposureGains(int photos)
    : m_photos(photos), m_logRatios(static_cast<std::size_t>(photos) * static_cast<std::size_t>(photos)) {}

void ExposureGains::addPair(int i, int j, const glm::dvec3& colour_i, const glm::dvec3& colour_j) {
    if (i > j) return addPair(j, i, colour_j, colour_i);
    if (glm::any(glm::lessThan(colour_i, glm::dvec3(kDarkest))) || glm::any(glm::lessThan(colour_j, glm::dvec3(kDarkest)))) return;
    m_logRatios[static_cast<std::size_t>(i * m_photos + j)].push_back(glm::log(colour_i / colour_j));
}

std::vector<glm::dvec3> ExposureGains::solve(int minSamples) const {
    std::vector<glm::dvec3> gains(static_cast<std::size_t>(m_photos), glm::dvec3(1.0));
    for (int c = 0; c < 3; ++c) {
        Eigen::MatrixXd normal = Eigen::MatrixXd::Identity(m_photos, m_photos) * kGaugeWeight;
        Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m_photos);
        for (int i = 0; i < m_photos; ++i)
            for (int j = i + 1; j < m_photos; ++j) {
                std::vector<double> ratios;
                for (const glm::dvec3& r : m_logRatios[static_cast<std::size_t>(i * m_photos + j)]) ratios.push_back(r[c]);
                if (static_cast<int>(ratios.size()) < minSamples) continue;
                std::nth_element(ratios.begin(), ratios.begin() + static_cast<std::ptrdiff_t>(ratios.size() / 2), ratios.end());
                const double median = ratios[ratios.size() / 2];
                const auto weight = static_cast<double>(ratios.size());
                // weight * (x_i - x_j + median)^2
                normal(i, i) += weight;
                normal(j, j) += weight;
                normal(i, j) -= weight;
                normal(j, i) -= weight;
                rhs(i) -= weight * median;
                rhs(j) += weight * median;
            }
        const Eigen::VectorXd logGain = normal.ldlt().solve(rhs);
        for (int i = 0; i < m_photos; ++i) gains[static_cast<std::size_t>(i)][c] = std::exp(logGain(i));
    }
    return gains;
}

}  // namespace cw::photomodel::detail
