// Plan-view previews of each LOA, drawn with cairo. All LOAs share one view (the bounding box of
// every LOA's features), so flipping through loa1.png, loa2.png, ... shows only what generalization
// changed.

#include <cw/core/AtomicFile.h>
#include <cw/generalization/export.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <system_error>

#include <cairo.h>

namespace cw::generalization {
namespace {

constexpr int kMinimumSize_px = 256;  // room for the caption and scale bar bands
constexpr double kMargin_px = 24.0;
// Below this a thin road area would vanish between pixels; its outline keeps the network readable.
constexpr double kMinimumRoadStroke_px = 0.6;

struct Rgb {
    double r, g, b;
};
constexpr Rgb kBackground{0.96, 0.95, 0.93};
constexpr Rgb kCellOutline{0.82, 0.81, 0.78};
constexpr Rgb kWater{0.62, 0.79, 0.91};
constexpr Rgb kBlockLow{0.78, 0.78, 0.78};   // 0 m
constexpr Rgb kBlockHigh{0.45, 0.45, 0.47};  // kBlockShadeHeight_m and above
constexpr double kBlockShadeHeight_m = 60.0;
constexpr Rgb kLandmarkOutline{0.25, 0.12, 0.05};
constexpr Rgb kDynamicMarker{0.55, 0.1, 0.75};
constexpr Rgb kText{0.1, 0.1, 0.1};
// Hierarchy level 0 (local landmarks) lightest, each level up darker and redder.
constexpr std::array<Rgb, 6> kLandmarkLevels{{{1.0, 0.88, 0.54},
                                              {1.0, 0.72, 0.33},
                                              {0.98, 0.55, 0.2},
                                              {0.91, 0.35, 0.12},
                                              {0.75, 0.15, 0.12},
                                              {0.5, 0.05, 0.2}}};

Rgb mix(Rgb a, Rgb b, double t) {
    t = std::clamp(t, 0.0, 1.0);
    return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

Rgb roadColour(int weight) {
    // Motorways (7) nearly black, service roads (1) mid grey.
    const double t = std::clamp((weight - 1) / 6.0, 0.0, 1.0);
    return mix({0.5, 0.5, 0.5}, {0.15, 0.15, 0.17}, t);
}

struct Bounds {
    Point2 low{std::numeric_limits<double>::max()};
    Point2 high{std::numeric_limits<double>::lowest()};
    void add(const Point2& p) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
        low = glm::min(low, p);
        high = glm::max(high, p);
    }
    void add(const Polygon& polygon) {
        for (const Point2& p : polygon.outer) add(p);
    }
    bool empty() const { return !(high.x >= low.x && high.y >= low.y); }
};

Bounds dataBounds(const CityModel& city, const GeneralizedCity& generalized) {
    Bounds bounds;
    for (const Loa& loa : generalized.loas) {
        for (const Cell& cell : loa.cells) bounds.add(cell.polygon);
        for (const Block& block : loa.blocks) bounds.add(block.polygon);
        for (const Area& area : loa.roads) bounds.add(area.polygon);
        for (const Area& area : loa.water) bounds.add(area.polygon);
        for (const std::uint32_t b : loa.landmarks) {
            if (b < city.buildings.size()) bounds.add(city.buildings[b].footprint);
        }
    }
    if (bounds.empty()) {
        for (const Building& building : city.buildings) bounds.add(building.footprint);
    }
    if (bounds.empty()) {
        bounds.add(Point2(-50.0, -50.0));
        bounds.add(Point2(50.0, 50.0));
    }
    // A single point or a straight line still needs an area to fit.
    const Point2 size = bounds.high - bounds.low;
    const double pad = std::max(1.0, 0.01 * std::max(size.x, size.y));
    if (size.x < pad) bounds.low.x -= pad, bounds.high.x += pad;
    if (size.y < pad) bounds.low.y -= pad, bounds.high.y += pad;
    return bounds;
}

/// Where things go in the image: a caption band on top, the map, a scale-bar band below.
struct Layout {
    int width_px = 0;
    int height_px = 0;
    double text_px = 12.0;      ///< body text size
    double header_px = 0.0;     ///< caption band height
    double footer_px = 0.0;     ///< scale-bar band height
    double scale_px_per_m = 1.0;
};

Layout layoutFor(const Point2& size_m, int longSide_px) {
    Layout layout;
    layout.text_px = std::clamp(longSide_px / 64.0, 11.0, 32.0);
    layout.header_px = 3.2 * layout.text_px;
    layout.footer_px = 2.2 * layout.text_px;
    const double bands_px = layout.header_px + layout.footer_px;
    layout.scale_px_per_m = std::min((longSide_px - 2.0 * kMargin_px) / size_m.x,
                                     (longSide_px - 2.0 * kMargin_px - bands_px) / size_m.y);
    const double width_px = size_m.x * layout.scale_px_per_m + 2.0 * kMargin_px;
    const double height_px = size_m.y * layout.scale_px_per_m + 2.0 * kMargin_px + bands_px;
    // The longer side is exactly what was asked for; the other rounds up.
    layout.width_px = width_px >= height_px ? longSide_px : std::min(longSide_px, static_cast<int>(std::ceil(width_px)));
    layout.height_px = width_px >= height_px ? std::min(longSide_px, static_cast<int>(std::ceil(height_px))) : longSide_px;
    return layout;
}

struct SurfaceDeleter {
    void operator()(cairo_surface_t* surface) const { cairo_surface_destroy(surface); }
};
struct ContextDeleter {
    void operator()(cairo_t* context) const { cairo_destroy(context); }
};

class Painter {
public:
    Painter(cairo_t* context, const Bounds& bounds, const Layout& layout)
        : m_context(context), m_bounds(bounds), m_scale(layout.scale_px_per_m), m_top_px(kMargin_px + layout.header_px) {}

    /// City frame to image pixels, north up.
    Point2 toPixels(const Point2& p) const {
        return {kMargin_px + (p.x - m_bounds.low.x) * m_scale, m_top_px + (m_bounds.high.y - p.y) * m_scale};
    }

    void path(const Polygon& polygon) {
        ring(polygon.outer);
        for (const Ring& hole : polygon.holes) ring(hole);
    }

    void fill(const Polygon& polygon, Rgb colour) {
        path(polygon);
        cairo_set_source_rgb(m_context, colour.r, colour.g, colour.b);
        cairo_fill(m_context);
    }

    void fillAndStroke(const Polygon& polygon, Rgb fillColour, Rgb strokeColour, double width_px) {
        path(polygon);
        cairo_set_source_rgb(m_context, fillColour.r, fillColour.g, fillColour.b);
        cairo_fill_preserve(m_context);
        cairo_set_source_rgb(m_context, strokeColour.r, strokeColour.g, strokeColour.b);
        cairo_set_line_width(m_context, width_px);
        cairo_stroke(m_context);
    }

    void stroke(const Polygon& polygon, Rgb colour, double width_px) {
        path(polygon);
        cairo_set_source_rgb(m_context, colour.r, colour.g, colour.b);
        cairo_set_line_width(m_context, width_px);
        cairo_stroke(m_context);
    }

private:
    void ring(const Ring& ring) {
        bool first = true;
        for (const Point2& point : ring) {
            if (!std::isfinite(point.x) || !std::isfinite(point.y)) continue;
            const Point2 p = toPixels(point);
            if (first) {
                cairo_move_to(m_context, p.x, p.y);
                first = false;
            } else {
                cairo_line_to(m_context, p.x, p.y);
            }
        }
        if (!first) cairo_close_path(m_context);
    }

    cairo_t* m_context;
    Bounds m_bounds;
    double m_scale;
    double m_top_px;
};

/// The largest 1, 2 or 5 times a power of ten not longer than max_m.
double niceLength_m(double max_m) {
    const double power = std::pow(10.0, std::floor(std::log10(max_m)));
    for (const double step : {5.0, 2.0, 1.0}) {
        if (step * power <= max_m) return step * power;
    }
    return power;
}

std::string lengthLabel(double length_m) {
    char text[32];
    if (length_m >= 1000.0) {
        std::snprintf(text, sizeof text, "%g km", length_m / 1000.0);
    } else {
        std::snprintf(text, sizeof text, "%g m", length_m);
    }
    return text;
}

void drawText(cairo_t* context, double x_px, double y_px, const std::string& text, double size_px) {
    cairo_select_font_face(context, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_set_font_size(context, size_px);
    // A light halo keeps the text readable over blocks and roads.
    cairo_move_to(context, x_px, y_px);
    cairo_text_path(context, text.c_str());
    cairo_set_source_rgba(context, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(context, std::max(2.0, size_px / 5.0));
    cairo_stroke(context);
    cairo_move_to(context, x_px, y_px);
    cairo_set_source_rgb(context, kText.r, kText.g, kText.b);
    cairo_show_text(context, text.c_str());
}

void drawLoa(cairo_t* context, Painter& painter, const CityModel& city, const GeneralizedCity& generalized,
             const std::vector<int>& hierarchyLevel, const Loa& loa, const Layout& layout) {
    const double scale_px_per_m = layout.scale_px_per_m;
    cairo_set_source_rgb(context, kBackground.r, kBackground.g, kBackground.b);
    cairo_paint(context);
    cairo_set_fill_rule(context, CAIRO_FILL_RULE_EVEN_ODD);
    cairo_set_line_join(context, CAIRO_LINE_JOIN_ROUND);

    for (const Cell& cell : loa.cells) painter.stroke(cell.polygon, kCellOutline, 0.7);
    for (const Area& water : loa.water) painter.fill(water.polygon, kWater);
    for (const Area& road : loa.roads) {
        const Rgb colour = roadColour(road.weight);
        painter.fillAndStroke(road.polygon, colour, colour, kMinimumRoadStroke_px);
    }
    for (const Block& block : loa.blocks) {
        const Rgb colour = mix(kBlockLow, kBlockHigh, block.height_m / kBlockShadeHeight_m);
        painter.fillAndStroke(block.polygon, colour, mix(colour, {0.2, 0.2, 0.2}, 0.4), 0.6);
    }
    for (const std::uint32_t index : loa.landmarks) {
        if (index >= city.buildings.size()) continue;
        const int level = std::max(0, hierarchyLevel[index]);
        const Rgb colour = kLandmarkLevels[std::min<std::size_t>(static_cast<std::size_t>(level), kLandmarkLevels.size() - 1)];
        painter.fillAndStroke(city.buildings[index].footprint, colour, kLandmarkOutline, 1.0);
    }
    // Dynamic landmarks: a ring around each, at least a few pixels wide so it is seen at any scale.
    cairo_set_source_rgb(context, kDynamicMarker.r, kDynamicMarker.g, kDynamicMarker.b);
    cairo_set_line_width(context, 2.0);
    for (const DynamicLandmark& landmark : generalized.dynamicLandmarks) {
        if (std::find(loa.landmarks.begin(), loa.landmarks.end(), landmark.building) == loa.landmarks.end()) continue;
        const Point2 centre = painter.toPixels(landmark.centre);
        const double radius_px = std::max(7.0, landmark.radius_m * scale_px_per_m + 4.0);
        cairo_new_sub_path(context);
        cairo_arc(context, centre.x, centre.y, radius_px, 0.0, 2.0 * std::numbers::pi);
        cairo_stroke(context);
    }

    // Caption above the map, scale bar below it.
    const double text_px = layout.text_px;
    drawText(context, kMargin_px, kMargin_px * 0.5 + 1.3 * text_px, "LOA " + std::to_string(loa.level), 1.4 * text_px);
    const std::string details = std::to_string(loa.blocks.size()) + " blocks, " +
                                std::to_string(loa.landmarks.size()) + " landmarks, roads of weight >= " +
                                std::to_string(loa.minRoadWeight);
    drawText(context, kMargin_px, kMargin_px * 0.5 + 2.6 * text_px, details, 0.8 * text_px);

    const double barLength_m = niceLength_m(0.25 * layout.width_px / scale_px_per_m);
    const double bar_px = barLength_m * scale_px_per_m;
    const double x0 = kMargin_px, y0 = layout.height_px - kMargin_px * 0.5 - 0.9 * text_px;
    const double barWidth_px = std::max(3.0, 0.25 * text_px);
    cairo_set_line_cap(context, CAIRO_LINE_CAP_BUTT);
    cairo_set_line_width(context, barWidth_px + 3.0);
    cairo_set_source_rgba(context, 1.0, 1.0, 1.0, 0.85);
    cairo_move_to(context, x0 - 1.5, y0);
    cairo_line_to(context, x0 + bar_px + 1.5, y0);
    cairo_stroke(context);
    cairo_set_line_width(context, barWidth_px);
    cairo_set_source_rgb(context, kText.r, kText.g, kText.b);
    cairo_move_to(context, x0, y0);
    cairo_line_to(context, x0 + bar_px, y0);
    cairo_stroke(context);
    // End ticks make the bar read as a length, not a line.
    cairo_set_line_width(context, 0.5 * barWidth_px);
    for (const double x : {x0, x0 + bar_px}) {
        cairo_move_to(context, x, y0 - 0.5 * text_px);
        cairo_line_to(context, x, y0 + 0.5 * barWidth_px);
    }
    cairo_stroke(context);
    drawText(context, x0 + bar_px + 8.0, y0 + text_px * 0.35, lengthLabel(barLength_m), 0.9 * text_px);
}

}  // namespace

void writePreviewPngs(const std::filesystem::path& directory, const CityModel& city,
                      const GeneralizedCity& generalized, int widthPx) {
    if (generalized.loas.empty()) return;
    const std::filesystem::path firstFile = directory / ("loa" + std::to_string(generalized.loas.front().level) + ".png");
    if (widthPx < kMinimumSize_px) {
        throw std::runtime_error("cannot write " + firstFile.string() + ": the image must be at least " +
                                 std::to_string(kMinimumSize_px) + " pixels wide, not " + std::to_string(widthPx));
    }
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error) {
        throw std::runtime_error("cannot write " + firstFile.string() + ": cannot create the directory: " +
                                 error.message());
    }

    const Bounds bounds = dataBounds(city, generalized);
    const Layout layout = layoutFor(bounds.high - bounds.low, widthPx);

    std::vector<int> hierarchyLevel(city.buildings.size(), -1);
    for (std::size_t level = 0; level < generalized.hierarchy.levels.size(); ++level) {
        for (const std::uint32_t building : generalized.hierarchy.levels[level]) {
            if (building < hierarchyLevel.size()) hierarchyLevel[building] = static_cast<int>(level);
        }
    }

    for (const Loa& loa : generalized.loas) {
        const std::filesystem::path file = directory / ("loa" + std::to_string(loa.level) + ".png");
        std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(
            cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width_px, layout.height_px));
        if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
            throw std::runtime_error("cannot write " + file.string() + ": " +
                                     cairo_status_to_string(cairo_surface_status(surface.get())));
        }
        std::unique_ptr<cairo_t, ContextDeleter> context(cairo_create(surface.get()));
        Painter painter(context.get(), bounds, layout);
        drawLoa(context.get(), painter, city, generalized, hierarchyLevel, loa, layout);
        if (cairo_status(context.get()) != CAIRO_STATUS_SUCCESS) {
            throw std::runtime_error("cannot write " + file.string() + ": " +
                                     cairo_status_to_string(cairo_status(context.get())));
        }
        cairo_surface_flush(surface.get());
        writeFileAtomically(file, [&](const std::filesystem::path& temporary) {
            const cairo_status_t status = cairo_surface_write_to_png(surface.get(), temporary.c_str());
            if (status != CAIRO_STATUS_SUCCESS) {
                throw std::runtime_error("cannot write " + file.string() + ": " + cairo_status_to_string(status));
            }
        });
    }
}

}  // namespace cw::generalization
