// The 2D world of a freefloat scenario, as the OMPL peer sees it: a closed axis-aligned box and
// closed obstacles (discs and convex polygons; rectangles and rotated rectangles become
// polygons). Touching an obstacle is a collision, as in freefloat's core. Every test is exact
// (no sampling along segments), so OMPL's planners are checked the way freefloat's are.
#pragma once

#include <array>
#include <istream>
#include <string>
#include <vector>

namespace peer {

struct Vec2 {
    double x, y;
};

struct Disc {
    Vec2 center;
    double radius;
};

// A convex polygon with its edge normals (not normalized; orientation does not matter for the
// separating-axis test) and its bounding box for the broad phase.
struct ConvexPolygon {
    std::vector<Vec2> vertices;
    std::vector<Vec2> normals;
    Vec2 lo, hi;
};

struct World {
    Vec2 bounds_min{0, 0}, bounds_max{0, 0};
    std::vector<Disc> discs;
    std::vector<ConvexPolygon> polygons;
    Vec2 start{0, 0}, goal{0, 0};
    double goal_tolerance = 0.0;

    bool in_bounds(const Vec2 &p) const;
    // The closed point test: inside the bounds and outside every closed obstacle.
    bool point_valid(const Vec2 &p) const;
    // The closed segment test: both ends in the (convex) bounds and no obstacle touched.
    bool segment_valid(const Vec2 &a, const Vec2 &b) const;
};

// Reads the peer's world file (written by freefloat.planning.ompl_peer.world_text): one record a line,
//   bounds MINX MINY MAXX MAXY | start X Y | goal X Y TOLERANCE | circle CX CY R |
//   rect MINX MINY MAXX MAXY | rotated_rect CX CY HX HY ANGLE | polygon N X1 Y1 ... XN YN
// Throws std::runtime_error naming the line on anything else.
World read_world(std::istream &in);

}  // namespace peer
