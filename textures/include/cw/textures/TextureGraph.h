#pragma once
/// \file
/// Photos of facades into textures and materials (seed 001 §3) as an acyclic processing graph:
///
///     { "nodes": [
///         { "id": "a",   "op": "load",      "file": "photo_a.jpg" },
///         { "id": "a_u", "op": "undistort", "input": "a", "camera": "camera.json" },
///         { "id": "a_r", "op": "rectify",   "input": "a_u", "corners_px": [[412, 180], [1630, 240], [1602, 1390], [398, 1310]],
///           "size_m": [12.0, 9.0], "px_per_m": 100 },
///         { "id": "c",   "op": "colour",    "input": "a_r", "brightness": 0.0, "contrast": 1.0, "gamma": 1.0 },
///         { "id": "s",   "op": "save",      "input": "c", "file": "facade.png" },
///         { "id": "n",   "op": "derive",    "input": "c", "map": "normal" },
///         { "id": "mat", "op": "material",  "input": "c", "normal": "n", "library": "lib",
///           "name": "town_hall_front", "category": "wall", "size_m": [12.0, 9.0] } ] }
///
/// Ops and their settings (paths in the graph are relative to its folder, outputs to the output folder):
/// - `load` `file`: a photo or image (JPEG: turned upright by its EXIF orientation; PNG may carry alpha).
/// - `undistort` `input`, `camera`: the camera.json of `calibrate camera` (OpenCV's k1 k2 p1 p2 k3); the
///   result is what the same camera takes without distortion: same size, same fx, fy, cx, cy, so points
///   picked on it are pinhole projections with the camera's matrix. A camera calibrated at another
///   size of the same aspect is scaled to the image.
/// - `rectify` `input`, `corners_px` (the region's upper-left, upper-right, lower-right, lower-left
///   corners in the input's pixels, pixel centres at integers, origin the top-left pixel), `size_m`,
///   `px_per_m`: a round(w·px_per_m) × round(h·px_per_m) image whose pixel (i, j) shows the point
///   ((i + 0.5)/px_per_m, (j + 0.5)/px_per_m) metres right of and below the upper-left corner.
///   Outside the photo it is transparent.
/// - `merge` `inputs` (two or more rectified views of the same region, the same size), optionally
///   `masks` (one file or null per input; white marks an occluder by hand): registered onto the
///   first view (ECC, a homography, sub-pixel), matched in exposure, and blended so that each region
///   comes from the views that show the facade rather than an occluder (with three or more, the
///   per-pixel median's consensus; with two, the view that continues the facade around the region).
/// - `colour` `input`, `brightness` (added, 0), `contrast` (about mid-grey, 1), `gamma` (1), and
///   optionally `grey_patch_px` [x0, y0, x1, y1]: that patch is made neutral grey (white balance).
/// - `crop` `input`, `rect_m` [x, y, w, h] on a rectified image, or `rect_px` [x, y, w, h].
/// - `tile` `input`, optionally `overlap_m` (a rectified input) or `overlap_px` (default an eighth of
///   the smaller side): seamless for repeats. The last columns and rows are laid over the first
///   ones and cut along the seam of least difference, so the result is smaller by the overlap.
/// - `derive` `input` (an albedo), `map` ("normal": tangent space, OpenGL's +Y up; "orm": glTF's
///   occlusion, roughness, metalness), optionally `relief_m` (0.01: the depth of joints and
///   recesses), `feature_m` (0.25: the largest relief feature), `roughness` ([0.55, 0.95]: of the
///   smoothest and the most textured parts), `px_per_m` (for an input that is not rectified): for
///   photos with no better maps, from the albedo's height cues (darker is deeper).
/// - `save` `input`, `file` (.png or .jpg).
/// - `material` `input` (the albedo), `library` (a folder), `name`, `category` (wall, ground_window,
///   upper_window, door, roof, glass), optionally `size_m` (default: the rectified image's own size),
///   `tint`, `normal` and `orm` (node ids of those maps): writes `<library>/<name>.png` (and
///   `<name>_normal.png`, `<name>_orm.png`) and adds or replaces the entry in `<library>/library.json`
///   (a new library gets a style of it).
///
/// Every node's result is a pure function of its inputs and settings at full resolution, cached by
/// a hash of both: a re-run recomputes only the nodes whose inputs or settings changed.

#include <filesystem>
#include <string>
#include <vector>

namespace cw::textures {

struct TextureGraphOptions {
    /// Where `save` and `material` write; empty: the graph's folder.
    std::filesystem::path outDir;
    /// Where node results are kept between runs; empty: `<outDir>/.citywall-texture-cache`.
    std::filesystem::path cacheDir;
};

struct TextureNodeRun {
    std::string id;
    std::string op;
    bool cached = false;   ///< taken from the cache (or, for outputs, already written as they are)
    double seconds = 0.0;  ///< computing it (or reading it from the cache)
    int width_px = 0, height_px = 0;
    /// A merge computed this run: per view after the first, the correlation of its registration
    /// onto the first (ECC's on the reduced, blurred copies registration runs on, 1: identical;
    /// sunlight that moved between the photos and the relief of a real facade, which no
    /// homography fits, lower it), and per view the exposure gain that matched it.
    std::vector<double> registrationCorrelation, exposureGain;
};

struct TextureGraphRun {
    std::vector<TextureNodeRun> nodes;           ///< in the order they ran
    std::vector<std::filesystem::path> written;  ///< files written (unchanged ones are not)
};

/// Runs the graph in `graphFile`. \throws cw::Error, one line naming the file and the node ("graph.json:
/// node 'a_r' (rectify): corners_px must be four [x, y] pairs"), for a malformed graph (not JSON, a
/// duplicate or missing id, an unknown op or setting, a missing input, a cycle) before anything
/// runs, and for a failing op; outputs are written together at the end, each atomically and the
/// libraries last, so a failing or interrupted run leaves every output as it was.
TextureGraphRun runTextureGraph(const std::filesystem::path& graphFile, const TextureGraphOptions& options = {});

}  // namespace cw::textures
