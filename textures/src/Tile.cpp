#include "Tile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <cw/core/Error.h>

namespace cw::textures::detail {
namespace {

// Pixels on either side of the seam that are blended rather than switched.
constexpr int kFeather_px = 2;

// The seam through the overlap: for each row r of `cost` (rows x overlap), the column at which
// the first image gives way to the second, moving at most one column per row and ending where it
// began (so the seam is periodic along the rows), within [kFeather_px, overlap - kFeather_px).
std::vector<int> cyclicSeam(const cv::Mat& cost) {
    const int rows = cost.rows, columns = cost.cols;
    const int first = kFeather_px, last = columns - kFeather_px;  // [first, last)
    std::vector<int> best;
    double bestTotal = std::numeric_limits<double>::infinity();
    std::vector<double> total(static_cast<std::size_t>(columns)), next(total.size());
    std::vector<int> from(static_cast<std::size_t>(rows * columns));
    // A dynamic programme per starting column; overlaps are tens of pixels, so this stays cheap.
    for (int start = first; start < last; ++start) {
        std::fill(total.begin(), total.end(), std::numeric_limits<double>::infinity());
        total[static_cast<std::size_t>(start)] = cost.at<float>(0, start);
        for (int r = 1; r < rows; ++r) {
            const float* row = cost.ptr<float>(r);
            for (int c = first; c < last; ++c) {
                int argmin = c;
                for (int d = -1; d <= 1; ++d)
                    if (c + d >= first && c + d < last && total[static_cast<std::size_t>(c + d)] < total[static_cast<std::size_t>(argmin)])
                        argmin = c + d;
                next[static_cast<std::size_t>(c)] = total[static_cast<std::size_t>(argmin)] + row[c];
                from[static_cast<std::size_t>(r * columns + c)] = argmin;
            }
            std::swap(total, next);
        }
        // The last row must lead back to the start: within one column of it.
        for (int end = std::max(first, start - 1); end <= std::min(last - 1, start + 1); ++end) {
            if (!(total[static_cast<std::size_t>(end)] < bestTotal)) continue;
            bestTotal = total[static_cast<std::size_t>(end)];
            best.assign(static_cast<std::size_t>(rows), 0);
            int c = end;
            for (int r = rows - 1; r >= 0; --r) {
                best[static_cast<std::size_t>(r)] = c;
                if (r > 0) c = from[static_cast<std::size_t>(r * columns + c)];
            }
        }
    }
    return best;
}

// One pass: periodic along x (columns), `overlap_px` narrower.
cv::Mat tileColumns(const cv::Mat& rgba, int overlap_px) {
    const int width = rgba.cols - overlap_px;
    const cv::Mat wrapped = rgba.colRange(width, rgba.cols);  // continues the last kept column
    const cv::Mat original = rgba.colRange(0, overlap_px);    // continues into column overlap_px
    cv::Mat difference;
    cv::absdiff(wrapped, original, difference);
    difference = difference.reshape(1, difference.rows * overlap_px);
    cv::Mat squared;
    cv::reduce(difference.mul(difference), squared, 1, cv::REDUCE_SUM);
    const std::vector<int> seam = cyclicSeam(squared.reshape(1, rgba.rows));

    cv::Mat out = rgba.colRange(0, width).clone();
    for (int r = 0; r < rgba.rows; ++r) {
        const cv::Vec4f* a = wrapped.ptr<cv::Vec4f>(r);
        const cv::Vec4f* b = original.ptr<cv::Vec4f>(r);
        cv::Vec4f* o = out.ptr<cv::Vec4f>(r);
        const int s = seam[static_cast<std::size_t>(r)];
        for (int c = 0; c < overlap_px; ++c) {
            // 0 left of the seam (the wrapped-around end), 1 right of it (the image's own start).
            const float t = std::clamp((static_cast<float>(c - s) + 0.5f) / (2.0f * kFeather_px) + 0.5f, 0.0f, 1.0f);
            o[c] = a[c] * (1.0f - t) + b[c] * t;
        }
    }
    return out;
}

}  // namespace

Raster makeTileable(const Raster& image, int overlap_px) {
    const int smaller = std::min(image.rgba.cols, image.rgba.rows);
    if (overlap_px < 2 * kFeather_px + 1 || 2 * overlap_px >= smaller)
        throw Error("overlap of " + std::to_string(overlap_px) + " px must be at least " + std::to_string(2 * kFeather_px + 1) +
                    " and under half of the " + std::to_string(image.rgba.cols) + "x" + std::to_string(image.rgba.rows) + " image");
    const cv::Mat columns = tileColumns(image.rgba, overlap_px);
    cv::Mat transposed;
    cv::transpose(columns, transposed);
    cv::Mat both;
    cv::transpose(tileColumns(transposed, overlap_px), both);
    return {both, image.px_per_m};
}

}  // namespace cw::textures::detail
