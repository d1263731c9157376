#pragma once
// Building footprints in a lot's local frame: the shape kinds (rectangles, L/U wings, courtyard
// and corner blocks, churches, round towers) and the row styles that choose among them per district.
// Private to src/synthetic.

#include "SyntheticGeometry.h"

#include <functional>

namespace cw::generalization::synthetic {

/// A footprint in a lot's local frame (x along the street, y away from it) with its collision boxes.
struct LocalRect {
    double x0, y0, x1, y1;
};
struct Shape {
    FixedVector<Point2, 20> outer;
    FixedVector<Point2, 4> hole;  // at most one (a courtyard)
    FixedVector<LocalRect, 4> parts;
};

struct Frame {
    Point2 origin{0.0};
    Point2 a{1.0, 0.0};  // local x
    Point2 b{0.0, 1.0};  // local y
    Point2 map(double x, double y) const { return origin + x * a + y * b; }
};

/// [x0, x1] x [y0, y1].
Shape rectShape(double x0, double y0, double x1, double y1);
/// An L: body [-w/2, w/2] x [0, d] with a rear wing at one end.
Shape lShape(double w, double d, double wingW, double wingD, bool rightWing);
/// A U: body [-w/2, w/2] x [0, d] with rear wings at both ends.
Shape uShape(double w, double d, double wingW, double wingD);
/// A perimeter block building with a courtyard: [0, W] x [0, H] minus the inner rectangle.
Shape courtyardShape(double W, double H, double depth);
/// A corner building with arms along both streets: [0, armX] x [0, D] and [0, D] x [0, armY].
Shape cornerShape(double armX, double armY, double depth);
/// A church: nave along y, transept across it.
Shape crossShape(double naveLength, double naveWidth, double transeptLength, double transeptWidth);
/// A round tower of radius_m centred at (0, centreY_m), as a 20-gon.
Shape roundShape(double radius_m, double centreY_m);

/// A row of lots along a street: frontage widths and gaps, and the footprint drawn for each lot.
struct RowStyle {
    double frontageMin_m, frontageMax_m;
    double gapMin_m, gapMax_m;
    bool fill = false;  // stretch the lots to fill the row exactly (perimeter blocks)
    std::function<Shape(Random&, double frontage_m)> shape;
    double rotationJitter_rad = 0.0;
    double rotationChance = 0.0;
};

}  // namespace cw::generalization::synthetic
