#include "ImageOps.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cw/core/Error.h>
#include <cw/core/Srgb.h>

namespace cw::textures::detail {
namespace {

cv::Mat toRgbaFloat(const cv::Mat& decoded) {
    cv::Mat converted;
    const double scale = decoded.depth() == CV_16U ? 1.0 / 65535.0 : decoded.depth() == CV_8U ? 1.0 / 255.0 : 1.0;
    decoded.convertTo(converted, CV_32F, scale);
    cv::Mat rgba;
    switch (converted.channels()) {
        case 1: cv::cvtColor(converted, rgba, cv::COLOR_GRAY2RGBA); break;
        case 3: cv::cvtColor(converted, rgba, cv::COLOR_BGR2RGBA); break;
        case 4: cv::cvtColor(converted, rgba, cv::COLOR_BGRA2RGBA); break;
        default: throw Error("unsupported channel count " + std::to_string(converted.channels()));
    }
    return rgba;
}

void clampUnit(cv::Mat& image) {
    cv::max(image, 0.0, image);
    cv::min(image, 1.0, image);
}

cv::Matx33d cameraMatrix(const tracking::CameraIntrinsics& c) { return {c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0}; }

}  // namespace

std::vector<unsigned char> readBytes(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw Error(file.string(), "cannot open");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

PhotoPixels photoPixelsOf(const Raster& image) {
    PhotoPixels photo;
    photo.width_px = image.rgba.cols;
    photo.height_px = image.rgba.rows;
    photo.rgba.resize(static_cast<std::size_t>(photo.width_px) * static_cast<std::size_t>(photo.height_px) * 4);
    cv::Mat bytes(image.rgba.rows, image.rgba.cols, CV_8UC4, photo.rgba.data());
    image.rgba.convertTo(bytes, CV_8UC4, 255.0);  // into photo.rgba: the Mat wraps it
    return photo;
}

Raster decodeImage(const std::vector<unsigned char>& bytes, const std::string& name) {
    // IMREAD_COLOR applies the EXIF orientation but drops alpha; only JPEGs carry orientation in
    // practice, and they carry no alpha.
    const bool jpeg = bytes.size() > 2 && bytes[0] == 0xff && bytes[1] == 0xd8;
    cv::Mat decoded;
    try {
        decoded = cv::imdecode(bytes, jpeg ? cv::IMREAD_COLOR : (cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH));
    } catch (const cv::Exception& e) {
        throw Error(name, std::string("cannot decode: ") + e.what());
    }
    if (decoded.empty()) throw Error(name, "not an image OpenCV can decode");
    return {withContext(name, [&] { return toRgbaFloat(decoded); }), 0.0};
}

tracking::CameraIntrinsics cameraForImage(const tracking::CameraIntrinsics& camera, int width, int height) {
    if (camera.width == width && camera.height == height) return camera;
    const double sx = static_cast<double>(width) / camera.width, sy = static_cast<double>(height) / camera.height;
    if (std::abs(sx - sy) > 1e-3 * std::max(sx, sy)) {
        throw Error("the camera is calibrated for " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
                    ", the image is " + std::to_string(width) + "x" + std::to_string(height) + " (another aspect)");
    }
    tracking::CameraIntrinsics scaled = camera;
    scaled.width = width;
    scaled.height = height;
    scaled.fx *= sx;
    scaled.fy *= sy;
    // Pixel centres at integers: a pixel's centre x maps to (x + 0.5) * s - 0.5.
    scaled.cx = (camera.cx + 0.5) * sx - 0.5;
    scaled.cy = (camera.cy + 0.5) * sy - 0.5;
    return scaled;
}

Raster undistort(const Raster& image, const tracking::CameraIntrinsics& camera) {
    const cv::Matx33d K = cameraMatrix(camera);
    const cv::Mat distortion(camera.distortion.size(), 1, CV_64F, const_cast<double*>(camera.distortion.data()));
    cv::Mat mapX, mapY;
    cv::initUndistortRectifyMap(K, distortion, cv::noArray(), K, image.rgba.size(), CV_32FC1, mapX, mapY);
    Raster out;
    cv::remap(image.rgba, out.rgba, mapX, mapY, cv::INTER_CUBIC, cv::BORDER_CONSTANT, cv::Scalar::all(0.0));
    clampUnit(out.rgba);
    return out;
}

Raster rectify(const Raster& image, const std::array<cv::Point2d, 4>& corners_px, const std::array<double, 2>& size_m,
               double px_per_m) {
    const int width = static_cast<int>(std::lround(size_m[0] * px_per_m));
    const int height = static_cast<int>(std::lround(size_m[1] * px_per_m));
    if (width < 1 || height < 1) throw Error("size_m x px_per_m is below one pixel");
    if (static_cast<double>(width) * height > 400e6) throw Error("the rectified image would exceed 400 megapixels");
    // Output pixel (i, j) shows the facade point ((i + 0.5), (j + 0.5)) / px_per_m: the corners
    // sit half a pixel outside the first and last pixel centres.
    const double w = size_m[0] * px_per_m, h = size_m[1] * px_per_m;
    const std::array<cv::Point2f, 4> target{cv::Point2f(-0.5f, -0.5f), cv::Point2f(static_cast<float>(w - 0.5), -0.5f),
                                            cv::Point2f(static_cast<float>(w - 0.5), static_cast<float>(h - 0.5)),
                                            cv::Point2f(-0.5f, static_cast<float>(h - 0.5))};
    std::array<cv::Point2f, 4> source;
    for (std::size_t i = 0; i < 4; ++i) source[i] = cv::Point2f(static_cast<float>(corners_px[i].x), static_cast<float>(corners_px[i].y));
    // In double precision: getPerspectiveTransform solves in double from the float points.
    cv::Matx33d outToIn = cv::getPerspectiveTransform(target.data(), source.data());
    // A photo pixel per output pixel at the region's centre: where one output pixel covers
    // several, average them first by halving the photo, so the warp samples no finer than it.
    const cv::Vec3d centre = outToIn * cv::Vec3d(w / 2.0, h / 2.0, 1.0);
    const cv::Vec3d right = outToIn * cv::Vec3d(w / 2.0 + 1.0, h / 2.0, 1.0);
    const cv::Vec3d down = outToIn * cv::Vec3d(w / 2.0, h / 2.0 + 1.0, 1.0);
    const cv::Point2d c(centre[0] / centre[2], centre[1] / centre[2]);
    const cv::Point2d dx = cv::Point2d(right[0] / right[2], right[1] / right[2]) - c;
    const cv::Point2d dy = cv::Point2d(down[0] / down[2], down[1] / down[2]) - c;
    const double footprint = std::sqrt(std::abs(dx.x * dy.y - dx.y * dy.x));
    cv::Mat source_image = image.rgba;
    for (double level = footprint; level >= 2.0 && source_image.cols > 1 && source_image.rows > 1; level /= 2.0) {
        cv::Mat half;
        cv::pyrDown(source_image, half);
        source_image = half;
        // Pixel centres at integers: x at one level is (x + 0.5) / 2 - 0.5 at the next.
        outToIn = cv::Matx33d(0.5, 0.0, -0.25, 0.0, 0.5, -0.25, 0.0, 0.0, 1.0) * outToIn;
    }
    Raster out;
    out.px_per_m = px_per_m;
    cv::warpPerspective(source_image, out.rgba, cv::Mat(outToIn), cv::Size(width, height), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP,
                        cv::BORDER_CONSTANT, cv::Scalar::all(0.0));
    clampUnit(out.rgba);
    return out;
}

Raster adjustColour(const Raster& image, const ColourSettings& settings) {
    Raster out{image.rgba.clone(), image.px_per_m};
    std::array<double, 3> gain{1.0, 1.0, 1.0};
    const auto& patch = settings.greyPatch_px;
    if (patch[2] > patch[0] && patch[3] > patch[1]) {
        const cv::Rect rect(patch[0], patch[1], patch[2] - patch[0], patch[3] - patch[1]);
        if ((rect & cv::Rect(0, 0, image.rgba.cols, image.rgba.rows)) != rect)
            throw Error("grey_patch_px lies outside the " + std::to_string(image.rgba.cols) + "x" +
                        std::to_string(image.rgba.rows) + " image");
        // In linear light: a grey surface reflects the same share of each channel.
        std::array<double, 3> mean{};
        for (int y = rect.y; y < rect.y + rect.height; ++y)
            for (int x = rect.x; x < rect.x + rect.width; ++x) {
                const cv::Vec4f& p = image.rgba.at<cv::Vec4f>(y, x);
                for (int c = 0; c < 3; ++c) mean[static_cast<std::size_t>(c)] += srgbToLinear(p[c]);
            }
        const double grey = (mean[0] + mean[1] + mean[2]) / 3.0;
        for (std::size_t c = 0; c < 3; ++c) {
            if (mean[c] <= 0.0) throw Error("grey_patch_px is black in a channel: no white balance from it");
            gain[c] = grey / mean[c];
        }
    }
    const double exponent = 1.0 / settings.gamma;
    out.rgba.forEach<cv::Vec4f>([&](cv::Vec4f& p, const int*) {
        for (int c = 0; c < 3; ++c) {
            double v = p[c];
            if (gain[static_cast<std::size_t>(c)] != 1.0)
                v = linearToSrgb(static_cast<float>(std::min(1.0, srgbToLinear(static_cast<float>(v)) * gain[static_cast<std::size_t>(c)])));
            v = std::clamp((v - 0.5) * settings.contrast + 0.5 + settings.brightness, 0.0, 1.0);
            p[c] = static_cast<float>(std::pow(v, exponent));
        }
    });
    return out;
}

Raster crop(const Raster& image, const cv::Rect& rect_px) {
    if (rect_px.width < 1 || rect_px.height < 1 || (rect_px & cv::Rect(0, 0, image.rgba.cols, image.rgba.rows)) != rect_px) {
        throw Error("the crop " + std::to_string(rect_px.width) + "x" + std::to_string(rect_px.height) + " at (" +
                    std::to_string(rect_px.x) + ", " + std::to_string(rect_px.y) + ") px is not inside the " +
                    std::to_string(image.rgba.cols) + "x" + std::to_string(image.rgba.rows) + " image");
    }
    return {image.rgba(rect_px).clone(), image.px_per_m};
}

std::vector<unsigned char> encodeImage(const Raster& image, const std::filesystem::path& file) {
    std::string extension = file.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool jpeg = extension == ".jpg" || extension == ".jpeg";
    if (!jpeg && extension != ".png") throw Error(file.string(), "expected a .png or .jpg file name");
    cv::Mat bytes8;
    image.rgba.convertTo(bytes8, CV_8U, 255.0);
    double minAlpha = 1.0;
    cv::Mat alpha;
    cv::extractChannel(image.rgba, alpha, 3);
    cv::minMaxLoc(alpha, &minAlpha);
    cv::Mat bgr;
    const bool withAlpha = !jpeg && minAlpha < 1.0;
    cv::cvtColor(bytes8, bgr, withAlpha ? cv::COLOR_RGBA2BGRA : cv::COLOR_RGBA2BGR);
    std::vector<unsigned char> encoded;
    const std::vector<int> parameters = jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 95} : std::vector<int>{};
    if (!cv::imencode(jpeg ? ".jpg" : ".png", bgr, encoded, parameters)) throw Error(file.string(), "cannot encode");
    return encoded;
}

}  // namespace cw::textures::detail

namespace cw::textures {

PhotoPixels loadPhoto(const std::filesystem::path& file) {
    return detail::photoPixelsOf(detail::decodeImage(detail::readBytes(file), file.string()));
}

}  // namespace cw::textures
