#pragma once
/// \file
/// Dynamic landmark highlighting (seed 000 §5): the distance-dependent scale of each dynamic
/// landmark, and the displacement that keeps the enlarged landmarks from intersecting each other.
/// CPU only; the renderer uploads LandmarkLayout::instances() as a uniform block each frame.
///
///     LandmarkLayout layout(scene->dynamicLandmarks());
///     layout.settle(eye_city_m);                       // first frame: no easing in
///     while (running) {
///         layout.update(eye_city_m, frameDt_s);        // every frame
///         upload(layout.instances());
///     }

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cw/scene/SceneFile.h>

namespace cw::render {

/// The exaggeration factor of a landmark seen from distance d_m (seed 000 §5.1), all in metres.
/// 1 for d_m <= dStart_m and d_m >= dEnd_m; in between the quadratic with s(dStart) = 1,
/// s'(dStart) = 1 / dStart (the depicted size s / d stays constant when leaving dStart) and
/// s(dEnd) = 1. Its maximum, 1 + (dEnd - dStart) / (4 dStart), is at the interval's middle.
/// Degenerate input (dEnd_m <= dStart_m, dStart_m <= 0, anything non-finite) gives 1.
double landmarkScale(double d_m, double dStart_m, double dEnd_m) noexcept;

/// One dynamic landmark as the shaders see it this frame: 32 bytes, laid out so that an array of
/// them is also a valid std140 array of
///     struct { vec2 offset_m; float scale; float radius_m; vec2 clipCentre_m; uint featureId; float distance_m; };
/// A landmark vertex p (city frame) is drawn at centre + offset + scale * (p - centre), where centre
/// is scene::SceneDynamicLandmark::centre_m; block cells are clipped against the circle
/// (clipCentre_m, radius_m) in the ground plane (seed 000 §5.2).
struct LandmarkInstance {
    float offset_m[2];       ///< displacement in the city frame's xy plane (x east, y north)
    float scale;             ///< landmarkScale() of distance_m; 1 outside the landmark's interval
    float radius_m;          ///< enlarged footprint radius: scene::SceneDynamicLandmark::radius_m * scale
    float clipCentre_m[2];   ///< centre xy + offset_m: the centre of the clip zone circle
    std::uint32_t featureId; ///< scene::SceneDynamicLandmark::featureId
    float distance_m;        ///< eye to the landmark's (undisplaced) base centre, 3D
};
static_assert(sizeof(LandmarkInstance) == 32);

/// Tuning of LandmarkLayout; the defaults suit city-scale landmarks (radii of tens of metres).
struct LandmarkLayoutSettings {
    /// Gap kept between two enlarged footprint circles, metres.
    double margin_m = 2.0;
    /// Time constant of the critically damped spring that moves the displayed offsets towards the
    /// solved ones, seconds: after a sudden change the offsets are 26 % of the way after one time
    /// constant, 90 % after four. Also the time constant with which displacement that is no longer
    /// needed relaxes. 0 makes update() as immediate as settle().
    double timeConstant_s = 0.25;
    /// Limit of the radial expansion factor of one overlapping group (see LandmarkLayout): beyond
    /// it, a group that needs more (nearly coincident centres) is left to the pairwise step.
    double maxExpansion = 3.0;
    /// Gauss-Seidel sweeps of the pairwise step per solve.
    int maxIterations = 100;
};

/// Scales and displaces a scene's dynamic landmarks per frame (seed 000 §5, with the flaws of
/// §6.2 fixed). Each update():
///  1. d = |eye - centre| (3D, to the base centre as baked, not to the displaced one, so that the
///     displacement never feeds back into the scale), s = landmarkScale(d, dStart, dEnd), and the
///     enlarged radius radius * s.
///  2. Solves the target offsets: groups of landmarks whose enlarged circles overlap (connected
///     components of the overlap graph) are first expanded uniformly about their centroid by the
///     smallest factor that separates every pair in the group. A uniform expansion is a similarity,
///     so it keeps every angle between the landmarks of a group, where the paper's pairwise pushes
///     distort them when many collide. What is left (groups pushed into each other, coincident
///     centres, the maxExpansion limit) is resolved by pairwise pushes along the line between the
///     two centres, each landmark moving half, iterated until no overlap or maxIterations. The
///     pairwise part is warm-started from the previous frame's (relaxed) correction, so the solver
///     keeps choosing the nearby solution instead of flipping between equally good ones.
///  3. Moves the displayed offsets towards the target with a critically damped spring, integrated
///     exactly over dt, so it is frame-rate independent and the offsets (and their velocity) never
///     jump, even when the eye jumps; displacement relaxes back to zero when no longer needed.
/// Because of 3, the displayed circles may overlap for a few time constants after a sudden change;
/// settle() jumps straight to the solved layout.
/// Not thread-safe; neither needs a GL context.
class LandmarkLayout {
public:
    /// Copies the landmark table; instances() follow its order. Radii that are negative or not
    /// finite count as 0.
    explicit LandmarkLayout(std::span<const scene::SceneDynamicLandmark> landmarks,
                            const LandmarkLayoutSettings& settings = {});

    /// Advances one frame: eye in the city frame (metres), dt_s the time since the previous frame.
    /// A non-finite eye leaves the layout unchanged; dt_s <= 0 (or not finite) updates the scales
    /// and the target but does not move the offsets.
    void update(const glm::dvec3& eye_city_m, double dt_s) noexcept;

    /// Solves the layout for eye from scratch (no warm start) and shows it at once, at rest: for
    /// the first frame, after a teleport that should not ease in, and for tests.
    void settle(const glm::dvec3& eye_city_m) noexcept;

    /// This frame's landmarks, in the order of the table given to the constructor.
    std::span<const LandmarkInstance> instances() const noexcept { return m_instances; }

    /// The offsets the spring is moving towards (city frame xy, metres), in instances() order.
    std::span<const glm::dvec2> targetOffsets() const noexcept { return m_target_m; }

    std::size_t size() const noexcept { return m_instances.size(); }

private:
    struct Source {
        std::uint32_t featureId;
        glm::dvec3 centre_m;
        double radius_m;
        double dStart_m;
        double dEnd_m;
    };

    void computeScales(const glm::dvec3& eye_city_m) noexcept;
    void solveTarget(double relax) noexcept;
    void publish() noexcept;

    LandmarkLayoutSettings m_settings;
    std::vector<Source> m_sources;
    std::vector<double> m_scale;
    std::vector<double> m_distance_m;
    std::vector<double> m_radius_m;        // enlarged
    std::vector<glm::dvec2> m_target_m;      // solved offsets
    std::vector<glm::dvec2> m_correction_m;  // pairwise part of the target, kept for the warm start
    std::vector<glm::dvec2> m_offset_m;      // displayed offsets (spring position)
    std::vector<glm::dvec2> m_velocity_mps;  // spring velocity
    std::vector<LandmarkInstance> m_instances;
    // Scratch of solveTarget(), kept so that a frame allocates nothing.
    std::vector<glm::dvec2> m_expanded_m;
    std::vector<glm::dvec2> m_position_m;
    std::vector<std::size_t> m_component;
    std::vector<std::size_t> m_members;
};

/// The dynamic landmark a ray (city frame, metres) meets first as it is drawn this frame: an upright
/// cylinder about its displaced centre, of its enlarged radius and height (what a pointer is over),
/// or nullopt. `instances` follow `landmarks` (LandmarkLayout::instances()); without them (LOA 0,
/// where nothing is enlarged) the table's own sizes count. Rays from inside a cylinder hit it.
std::optional<std::size_t> landmarkOnRay(const glm::dvec3& origin_city_m, const glm::dvec3& direction_city,
                                         std::span<const scene::SceneDynamicLandmark> landmarks,
                                         std::span<const LandmarkInstance> instances) noexcept;

}  // namespace cw::render
