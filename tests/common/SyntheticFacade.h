#pragma once
// A facade texture seen in perspective on a cluttered, noisy background, with its true corners:
// what the facade quad proposal (cw/textures/FacadeQuad.h) and `texture pick` are tested on.

#include <array>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace cw::test {

struct SyntheticFacade {
    cv::Mat bgr;                          // CV_8UC3
    std::array<cv::Point2d, 4> corners_px;  // UL, UR, LR, LL of the texture's outer edge
};

// Draws `texture` (BGR) so that its outer edge (pixel edges, not centres) lands on `quad` in a
// `size` image. The background: light grey noise and short strokes in every direction, the clutter
// a street photo has around a facade, none of them long enough to pass for a facade's edge.
inline SyntheticFacade drawSyntheticFacade(const cv::Mat& texture, cv::Size size, const std::array<cv::Point2d, 4>& quad,
                                           std::uint64_t seed = 14) {
    cv::RNG random(seed);
    SyntheticFacade out;
    out.bgr.create(size, CV_8UC3);
    random.fill(out.bgr, cv::RNG::UNIFORM, cv::Scalar::all(120), cv::Scalar::all(200));
    cv::GaussianBlur(out.bgr, out.bgr, cv::Size(5, 5), 1.5);
    for (int i = 0; i < 400; ++i) {
        const cv::Point2d from(random.uniform(0.0, double(size.width)), random.uniform(0.0, double(size.height)));
        const double angle = random.uniform(0.0, CV_PI), length = random.uniform(8.0, 0.04 * size.width);
        const cv::Point2d to = from + length * cv::Point2d(std::cos(angle), std::sin(angle));
        cv::line(out.bgr, from, to, cv::Scalar(random.uniform(0, 256), random.uniform(0, 256), random.uniform(0, 256)),
                 random.uniform(1, 4), cv::LINE_AA);
    }
    const float w = static_cast<float>(texture.cols), h = static_cast<float>(texture.rows);
    const cv::Point2f from[4] = {{-0.5f, -0.5f}, {w - 0.5f, -0.5f}, {w - 0.5f, h - 0.5f}, {-0.5f, h - 0.5f}};
    cv::Point2f to[4];
    for (int i = 0; i < 4; ++i) to[i] = cv::Point2f(quad[i]);
    cv::warpPerspective(texture, out.bgr, cv::getPerspectiveTransform(from, to), size, cv::INTER_LINEAR, cv::BORDER_TRANSPARENT);
    cv::Mat noise(size, CV_16SC3);
    random.fill(noise, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(4));
    cv::Mat noisy;
    out.bgr.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(out.bgr, CV_8UC3);
    out.corners_px = quad;
    return out;
}

// A view looking up at a facade: its verticals converge above the image.
inline const std::array<cv::Point2d, 4> kLookingUpQuad_px{cv::Point2d(430, 170), cv::Point2d(1180, 215),
                                                          cv::Point2d(1232, 1050), cv::Point2d(378, 1082)};

}  // namespace cw::test
