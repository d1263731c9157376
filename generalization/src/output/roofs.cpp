// The roof rule of roofs.h, and the meshes of roofed buildings (roofedPrism() of bake.h).

#include <cw/generalization/bake.h>
#include <cw/generalization/polygon.h>
#include <cw/generalization/roofs.h>

#include "FootprintNeighbours.h"
#include "output/StreetIndex.h"
#include "geometry/UniformGrid.h"
#include "geometry/convexHull.h"
#include "geometry/distance.h"
#include "geometry/newellNormal.h"
#include "geometry/predicates.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>

#include <glm/geometric.hpp>

namespace cw::generalization {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// Andrew's monotone chain over the ring's vertices, counter-clockwise, without collinear points.
std::vector<Point2> convexHull(const Ring& ring) {
    return geometry::convexHull(
        ring, [](Point2 a, Point2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); },
        [](Point2 o, Point2 a, Point2 b) { return geometry::orientation(o, a, b); });
}

struct Rectangle {
    Point2 centre{0.0};
    Point2 axis{1.0, 0.0};  ///< along the longer side
    double length_m = 0.0;  ///< longer side
    double width_m = 0.0;   ///< shorter side
};

// The minimum-area rectangle has a side on a hull edge (Freeman & Shapira); footprints have few
// hull vertices, so trying every edge is cheaper than rotating calipers' bookkeeping.
std::optional<Rectangle> minimumAreaRectangle(const Ring& ring) {
    const std::vector<Point2> hull = convexHull(ring);
    if (hull.size() < 3) return std::nullopt;
    std::optional<Rectangle> best;
    double bestArea = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < hull.size(); ++i) {
        const Point2 edge = hull[(i + 1) % hull.size()] - hull[i];
        const double length = glm::length(edge);
        if (!(length > 0.0)) continue;
        const Point2 u = edge / length, v(-u.y, u.x);
        double minU = std::numeric_limits<double>::max(), maxU = std::numeric_limits<double>::lowest();
        double minV = minU, maxV = maxU;
        for (const Point2& p : hull) {
            const double pu = glm::dot(p - hull[i], u), pv = glm::dot(p - hull[i], v);
            minU = std::min(minU, pu), maxU = std::max(maxU, pu);
            minV = std::min(minV, pv), maxV = std::max(maxV, pv);
        }
        const double area = (maxU - minU) * (maxV - minV);
        if (!(area < bestArea - 1e-9)) continue;
        bestArea = area;
        Rectangle rectangle;
        rectangle.centre = hull[i] + 0.5 * (minU + maxU) * u + 0.5 * (minV + maxV) * v;
        const bool uLonger = maxU - minU >= maxV - minV;
        rectangle.axis = uLonger ? u : v;
        rectangle.length_m = uLonger ? maxU - minU : maxV - minV;
        rectangle.width_m = uLonger ? maxV - minV : maxU - minU;
        // One sign for an axis (it is a line direction): the ridges of neighbours compare alike.
        if (rectangle.axis.x < 0.0 || (rectangle.axis.x == 0.0 && rectangle.axis.y < 0.0)) rectangle.axis = -rectangle.axis;
        best = rectangle;
    }
    return best;
}

// The angle between two line directions, in [0, 90] degrees.
double lineAngle_deg(Point2 a, Point2 b) { return std::acos(std::min(1.0, std::abs(glm::dot(a, b)))) / kDegree; }

constexpr std::uint32_t kNoStreet = std::numeric_limits<std::uint32_t>::max();

// What the rule decides per building before the neighbours vote.
struct Candidate {
    Rectangle rectangle;
    bool pitched = false;
    bool hipped = false;
    bool alongLength = true;  ///< ridge along the rectangle's longer side
    std::uint32_t street = kNoStreet;
};

Point2 ridgeOf(const Candidate& c) {
    return c.alongLength ? c.rectangle.axis : Point2(-c.rectangle.axis.y, c.rectangle.axis.x);
}

// The ridge may turn across the longer side only where the span (then the longer side) stays small.
bool canTurn(const Candidate& c, const RoofRules& rules) { return c.rectangle.length_m <= rules.maxSpan_m; }

Candidate decide(const Building& building, const StreetIndex& streets, const RoofRules& rules) {
    Candidate c;
    if (building.cadModel >= 0 || !building.footprint.holes.empty() || building.footprint.outer.size() < 3) return c;
    const std::optional<Rectangle> rectangle = minimumAreaRectangle(building.footprint.outer);
    if (!rectangle) return c;
    c.rectangle = *rectangle;
    const Rectangle& r = c.rectangle;
    const double rectangleArea = r.length_m * r.width_m;
    if (!(rectangleArea > 0.0) || area_m2(building.footprint) < rules.minRectangularity * rectangleArea) return c;
    if (r.width_m < rules.minSpan_m || r.width_m > rules.maxSpan_m || r.length_m > rules.maxLength_m ||
        r.length_m > rules.maxAspect * r.width_m) {
        return c;
    }
    if (!(building.height_m > 0.0) || building.height_m > rules.maxEaves_m) return c;
    c.pitched = true;
    c.hipped = r.length_m <= rules.hippedMaxAspect * r.width_m;

    const std::vector<StreetIndex::Near> near = streets.near(r.centre, rules.streetDistance_m);
    if (near.empty()) return c;
    const StreetSegment& nearest = *near.front().segment;
    c.street = nearest.street;
    const Point2 street = glm::normalize(nearest.b - nearest.a);
    const Point2 across(-r.axis.y, r.axis.x);
    if (std::abs(glm::dot(across, street)) > std::abs(glm::dot(r.axis, street)) && canTurn(c, rules)) c.alongLength = false;
    if (rules.hipCorners) {
        for (const StreetIndex::Near& other : near) {
            const Point2 direction = glm::normalize(other.segment->b - other.segment->a);
            if (other.segment->street != nearest.street && lineAngle_deg(direction, street) > rules.cornerAngle_deg) {
                c.hipped = true;
                break;
            }
        }
    }
    if (c.hipped) c.alongLength = true;  // see chooseRoofs()
    return c;
}

}  // namespace

std::vector<Roof> chooseRoofs(const CityModel& city, const RoofRules& rules) {
    return chooseRoofs(city, rules, std::vector<bool>(city.buildings.size(), true));
}

std::vector<Roof> chooseRoofs(const CityModel& city, const RoofRules& rules, const std::vector<bool>& wanted) {
    const std::size_t count = city.buildings.size();
    std::vector<Roof> roofs(count);
    if (rules.style == RoofStyle::None) return roofs;
    const auto isWanted = [&](std::size_t i) { return i < wanted.size() && wanted[i]; };
    // The wanted buildings' neighbours take part in the vote, so decide them too.
    const std::vector<bool> involved = withPossibleNeighbours(city.buildings, wanted, rules.neighbourGap_m);
    const StreetIndex streets(city.roads);
    std::vector<Candidate> candidates(count);
    std::vector<bool> pitched(count, false);
    for (std::size_t i = 0; i < count; ++i) {
        if (!involved[i]) continue;
        candidates[i] = decide(city.buildings[i], streets, rules);
        pitched[i] = candidates[i].pitched;
    }

    // Neighbours vote on the decisions before the vote (one pass), so the order does not matter.
    const std::vector<std::vector<std::uint32_t>> neighbours =
        neighbouringFootprints(city.buildings, pitched, rules.neighbourGap_m);
    std::vector<bool> alongLength(count);
    for (std::size_t i = 0; i < count; ++i) {
        const Candidate& c = candidates[i];
        alongLength[i] = c.alongLength;
        if (!isWanted(i) || !c.pitched || c.hipped) continue;
        const Point2 ridge = ridgeOf(c), other(-ridge.y, ridge.x);
        // The building's own street counts as one vote for its ridge, so that of two neighbours
        // that disagree neither turns (they would swap), while a house between two agreeing
        // neighbours follows them. A house without a street follows its neighbours that have one.
        int forRidge = c.street == kNoStreet ? 0 : 1, forOther = 0;
        for (const std::uint32_t j : neighbours[i]) {
            const std::uint32_t theirStreet = candidates[j].street;
            if (c.street == kNoStreet ? theirStreet == kNoStreet : theirStreet != c.street) continue;
            const Point2 theirs = ridgeOf(candidates[j]);
            if (lineAngle_deg(ridge, theirs) <= rules.alignAngle_deg) ++forRidge;
            else if (lineAngle_deg(other, theirs) <= rules.alignAngle_deg) ++forOther;
        }
        const bool turn = forOther > forRidge && (c.alongLength ? canTurn(c, rules) : true);
        if (turn) alongLength[i] = !c.alongLength;
    }

    const double slope = std::tan(rules.pitch_deg * kDegree);
    for (std::size_t i = 0; i < count; ++i) {
        const Candidate& c = candidates[i];
        if (!isWanted(i) || !c.pitched) continue;
        const Building& building = city.buildings[i];
        Roof& roof = roofs[i];
        roof.centre = c.rectangle.centre;
        // A hipped roof's ridge runs along the longer side whatever the street: its four faces
        // slope alike, so only the short ridge's direction changes, and across it would not fit.
        const bool along = alongLength[i];
        roof.kind = c.hipped ? RoofKind::Hipped : RoofKind::Gabled;
        roof.ridgeDirection = along ? c.rectangle.axis : Point2(-c.rectangle.axis.y, c.rectangle.axis.x);
        roof.length_m = along ? c.rectangle.length_m : c.rectangle.width_m;
        roof.span_m = along ? c.rectangle.width_m : c.rectangle.length_m;
        double rise_m = 0.5 * roof.span_m * slope;
        if (building.heightSource == HeightSource::Measured || building.heightSource == HeightSource::CityGml) {
            rise_m = std::min(rise_m, rules.maxMeasuredRoofShare * building.height_m);
            roof.ridgeZ_m = building.baseZ_m + building.height_m;
            roof.eavesZ_m = roof.ridgeZ_m - rise_m;
        } else {
            roof.eavesZ_m = building.baseZ_m + building.height_m;
            roof.ridgeZ_m = roof.eavesZ_m + rise_m;
        }
        if (!(rise_m > 0.0)) roof.kind = RoofKind::Flat;
    }
    return roofs;
}

namespace {

// A convex planar face, counter-clockwise seen from outside, fanned into triangles with its own
// vertices (flat shading). Repeated corners (a hipped roof's ridge of length 0) are dropped.
void appendFace(TriangleMesh& mesh, std::initializer_list<glm::dvec3> corners) {
    std::array<glm::vec3, 6> points{};
    std::size_t n = 0;
    for (const glm::dvec3& corner : corners) {
        const glm::vec3 point(corner);
        if (n > 0 && point == points[n - 1]) continue;
        points[n++] = point;
    }
    while (n > 1 && points[n - 1] == points[0]) --n;
    if (n < 3) return;
    const glm::dvec3 normal = geometry::newellNormal(std::span<const glm::vec3>(points.data(), n));
    if (!(glm::length(normal) > 0.0)) return;
    const glm::vec3 unit(glm::normalize(normal));
    const auto first = static_cast<std::uint32_t>(mesh.positions_m.size());
    for (std::size_t i = 0; i < n; ++i) {
        mesh.positions_m.push_back(points[i]);
        mesh.normals.push_back(unit);
    }
    for (std::uint32_t i = 1; i + 1 < n; ++i) {
        mesh.indices.push_back(first);
        mesh.indices.push_back(first + i);
        mesh.indices.push_back(first + i + 1);
    }
}

}  // namespace

TriangleMesh roofedPrism(const Roof& roof, double baseZ_m, Floor floor) {
    TriangleMesh mesh;
    if (roof.kind == RoofKind::Flat || !(roof.eavesZ_m > baseZ_m) || !(roof.ridgeZ_m > roof.eavesZ_m) ||
        !(roof.length_m > 0.0) || !(roof.span_m > 0.0)) {
        return mesh;
    }
    const glm::dvec2 r = glm::normalize(roof.ridgeDirection), n(-r.y, r.x);
    const glm::dvec2 halfL = 0.5 * roof.length_m * r, halfS = 0.5 * roof.span_m * n;
    // Counter-clockwise from +z: p0 -> p1 runs along the ridge on the -n side.
    const std::array<glm::dvec2, 4> p{roof.centre - halfL - halfS, roof.centre + halfL - halfS,
                                      roof.centre + halfL + halfS, roof.centre - halfL + halfS};
    const auto at = [](glm::dvec2 q, double z) { return glm::dvec3(q, z); };
    const double base = baseZ_m, eaves = roof.eavesZ_m, top = roof.ridgeZ_m;
    // A hip is inset by half the span, so the ends slope like the sides; a square gives a pyramid.
    double ridgeHalf = 0.5 * roof.length_m;
    if (roof.kind == RoofKind::Hipped) ridgeHalf = std::max(0.0, ridgeHalf - 0.5 * roof.span_m);
    if (ridgeHalf < 0.005) ridgeHalf = 0.0;
    const glm::dvec3 r0 = at(roof.centre - ridgeHalf * r, top), r1 = at(roof.centre + ridgeHalf * r, top);

    mesh.positions_m.reserve(24);
    mesh.normals.reserve(24);
    mesh.indices.reserve(48);
    // The long walls up to the eaves; the ends carry the gables (gabled) or stop at the eaves (hipped).
    appendFace(mesh, {at(p[0], base), at(p[1], base), at(p[1], eaves), at(p[0], eaves)});
    appendFace(mesh, {at(p[2], base), at(p[3], base), at(p[3], eaves), at(p[2], eaves)});
    if (roof.kind == RoofKind::Gabled) {
        appendFace(mesh, {at(p[1], base), at(p[2], base), at(p[2], eaves), r1, at(p[1], eaves)});
        appendFace(mesh, {at(p[3], base), at(p[0], base), at(p[0], eaves), r0, at(p[3], eaves)});
    } else {
        appendFace(mesh, {at(p[1], base), at(p[2], base), at(p[2], eaves), at(p[1], eaves)});
        appendFace(mesh, {at(p[3], base), at(p[0], base), at(p[0], eaves), at(p[3], eaves)});
        appendFace(mesh, {at(p[1], eaves), at(p[2], eaves), r1});
        appendFace(mesh, {at(p[3], eaves), at(p[0], eaves), r0});
    }
    appendFace(mesh, {at(p[0], eaves), at(p[1], eaves), r1, r0});
    appendFace(mesh, {at(p[2], eaves), at(p[3], eaves), r0, r1});
    if (floor == Floor::Include) appendFace(mesh, {at(p[0], base), at(p[3], base), at(p[2], base), at(p[1], base)});
    return mesh;
}

}  // namespace cw::generalization
