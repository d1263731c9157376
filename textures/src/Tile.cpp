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

// The cheapest seam through `cost` (rows x overlap columns) starting from row `firstRow` and
// wrapping around: for each row the column at which the first image gives way to the second,
// moving at most one column per row, within [kFeather_px, overlap - kFeather_px). With a `start`
// column, the seam begins there and must end within one column of it, so it closes on itself.
struct Seam {
    std::vector<int> columns;  // indexed by row
    double cost = 0.0;
};
Seam cheapestSeam(const cv::Mat& cost, int firstRow, int start) {
    const int rows = cost.rows, columns = cost.cols;
    const int first = kFeather_px, last = columns - kFeather_px;  // [first, last)
    constexpr double kNone = std::numeric_limits<double>::infinity();
    std::vector<double> total(static_cast<std::size_t>(columns), kNone), next(total.size());
    std::vector<int> from(static_cast<std::size_t>(rows * columns), 0);
    const float* row0 = cost.ptr<float>(firstRow);
    for (int c = first; c < last; ++c)
        if (start < 0 || c == start) total[static_cast<std::size_t>(c)] = row0[c];
    for (int step = 1; step < rows; ++step) {
        const float* row = cost.ptr<float>((firstRow + step) % rows);
        for (int c = first; c < last; ++c) {
            int argmin = c;
            for (int d = -1; d <= 1; d += 2)
                if (c + d >= first && c + d < last && total[static_cast<std::size_t>(c + d)] < total[static_cast<std::size_t>(argmin)])
                    argmin = c + d;
            next[static_cast<std::size_t>(c)] = total[static_cast<std::size_t>(argmin)] + row[c];
            from[static_cast<std::size_t>(step * columns + c)] = argmin;
        }
        std::swap(total, next);
    }
    int end = -1;
    for (int c = first; c < last; ++c) {
        if (start >= 0 && std::abs(c - start) > 1) continue;
        if (end < 0 || total[static_cast<std::size_t>(c)] < total[static_cast<std::size_t>(end)]) end = c;
    }
    Seam seam{std::vector<int>(static_cast<std::size_t>(rows)), total[static_cast<std::size_t>(end)]};
    for (int step = rows - 1, c = end; step >= 0; --step) {
        seam.columns[static_cast<std::size_t>((firstRow + step) % rows)] = c;
        if (step > 0) c = from[static_cast<std::size_t>(step * columns + c)];
    }
    return seam;
}

// A seam that closes on itself (so the result stays periodic along the rows), found in two
// passes instead of one per start column: the free seam, then the cheapest seam through the free
// one's column half-way down, begun and ended there.
std::vector<int> cyclicSeam(const cv::Mat& cost) {
    const Seam free = cheapestSeam(cost, 0, -1);
    const int middle = cost.rows / 2;
    return cheapestSeam(cost, middle, free.columns[static_cast<std::size_t>(middle)]).columns;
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
