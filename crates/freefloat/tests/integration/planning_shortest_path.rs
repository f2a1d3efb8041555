//! The exact shortest path on worlds solved by hand.

use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::Point2;
use freefloat::planning::{shortest_path, ShortestPathOptions};

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn world(obstacles: Vec<Obstacle>) -> World {
    World::new(
        Bounds::new(p(-10.0, -10.0), p(20.0, 20.0)).expect("bounds"),
        obstacles,
    )
    .expect("world")
}

#[test]
fn empty_world_is_the_straight_line() {
    let sp = shortest_path(
        &world(vec![]),
        p(0.0, 0.0),
        p(3.0, 4.0),
        ShortestPathOptions::default(),
    )
    .expect("ok")
    .expect("reachable");
    assert_eq!(sp.length, 5.0);
    assert_eq!(sp.path, vec![p(0.0, 0.0), p(3.0, 4.0)]);
}

#[test]
fn one_square_obstacle() {
    // Square [4, 6]² on the diagonal from (0, 0) to (10, 10): the path bends at the corner
    // (4, 6) or (6, 4); each leg is √(4² + 6²) = √52, total 2√52 = 14.422205...
    let w = world(vec![Obstacle::Rect {
        min: p(4.0, 4.0),
        max: p(6.0, 6.0),
    }]);
    let sp = shortest_path(
        &w,
        p(0.0, 0.0),
        p(10.0, 10.0),
        ShortestPathOptions::default(),
    )
    .expect("ok")
    .expect("reachable");
    approx::assert_abs_diff_eq!(sp.length, 2.0 * 52f64.sqrt(), epsilon = 1e-6);
    assert_eq!(sp.path.len(), 3);
    assert!((sp.path[1] - p(4.0, 6.0)).norm() < 1e-6 || (sp.path[1] - p(6.0, 4.0)).norm() < 1e-6);
    // The path keeps a tiny clearance, so it passes the exact closed test.
    assert!(sp.path.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
}

#[test]
fn a_gap_in_a_wall() {
    // Wall x ∈ [4, 6] with a gap y ∈ (4, 6); from (0, 0) to (10, 0): up to the gap's lower
    // corner (4, 4), along its edge to (6, 4), down to the goal: √32 + 2 + √32 = 2 + 8√2.
    let w = world(vec![
        Obstacle::Rect {
            min: p(4.0, -10.0),
            max: p(6.0, 4.0),
        },
        Obstacle::Rect {
            min: p(4.0, 6.0),
            max: p(6.0, 20.0),
        },
    ]);
    let sp = shortest_path(
        &w,
        p(0.0, 0.0),
        p(10.0, 0.0),
        ShortestPathOptions::default(),
    )
    .expect("ok")
    .expect("reachable");
    approx::assert_abs_diff_eq!(sp.length, 2.0 + 8.0 * 2f64.sqrt(), epsilon = 1e-6);
    let expected = [p(0.0, 0.0), p(4.0, 4.0), p(6.0, 4.0), p(10.0, 0.0)];
    assert_eq!(sp.path.len(), 4);
    assert!(
        sp.path
            .iter()
            .zip(expected)
            .all(|(a, b)| (a - b).norm() < 1e-6),
        "{:?}",
        sp.path
    );
    assert!(sp.path.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
}

#[test]
fn around_a_circle_within_the_documented_bound() {
    // Around a disc of radius r centred between (-2, 0) and (2, 0): the tangents from a point
    // at distance 2 have length √(4 − r²) and touch at arccos(r/2) from the axis, so the arc
    // between them spans π − 2·arccos(r/2); for r = 1 the length is 2√3 + π/3.
    let around =
        |r: f64| 2.0 * (4.0 - r * r).sqrt() + r * (std::f64::consts::PI - 2.0 * (r / 2.0).acos());
    let exact = around(1.0);
    approx::assert_abs_diff_eq!(
        exact,
        2.0 * 3f64.sqrt() + std::f64::consts::PI / 3.0,
        epsilon = 1e-12
    );
    let w = world(vec![Obstacle::Circle {
        center: p(0.0, 0.0),
        radius: 1.0,
    }]);
    for n in [64usize, 128, 512] {
        let sp = shortest_path(
            &w,
            p(-2.0, 0.0),
            p(2.0, 0.0),
            ShortestPathOptions { circle_segments: n },
        )
        .expect("ok")
        .expect("reachable");
        // The circumscribed n-gon contains the unit disc and is contained in the disc of its
        // circumradius 1/cos(π/n): a path around the bigger disc avoids the polygon and a path
        // around the polygon avoids the unit disc, so the length lies between the two.
        let outer = around(1.0 / (std::f64::consts::PI / n as f64).cos());
        assert!(sp.length >= exact, "n={n}: {} < {exact}", sp.length);
        assert!(sp.length <= outer + 1e-6, "n={n}: {} > {outer}", sp.length);
        assert!(sp.path.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
    }
}

#[test]
fn no_squeezing_between_touching_obstacles_or_along_the_bounds() {
    // Wall from the bottom bound up to y = 70 (touching the bound), gap y ∈ (70, 73), upper
    // wall to the top: from (10, 10) to (90, 10) the path must climb to the gap's lower corners
    // (48, 70) and (52, 70): 2·√(38² + 60²) + 4.
    let w = World::new(
        Bounds::new(p(0.0, 0.0), p(100.0, 100.0)).expect("bounds"),
        vec![
            Obstacle::Rect {
                min: p(48.0, 0.0),
                max: p(52.0, 70.0),
            },
            Obstacle::Rect {
                min: p(48.0, 73.0),
                max: p(52.0, 100.0),
            },
        ],
    )
    .expect("world");
    let sp = shortest_path(
        &w,
        p(10.0, 10.0),
        p(90.0, 10.0),
        ShortestPathOptions::default(),
    )
    .expect("ok")
    .expect("reachable");
    approx::assert_abs_diff_eq!(
        sp.length,
        2.0 * (38f64 * 38.0 + 60.0 * 60.0).sqrt() + 4.0,
        epsilon = 1e-5
    );
    // Two squares sharing an edge leave no gap between them.
    let w = world(vec![
        Obstacle::Rect {
            min: p(4.0, -10.0),
            max: p(6.0, 5.0),
        },
        Obstacle::Rect {
            min: p(4.0, 5.0),
            max: p(6.0, 20.0),
        },
    ]);
    assert_eq!(
        shortest_path(
            &w,
            p(0.0, 0.0),
            p(10.0, 0.0),
            ShortestPathOptions::default()
        )
        .expect("ok"),
        None
    );
}

#[test]
fn unreachable_goal_and_invalid_points() {
    // Goal boxed in by a polygon ring made of four rectangles.
    let w = world(vec![
        Obstacle::Rect {
            min: p(7.0, 7.0),
            max: p(13.0, 8.0),
        },
        Obstacle::Rect {
            min: p(7.0, 12.0),
            max: p(13.0, 13.0),
        },
        Obstacle::Rect {
            min: p(7.0, 7.0),
            max: p(8.0, 13.0),
        },
        Obstacle::Rect {
            min: p(12.0, 7.0),
            max: p(13.0, 13.0),
        },
    ]);
    assert_eq!(
        shortest_path(
            &w,
            p(0.0, 0.0),
            p(10.0, 10.0),
            ShortestPathOptions::default()
        )
        .expect("ok"),
        None
    );
    let err = shortest_path(
        &w,
        p(7.5, 10.0),
        p(0.0, 0.0),
        ShortestPathOptions::default(),
    )
    .expect_err("must fail")
    .to_string();
    assert!(err.contains("start") && err.contains("obstacle"), "{err}");
    assert!(shortest_path(
        &w,
        p(0.0, 0.0),
        p(30.0, 0.0),
        ShortestPathOptions::default()
    )
    .is_err());
}

#[test]
fn start_or_goal_closer_than_delta_to_a_square() {
    // Square [4, 6]², start 1e-9 m right of its right face (δ = 1e-9 × 30 = 3e-8 m here, so
    // the start lies inside the grown square; the contact tolerance is 1e-11 × 30 = 3e-10 m,
    // so the start is valid), goal (3, 5) left of it. Around the top (or
    // bottom) by hand: up 1 m to the corner (6, 6), across 2 m to (4, 6), then to (3, 5) in
    // √2 m: 3 + √2 = 4.414213562...
    let w = world(vec![Obstacle::Rect {
        min: p(4.0, 4.0),
        max: p(6.0, 6.0),
    }]);
    let near = p(6.0 + 1e-9, 5.0);
    let far = p(3.0, 5.0);
    for (a, b) in [(near, far), (far, near)] {
        let sp = shortest_path(&w, a, b, ShortestPathOptions::default())
            .expect("ok")
            .expect("reachable");
        approx::assert_abs_diff_eq!(sp.length, 3.0 + 2f64.sqrt(), epsilon = 1e-6);
        assert_eq!(sp.path.first(), Some(&a));
        assert_eq!(sp.path.last(), Some(&b));
        assert!(sp.path.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
    }
}

#[test]
fn start_inside_a_circles_circumscribed_polygon() {
    // Disc at the origin, radius 1; start at angle 1.3° (between the 128-gon's vertex at 0° and
    // edge midpoint at 1.40625°, so inside the polygon) 1e-7 m outside the disc; goal at
    // (-3, 0), diametrically across. By hand: the two tangents from the goal touch the disc at
    // angle ±acos(1/3); tangent length √(3² − 1) = √8; the arc from the start (1.3°) to the
    // upper tangent point (180° − 70.5288° = 109.4712°) is 108.1712° = 1.887955 rad. Total
    // √8 + 1.887955 = 4.716382 m, within the documented bracket (the 128-gon adds ≤ 3.0e-4
    // relative on the arc: ≤ 6e-4 m).
    let w = world(vec![Obstacle::Circle {
        center: p(0.0, 0.0),
        radius: 1.0,
    }]);
    let t = 1.3f64.to_radians();
    let start = p((1.0 + 1e-7) * t.cos(), (1.0 + 1e-7) * t.sin());
    let goal = p(-3.0, 0.0);
    let arc = std::f64::consts::PI - (1.0f64 / 3.0).acos() - t;
    let exact = 8f64.sqrt() + arc;
    for (a, b) in [(start, goal), (goal, start)] {
        let sp = shortest_path(&w, a, b, ShortestPathOptions::default())
            .expect("ok")
            .expect("reachable");
        assert!(
            sp.length >= exact - 1e-6 && sp.length <= exact + 6e-4,
            "{} vs {exact}",
            sp.length
        );
        assert!(sp.path.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
    }
}
