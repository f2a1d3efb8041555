#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace peer {
namespace {

double dot(const Vec2 &a, const Vec2 &b) { return a.x * b.x + a.y * b.y; }

ConvexPolygon make_polygon(std::vector<Vec2> vertices) {
    ConvexPolygon poly;
    poly.lo = poly.hi = vertices.front();
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const Vec2 &a = vertices[i];
        const Vec2 &b = vertices[(i + 1) % vertices.size()];
        poly.normals.push_back({-(b.y - a.y), b.x - a.x});
        poly.lo = {std::min(poly.lo.x, a.x), std::min(poly.lo.y, a.y)};
        poly.hi = {std::max(poly.hi.x, a.x), std::max(poly.hi.y, a.y)};
    }
    poly.vertices = std::move(vertices);
    return poly;
}

// Projections of the polygon and of the segment on `axis` overlap (closed intervals).
bool overlap_on(const ConvexPolygon &poly, const Vec2 &axis, const Vec2 &a, const Vec2 &b) {
    double lo = dot(poly.vertices[0], axis), hi = lo;
    for (const Vec2 &v : poly.vertices) {
        const double d = dot(v, axis);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    const double sa = dot(a, axis), sb = dot(b, axis);
    return std::max(sa, sb) >= lo && std::min(sa, sb) <= hi;
}

// Separating-axis test of two convex sets in the plane, the closed segment and the closed
// polygon: they touch unless one of the polygon's edge normals or the segment's normal
// separates them. A zero-length segment has no normal of its own; the polygon's axes decide.
bool segment_touches_polygon(const ConvexPolygon &poly, const Vec2 &a, const Vec2 &b) {
    if (std::max(a.x, b.x) < poly.lo.x || std::min(a.x, b.x) > poly.hi.x ||
        std::max(a.y, b.y) < poly.lo.y || std::min(a.y, b.y) > poly.hi.y)
        return false;
    for (const Vec2 &n : poly.normals)
        if (!overlap_on(poly, n, a, b)) return false;
    const Vec2 seg_normal{-(b.y - a.y), b.x - a.x};
    if (seg_normal.x != 0.0 || seg_normal.y != 0.0)
        if (!overlap_on(poly, seg_normal, a, b)) return false;
    return true;
}

// Squared distance from `c` to the closed segment `a b`, against r² (closed disc).
bool segment_touches_disc(const Disc &d, const Vec2 &a, const Vec2 &b) {
    const Vec2 ab{b.x - a.x, b.y - a.y}, ac{d.center.x - a.x, d.center.y - a.y};
    const double len2 = dot(ab, ab);
    double t = len2 > 0.0 ? dot(ac, ab) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec2 closest{a.x + t * ab.x - d.center.x, a.y + t * ab.y - d.center.y};
    return dot(closest, closest) <= d.radius * d.radius;
}

}  // namespace

bool World::in_bounds(const Vec2 &p) const {
    return p.x >= bounds_min.x && p.x <= bounds_max.x && p.y >= bounds_min.y && p.y <= bounds_max.y;
}

bool World::point_valid(const Vec2 &p) const { return segment_valid(p, p); }

bool World::segment_valid(const Vec2 &a, const Vec2 &b) const {
    if (!in_bounds(a) || !in_bounds(b)) return false;
    for (const Disc &d : discs)
        if (segment_touches_disc(d, a, b)) return false;
    for (const ConvexPolygon &p : polygons)
        if (segment_touches_polygon(p, a, b)) return false;
    return true;
}

World read_world(std::istream &in) {
    World w;
    bool have_bounds = false, have_start = false, have_goal = false;
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
        ++number;
        std::istringstream rec(line);
        std::string kind;
        if (!(rec >> kind)) continue;
        auto bad = [&](const std::string &why) {
            return std::runtime_error("world line " + std::to_string(number) + " (`" + line + "`): " + why);
        };
        auto num = [&]() {
            double v;
            if (!(rec >> v) || !std::isfinite(v)) throw bad("expected a finite number");
            return v;
        };
        if (kind == "bounds") {
            w.bounds_min = {num(), num()};
            w.bounds_max = {num(), num()};
            have_bounds = true;
        } else if (kind == "start") {
            w.start = {num(), num()};
            have_start = true;
        } else if (kind == "goal") {
            w.goal = {num(), num()};
            w.goal_tolerance = num();
            have_goal = true;
        } else if (kind == "circle") {
            Disc d{{num(), num()}, num()};
            w.discs.push_back(d);
        } else if (kind == "rect") {
            const double x0 = num(), y0 = num(), x1 = num(), y1 = num();
            w.polygons.push_back(make_polygon({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}));
        } else if (kind == "rotated_rect") {
            const double cx = num(), cy = num(), hx = num(), hy = num(), angle = num();
            const double c = std::cos(angle), s = std::sin(angle);
            std::vector<Vec2> v;
            for (auto [sx, sy] : std::array<std::array<double, 2>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}})
                v.push_back({cx + c * sx * hx - s * sy * hy, cy + s * sx * hx + c * sy * hy});
            w.polygons.push_back(make_polygon(std::move(v)));
        } else if (kind == "polygon") {
            const double n = num();
            if (n < 3 || n > 1e6 || n != std::floor(n)) throw bad("a polygon needs an integer count of 3 to 1e6 vertices");
            std::vector<Vec2> v;
            for (int i = 0; i < static_cast<int>(n); ++i) v.push_back({num(), num()});
            w.polygons.push_back(make_polygon(std::move(v)));
        } else {
            throw bad("unknown record `" + kind + "`");
        }
        std::string rest;
        if (rec >> rest) throw bad("unexpected `" + rest + "` at the end");
    }
    if (!have_bounds || !have_start || !have_goal) throw std::runtime_error("the world needs `bounds`, `start` and `goal` lines");
    return w;
}

}  // namespace peer
