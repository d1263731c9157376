// textureModel(): charts (AtlasCharts.h) filled texel by texel from the photos that see them
// (PhotoDepth.h), levelled (ExposureGains.h), blended, and filled where no photo looked
// (PullPushFill.h). Texturing.h says how the views are weighed.

#include <cw/photomodel/Texturing.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include <glm/gtc/quaternion.hpp>

#include <cw/core/Error.h>
#include <cw/core/Srgb.h>

#include "AtlasCharts.h"
#include "ExposureGains.h"
#include "PhotoDepth.h"
#include "PhotoPyramid.h"
#include "PullPushFill.h"
#include "Surfaces.h"

namespace cw::photomodel {
namespace {

using detail::AtlasLayout;
using detail::BlockSurfaces;
using detail::Chart;
using detail::PhotoCamera;

constexpr double kResolutionPower = 4.0;
constexpr double kMinCosine = 0.05;          // grazing views give smears, not texture
constexpr double kBorderFeather = 0.03;      // of the image's longer side
constexpr int kLevellingStride = 3;          // every 3rd texel each way feeds the exposure levelling
constexpr double kLevellingFeather = 0.9;    // only texels both photos see well

/// One photo's view of one texel.
struct View {
    glm::dvec3 linear{0.0};
    double resolution = 0.0;  // photo pixels per metre on the surface
    double feather = 0.0;     // border and occlusion feathering, 0..1
};

struct PhotoInputs {
    std::vector<PhotoCamera> cameras;
    std::vector<detail::PhotoDepth> depths;
    std::vector<detail::PhotoPyramid> pyramids;
};

PhotoCamera cameraOf(const Photo& photo, const PhotoResult& solved) {
    PhotoCamera camera;
    camera.intrinsics = photo.intrinsics;
    if (solved.fx_px > 0.0) camera.intrinsics.fx = solved.fx_px;
    if (solved.fy_px > 0.0) camera.intrinsics.fy = solved.fy_px;
    // The lens as solved (the file's, or refined with --refine-distortion).
    camera.intrinsics.distortion[0] = solved.k1;
    camera.intrinsics.distortion[1] = solved.k2;
    camera.R_camera_world = glm::transpose(glm::mat3_cast(solved.rotation_wxyz));
    camera.centre_m = solved.position_m;
    return camera;
}

std::optional<View> viewOf(const PhotoCamera& camera, const detail::PhotoDepth& depth, const detail::PhotoPyramid& pyramid,
                           const glm::dvec3& point_m, const glm::dvec3& normal, double texel_m) {
    const glm::dvec3 toCamera = camera.centre_m - point_m;
    const double distance_m = glm::length(toCamera);
    const double cosine = glm::dot(normal, toCamera) / distance_m;
    if (cosine < kMinCosine) return std::nullopt;
    const glm::dvec3 p_camera = camera.toCamera(point_m);
    const std::optional<glm::dvec2> pixel = tracking::projectToPixel(camera.intrinsics, p_camera);
    const tracking::CameraIntrinsics& k = camera.intrinsics;
    if (!pixel || pixel->x < 0.0 || pixel->y < 0.0 || pixel->x > k.width - 1.0 || pixel->y > k.height - 1.0) return std::nullopt;
    const double visibility = depth.visibility(p_camera, cosine);
    if (visibility <= 0.0) return std::nullopt;
    const double border_px = std::min({pixel->x, pixel->y, k.width - 1.0 - pixel->x, k.height - 1.0 - pixel->y});
    const double border = std::min(1.0, border_px / (kBorderFeather * std::max(k.width, k.height)));
    const double focal_px = 0.5 * (k.fx + k.fy);
    View view;
    view.resolution = focal_px * cosine / p_camera.z;
    view.feather = visibility * border;
    view.linear = pyramid.linear(*pixel, focal_px * texel_m / p_camera.z);
    return view;
}

/// Every photo's view of the surface point (std::nullopt where it does not see it).
std::vector<std::optional<View>> viewsOf(const PhotoInputs& inputs, const detail::SurfacePoint& point, double texel_m) {
    std::vector<std::optional<View>> views;
    views.reserve(inputs.cameras.size());
    for (std::size_t p = 0; p < inputs.cameras.size(); ++p)
        views.push_back(viewOf(inputs.cameras[p], inputs.depths[p], inputs.pyramids[p], point.point_m, point.normal, texel_m));
    return views;
}

/// The finest texel the photos give: per surface, its best photo's metres per pixel at its centre,
/// the median over the surfaces weighted by their areas.
double photoTexel_m(const std::vector<BlockSurfaces>& surfaces, const std::vector<PhotoCamera>& cameras) {
    std::vector<std::pair<double, double>> texelAndArea;
    const auto add = [&](const glm::dvec3& centre, const glm::dvec3& normal, double area_m2) {
        double best = 0.0;
        for (const PhotoCamera& camera : cameras) {
            const glm::dvec3 toCamera = camera.centre_m - centre;
            const double cosine = glm::dot(normal, toCamera) / glm::length(toCamera);
            const double z = camera.toCamera(centre).z;
            if (cosine > kMinCosine && z > 0.0) best = std::max(best, 0.5 * (camera.intrinsics.fx + camera.intrinsics.fy) * cosine / z);
        }
        if (best > 0.0) texelAndArea.emplace_back(1.0 / best, area_m2);
    };
    for (const BlockSurfaces& block : surfaces) {
        for (const detail::PlanarSurface& s : block.planar) {
            glm::dvec3 centre(0.0), areaVector(0.0);
            for (std::size_t i = 0; i < s.corners_m.size(); ++i) {
                centre += s.corners_m[i];
                areaVector += glm::cross(s.corners_m[i], s.corners_m[(i + 1) % s.corners_m.size()]);
            }
            add(centre / static_cast<double>(s.corners_m.size()), s.normal, 0.5 * glm::length(areaVector));
        }
        if (block.side)
            for (int i = 0; i < 8; ++i) {
                const double a = i * std::numbers::pi / 4.0;
                add(block.side->point(a, 0.5), block.side->normal(a), 1.0);
            }
    }
    if (texelAndArea.empty()) return 0.05;
    std::sort(texelAndArea.begin(), texelAndArea.end());
    double total = 0.0, half = 0.0;
    for (const auto& [texel, area] : texelAndArea) total += area;
    for (const auto& [texel, area] : texelAndArea)
        if ((half += area) >= 0.5 * total) return texel;
    return texelAndArea.back().first;
}

/// The exposure gains, from a sparse grid of every chart's texels.
std::vector<glm::dvec3> levelExposures(const PhotoInputs& inputs, const AtlasLayout& atlas, const std::vector<BlockSurfaces>& surfaces) {
    detail::ExposureGains gains(static_cast<int>(inputs.cameras.size()));
    for (const Chart& chart : atlas.charts)
        for (int y = 0; y < chart.size_px().y; y += kLevellingStride)
            for (int x = 0; x < chart.size_px().x; x += kLevellingStride) {
                const detail::SurfacePoint point = detail::surfacePoint(chart, surfaces[static_cast<std::size_t>(chart.block)], x + 0.5, y + 0.5);
                if (!point.onSurface || point.hidden) continue;
                const std::vector<std::optional<View>> views = viewsOf(inputs, point, atlas.texel_m);
                for (std::size_t i = 0; i < views.size(); ++i)
                    for (std::size_t j = i + 1; j < views.size(); ++j)
                        if (views[i] && views[j] && views[i]->feather >= kLevellingFeather && views[j]->feather >= kLevellingFeather)
                            gains.addPair(static_cast<int>(i), static_cast<int>(j), views[i]->linear, views[j]->linear);
            }
    return gains.solve();
}

/// What blending gives an atlas: linear colours and how seen each texel is.
struct AtlasTexels {
    std::vector<glm::vec3> linear;
    std::vector<float> seen;      // 1 where a photo saw the texel, else 0
    std::vector<double> weightOfPhoto;
};

void blendChart(const PhotoInputs& inputs, const AtlasLayout& atlas, const Chart& chart, const BlockSurfaces& block,
                const std::vector<glm::dvec3>& gains, AtlasTexels& texels) {
    for (int y = 0; y < chart.size_px().y; ++y)
        for (int x = 0; x < chart.size_px().x; ++x) {
            const detail::SurfacePoint point = detail::surfacePoint(chart, block, x + 0.5, y + 0.5);
            if (!point.onSurface || point.hidden) continue;
            const std::vector<std::optional<View>> views = viewsOf(inputs, point, atlas.texel_m);
            double best = 0.0;
            for (const std::optional<View>& v : views)
                if (v) best = std::max(best, v->resolution);
            glm::dvec3 sum(0.0);
            double weightSum = 0.0;
            std::vector<double> weights(views.size(), 0.0);
            for (std::size_t p = 0; p < views.size(); ++p) {
                if (!views[p]) continue;
                weights[p] = views[p]->feather * std::pow(views[p]->resolution / best, kResolutionPower);
                sum += weights[p] * gains[p] * views[p]->linear;
                weightSum += weights[p];
            }
            if (weightSum <= 0.0) continue;
            const std::size_t index = static_cast<std::size_t>(chart.origin_px.y + y) * atlas.width_px + chart.origin_px.x + x;
            texels.linear[index] = glm::vec3(sum / weightSum);
            texels.seen[index] = 1.0f;
            for (std::size_t p = 0; p < views.size(); ++p) texels.weightOfPhoto[p] += weights[p] / weightSum;
        }
}

/// Fills the chart's unseen texels and gutter from its seen ones; a round side's gutters then
/// continue it across its seam. `fallback`: the colour of a chart no photo saw.
void fillChart(const Chart& chart, const glm::vec3& fallback, const AtlasLayout& atlas, AtlasTexels& texels) {
    const glm::ivec2 size = chart.size_px();
    std::vector<glm::vec3> colour(static_cast<std::size_t>(size.x) * size.y, fallback);
    std::vector<float> weight(colour.size(), 0.0f);
    const auto atlasIndex = [&](int x, int y) {
        return static_cast<std::size_t>(chart.origin_px.y + y) * atlas.width_px + chart.origin_px.x + x;
    };
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x)
            if (texels.seen[atlasIndex(x, y)] > 0.0f) {
                colour[static_cast<std::size_t>(y) * size.x + x] = texels.linear[atlasIndex(x, y)];
                weight[static_cast<std::size_t>(y) * size.x + x] = 1.0f;
            }
    detail::pullPushFill(colour, weight, size.x, size.y);
    if (chart.surface < 0) {
        const int g = detail::kGutter_px, n = chart.interior_px.x;
        for (int y = 0; y < size.y; ++y)
            for (int i = 0; i < g; ++i) {
                colour[static_cast<std::size_t>(y) * size.x + i] = colour[static_cast<std::size_t>(y) * size.x + g + n - g + i];
                colour[static_cast<std::size_t>(y) * size.x + g + n + i] = colour[static_cast<std::size_t>(y) * size.x + g + i];
            }
    }
    for (int y = 0; y < size.y; ++y)
        for (int x = 0; x < size.x; ++x) texels.linear[atlasIndex(x, y)] = colour[static_cast<std::size_t>(y) * size.x + x];
}

/// The meshes with their atlas coordinates, block by block, surfaces in the order of the charts.
std::vector<ModelMesh> texturedMeshes(const std::vector<BlockSurfaces>& surfaces, const AtlasLayout& atlas) {
    std::vector<ModelMesh> meshes(surfaces.size());
    for (const Chart& chart : atlas.charts) {
        const BlockSurfaces& block = surfaces[static_cast<std::size_t>(chart.block)];
        ModelMesh& mesh = meshes[static_cast<std::size_t>(chart.block)];
        if (chart.surface < 0)
            detail::appendRoundSide(mesh, *block.side, [&](double angle, double t) { return detail::roundUv(chart, atlas, angle, t); });
        else
            detail::appendPlanar(mesh, block.planar[static_cast<std::size_t>(chart.surface)],
                                 [&](const glm::dvec3& p) { return detail::planarUv(chart, atlas, p); });
    }
    return meshes;
}

std::vector<ModelMesh> plainMeshes(const std::vector<BlockSurfaces>& surfaces) {
    std::vector<ModelMesh> meshes(surfaces.size());
    for (std::size_t b = 0; b < surfaces.size(); ++b) {
        for (const detail::PlanarSurface& s : surfaces[b].planar) detail::appendPlanar(meshes[b], s);
        if (surfaces[b].side) detail::appendRoundSide(meshes[b], *surfaces[b].side);
    }
    return meshes;
}

/// Per block, the mean linear colour of its seen texels (the fallback of its unseen charts), and
/// the share of its surface's texels that were seen (a child's base, inside the model, left out).
void summariseBlocks(const AtlasLayout& atlas, const std::vector<BlockSurfaces>& surfaces, const AtlasTexels& texels,
                     std::vector<glm::vec3>& meanOfBlock, std::vector<double>& seenOfBlock) {
    std::vector<glm::dvec3> sum(surfaces.size(), glm::dvec3(0.0));
    std::vector<double> seen(surfaces.size(), 0.0), total(surfaces.size(), 0.0);
    for (const Chart& chart : atlas.charts) {
        const auto b = static_cast<std::size_t>(chart.block);
        for (int y = 0; y < chart.size_px().y; ++y)
            for (int x = 0; x < chart.size_px().x; ++x) {
                const detail::SurfacePoint point = detail::surfacePoint(chart, surfaces[b], x + 0.5, y + 0.5);
                if (!point.onSurface || point.hidden) continue;
                const std::size_t index = static_cast<std::size_t>(chart.origin_px.y + y) * atlas.width_px + chart.origin_px.x + x;
                total[b] += 1.0;
                if (texels.seen[index] <= 0.0f) continue;
                seen[b] += 1.0;
                sum[b] += glm::dvec3(texels.linear[index]);
            }
    }
    glm::dvec3 all(0.0);
    double allSeen = 0.0;
    for (std::size_t b = 0; b < surfaces.size(); ++b) {
        all += sum[b];
        allSeen += seen[b];
    }
    const glm::vec3 grey(srgbToLinear(0.5f));
    meanOfBlock.assign(surfaces.size(), allSeen > 0.0 ? glm::vec3(all / allSeen) : grey);
    seenOfBlock.assign(surfaces.size(), 0.0);
    for (std::size_t b = 0; b < surfaces.size(); ++b) {
        if (seen[b] > 0.0) meanOfBlock[b] = glm::vec3(sum[b] / seen[b]);
        seenOfBlock[b] = total[b] > 0.0 ? seen[b] / total[b] : 0.0;
    }
}

}  // namespace

TexturedModel textureModel(const Project& project, const ModelSolution& solution, std::span<const textures::PhotoPixels> photos,
                           const TexturingOptions& options) {
    if (photos.size() != project.photos.size() || solution.photos.size() != project.photos.size())
        throw Error(project.source.string(), "texturing needs every photo of the project, solved");
    const std::vector<BlockSurfaces> surfaces = detail::modelSurfaces(project, solution.params, options.roundSegments);
    const std::vector<ModelMesh> untextured = plainMeshes(surfaces);
    PhotoInputs inputs;
    for (std::size_t p = 0; p < photos.size(); ++p) {
        const Photo& photo = project.photos[p];
        if (photos[p].width_px != photo.intrinsics.width || photos[p].height_px != photo.intrinsics.height)
            throw Error(project.source.string(), "photo '" + photo.id + "' (" + photo.image.string() + ") is " +
                                                     std::to_string(photos[p].width_px) + "x" + std::to_string(photos[p].height_px) +
                                                     " px but its camera " + photo.camera.string() + " is " +
                                                     std::to_string(photo.intrinsics.width) + "x" + std::to_string(photo.intrinsics.height));
        inputs.cameras.push_back(cameraOf(photo, solution.photos[p]));
        inputs.depths.emplace_back(inputs.cameras.back(), untextured);
        inputs.pyramids.emplace_back(photos[p]);
    }
    const double texel_m = options.texelSize_m > 0.0 ? options.texelSize_m : photoTexel_m(surfaces, inputs.cameras);
    const AtlasLayout atlas = detail::layoutAtlas(surfaces, texel_m, options.maxAtlas_px);
    const std::vector<glm::dvec3> gains = levelExposures(inputs, atlas, surfaces);

    const std::size_t texelCount = static_cast<std::size_t>(atlas.width_px) * atlas.height_px;
    AtlasTexels texels{std::vector<glm::vec3>(texelCount, glm::vec3(0.0f)), std::vector<float>(texelCount, 0.0f),
                       std::vector<double>(photos.size(), 0.0)};
    for (const Chart& chart : atlas.charts)
        blendChart(inputs, atlas, chart, surfaces[static_cast<std::size_t>(chart.block)], gains, texels);

    TexturedModel result;
    std::vector<glm::vec3> meanOfBlock;
    summariseBlocks(atlas, surfaces, texels, meanOfBlock, result.blockSeen);
    result.seen.resize(texelCount);
    for (std::size_t i = 0; i < texelCount; ++i) result.seen[i] = texels.seen[i] > 0.0f ? 255 : 0;
    for (const Chart& chart : atlas.charts) fillChart(chart, meanOfBlock[static_cast<std::size_t>(chart.block)], atlas, texels);

    result.atlasWidth_px = atlas.width_px;
    result.atlasHeight_px = atlas.height_px;
    result.atlasRgba.assign(texelCount * 4, 255);
    for (std::size_t i = 0; i < texelCount; ++i)
        for (std::size_t c = 0; c < 3; ++c)
            result.atlasRgba[i * 4 + c] = static_cast<std::uint8_t>(std::lround(linearToSrgb(texels.linear[i][static_cast<glm::length_t>(c)]) * 255.0f));
    result.texelSize_m = atlas.texel_m;
    result.meshes = texturedMeshes(surfaces, atlas);
    double totalWeight = 0.0;
    for (double w : texels.weightOfPhoto) totalWeight += w;
    for (std::size_t p = 0; p < photos.size(); ++p)
        result.photos.push_back({project.photos[p].id, gains[p], totalWeight > 0.0 ? texels.weightOfPhoto[p] / totalWeight : 0.0});
    return result;
}

}  // namespace cw::photomodel
