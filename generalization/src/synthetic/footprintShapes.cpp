// Footprint shapes in a lot's local frame, each with the rectangles that serve as its collision boxes.
// The outer rings are listed counter-clockwise in the local frame; tryPlace fixes the orientation
// after mapping, whatever the frame's handedness.

#include "Footprints.h"

#include <cmath>
#include <numbers>

namespace cw::generalization::synthetic {

Shape rectShape(double x0, double y0, double x1, double y1) {
    Shape shape;
    shape.outer = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    shape.parts.push_back({x0, y0, x1, y1});
    return shape;
}

Shape lShape(double w, double d, double wingW, double wingD, bool rightWing) {
    Shape shape;
    const double h = w / 2.0;
    if (rightWing) {
        shape.outer = {{-h, 0}, {h, 0}, {h, d + wingD}, {h - wingW, d + wingD}, {h - wingW, d}, {-h, d}};
        shape.parts = {{-h, 0, h, d}, {h - wingW, d, h, d + wingD}};
    } else {
        shape.outer = {{-h, 0}, {h, 0}, {h, d}, {-h + wingW, d}, {-h + wingW, d + wingD}, {-h, d + wingD}};
        shape.parts = {{-h, 0, h, d}, {-h, d, -h + wingW, d + wingD}};
    }
    return shape;
}

Shape uShape(double w, double d, double wingW, double wingD) {
    Shape shape;
    const double h = w / 2.0;
    shape.outer = {{-h, 0},        {h, 0},          {h, d + wingD},          {h - wingW, d + wingD},
                   {h - wingW, d}, {-h + wingW, d}, {-h + wingW, d + wingD}, {-h, d + wingD}};
    shape.parts = {{-h, 0, h, d}, {h - wingW, d, h, d + wingD}, {-h, d, -h + wingW, d + wingD}};
    return shape;
}

Shape courtyardShape(double W, double H, double depth) {
    Shape shape;
    shape.outer = {{0, 0}, {W, 0}, {W, H}, {0, H}};
    shape.hole = {{depth, depth}, {depth, H - depth}, {W - depth, H - depth}, {W - depth, depth}};
    shape.parts = {{0, 0, W, depth}, {0, H - depth, W, H}, {0, 0, depth, H}, {W - depth, 0, W, H}};
    return shape;
}

Shape cornerShape(double armX, double armY, double depth) {
    Shape shape;
    shape.outer = {{0, 0}, {armX, 0}, {armX, depth}, {depth, depth}, {depth, armY}, {0, armY}};
    shape.parts = {{0, 0, armX, depth}, {0, 0, depth, armY}};
    return shape;
}

Shape crossShape(double naveLength, double naveWidth, double transeptLength, double transeptWidth) {
    Shape shape;
    const double w = naveWidth / 2.0;
    const double t = transeptLength / 2.0;
    const double y0 = naveLength * 0.6;
    const double y1 = y0 + transeptWidth;
    shape.outer = {{-w, 0},         {w, 0},           {w, y0},  {t, y0},  {t, y1},  {w, y1},
                   {w, naveLength}, {-w, naveLength}, {-w, y1}, {-t, y1}, {-t, y0}, {-w, y0}};
    shape.parts = {{-w, 0, w, naveLength}, {-t, y0, t, y1}};
    return shape;
}

Shape roundShape(double radius_m, double centreY_m) {
    Shape shape;
    constexpr int kSides = 20;
    for (int k = 0; k < kSides; ++k) {
        const double angle = 2.0 * std::numbers::pi * k / kSides;
        shape.outer.push_back({radius_m * std::cos(angle), centreY_m + radius_m * std::sin(angle)});
    }
    shape.parts.push_back({-radius_m, centreY_m - radius_m, radius_m, centreY_m + radius_m});
    return shape;
}

}  // namespace cw::generalization::synthetic
