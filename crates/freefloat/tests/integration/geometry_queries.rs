//! Exact point/segment/clearance queries on hand-made worlds. Every expected value is computed by
//! hand from the shapes' definitions.

use freefloat::geometry::{segment_enters_interior, Bounds, Obstacle, World};
use freefloat::math::{Point2, Vector2};
use proptest::prelude::*;

fn p(x: f64, y: f64) -> Point2 {
    Point2::new(x, y)
}

fn bounds() -> Bounds {
    Bounds::new(p(0.0, 0.0), p(10.0, 10.0)).expect("valid bounds")
}

fn world(obstacles: Vec<Obstacle>) -> World {
    World::new(bounds(), obstacles).expect("valid world")
}

fn all_shapes() -> World {
    world(vec![
        Obstacle::Circle {
            center: p(2.0, 2.0),
            radius: 1.0,
        },
        Obstacle::Rect {
            min: p(5.0, 1.0),
            max: p(7.0, 3.0),
        },
        // A square of side 2 turned by 45°: a diamond with corners 1.414 from the centre.
        Obstacle::RotatedRect {
            center: p(2.0, 7.0),
            half_extents: Vector2::new(1.0, 1.0),
            angle: std::f64::consts::FRAC_PI_4,
        },
        Obstacle::Polygon {
            vertices: vec![p(6.0, 6.0), p(8.0, 6.0), p(7.0, 8.0)],
        },
    ])
}

#[test]
fn points_inside_on_boundary_and_outside() {
    let w = all_shapes();
    // Centres are in collision.
    for c in [p(2.0, 2.0), p(6.0, 2.0), p(2.0, 7.0), p(7.0, 6.5)] {
        assert!(!w.is_point_valid(&c), "{c:?} should collide");
    }
    // Boundaries are in collision (closed sets).
    for b in [
        p(3.0, 2.0),
        p(5.0, 2.0),
        p(7.0, 3.0),
        p(7.0, 6.0),
        p(2.0, 7.0 + 2f64.sqrt() - 1e-12),
    ] {
        assert!(!w.is_point_valid(&b), "{b:?} on a boundary should collide");
    }
    // Just outside is free.
    for f in [
        p(3.0 + 1e-9, 2.0),
        p(5.0 - 1e-9, 2.0),
        p(7.0, 5.999_999),
        p(2.0, 7.0 + 2f64.sqrt() + 1e-9),
        p(9.0, 9.0),
    ] {
        assert!(w.is_point_valid(&f), "{f:?} should be free");
    }
    // Bounds: closed box.
    assert!(w.is_point_valid(&p(0.0, 10.0)));
    assert!(!w.is_point_valid(&p(-1e-9, 5.0)));
    assert!(!w.is_point_valid(&p(5.0, 10.000_001)));
}

#[test]
fn segments_crossing_touching_and_missing() {
    let w = all_shapes();
    // Crosses the circle although both ends are free: a sampled test with big steps misses it.
    assert!(!w.is_segment_valid(&p(0.5, 2.0), &p(3.5, 2.0)));
    // Tangent to the circle (touches at (2, 3)): a collision.
    assert!(!w.is_segment_valid(&p(0.5, 3.0), &p(3.5, 3.0)));
    assert!(w.is_segment_valid(&p(0.5, 3.0 + 1e-9), &p(3.5, 3.0 + 1e-9)));
    // Along the top edge of the rectangle: touching.
    assert!(!w.is_segment_valid(&p(4.0, 3.0), &p(8.0, 3.0)));
    assert!(w.is_segment_valid(&p(4.0, 3.0 + 1e-9), &p(8.0, 3.0 + 1e-9)));
    // Through a corner of the rectangle only: touching at (7, 3).
    assert!(!w.is_segment_valid(&p(6.0, 4.0), &p(8.0, 2.0)));
    // Ending at the diamond's top vertex (y = 7 + √2, which is not exactly representable after
    // the rotation, so approach it from 1e-12 inside and 1e-9 outside).
    assert!(!w.is_segment_valid(&p(2.0, 9.5), &p(2.0, 7.0 + 2f64.sqrt() - 1e-12)));
    assert!(w.is_segment_valid(&p(2.0, 9.5), &p(2.0, 7.0 + 2f64.sqrt() + 1e-9)));
    // Across the triangle.
    assert!(!w.is_segment_valid(&p(5.0, 7.0), &p(9.0, 7.0)));
    assert!(w.is_segment_valid(&p(5.0, 9.0), &p(9.0, 9.0)));
    // Leaving the bounds.
    assert!(!w.is_segment_valid(&p(9.0, 9.0), &p(10.5, 9.0)));
}

#[test]
fn clearance_is_signed_distance() {
    let w = all_shapes();
    // From (4, 2): circle is 1 away (|4-2|-1), rectangle is 1 away (5-4).
    approx::assert_abs_diff_eq!(w.clearance(&p(4.0, 2.0)), 1.0, epsilon = 1e-12);
    // Inside the rectangle at its centre (6, 2): the nearest edge is 1 away -> -1.
    approx::assert_abs_diff_eq!(w.clearance(&p(6.0, 2.0)), -1.0, epsilon = 1e-12);
    // On the circle boundary.
    approx::assert_abs_diff_eq!(w.clearance(&p(2.0, 3.0)), 0.0, epsilon = 1e-12);
    // Empty world: infinite clearance.
    assert_eq!(world(vec![]).clearance(&p(5.0, 5.0)), f64::INFINITY);
    // Segment clearance: y = 4.5 from x = 4 to 8 passes 1.5 above the rectangle (top y = 3) and
    // 1.5 below the triangle (bottom y = 6).
    approx::assert_abs_diff_eq!(
        w.segment_clearance(&p(4.0, 4.5), &p(8.0, 4.5)),
        1.5,
        epsilon = 1e-9
    );
}

#[test]
fn bad_obstacles_name_the_field() {
    let bad = [
        (
            Obstacle::Circle {
                center: p(1.0, 1.0),
                radius: 0.0,
            },
            "obstacles[0].radius",
        ),
        (
            Obstacle::Circle {
                center: p(f64::NAN, 1.0),
                radius: 1.0,
            },
            "obstacles[0].center",
        ),
        (
            Obstacle::Rect {
                min: p(3.0, 1.0),
                max: p(2.0, 4.0),
            },
            "obstacles[0]",
        ),
        (
            Obstacle::RotatedRect {
                center: p(1.0, 1.0),
                half_extents: Vector2::new(-1.0, 1.0),
                angle: 0.0,
            },
            "obstacles[0].half_extents",
        ),
        // Non-convex (a dart).
        (
            Obstacle::Polygon {
                vertices: vec![p(0.0, 0.0), p(4.0, 0.0), p(1.0, 1.0), p(0.0, 4.0)],
            },
            "obstacles[0].vertices",
        ),
        (
            Obstacle::Polygon {
                vertices: vec![p(0.0, 0.0), p(4.0, 0.0)],
            },
            "obstacles[0].vertices",
        ),
    ];
    for (o, field) in bad {
        let err = World::new(bounds(), vec![o.clone()]).expect_err("must be rejected");
        assert!(
            err.to_string().contains(field),
            "{o:?}: message `{err}` should name {field}"
        );
    }
    assert!(Bounds::new(p(0.0, 0.0), p(0.0, 1.0)).is_err());
    assert!(Bounds::new(p(0.0, f64::INFINITY), p(1.0, 1.0)).is_err());
}

#[test]
fn clockwise_polygons_are_accepted() {
    let w = world(vec![Obstacle::Polygon {
        vertices: vec![p(6.0, 6.0), p(7.0, 8.0), p(8.0, 6.0)],
    }]);
    assert!(!w.is_point_valid(&p(7.0, 7.0)));
}

proptest! {
    // parry's closed segment test agrees with an independent exact half-plane test (Cyrus–Beck,
    // see geometry/polygon.rs) on random segments against a rotated rectangle and a triangle,
    // away from the measure-zero touching cases (the oracle uses a tolerance).
    #[test]
    fn segment_test_agrees_with_half_plane_oracle(ax in 0.0..10.0f64, ay in 0.0..10.0f64, bx in 0.0..10.0f64, by in 0.0..10.0f64) {
        let shapes = [
            Obstacle::RotatedRect { center: p(5.0, 5.0), half_extents: Vector2::new(2.0, 0.7), angle: 0.6 },
            Obstacle::Polygon { vertices: vec![p(1.0, 1.0), p(4.0, 2.0), p(2.0, 4.0)] },
        ];
        for s in shapes {
            let w = world(vec![s.clone()]);
            let poly = s.to_polygon(0).expect("valid");
            let (a, b) = (p(ax, ay), p(bx, by));
            let hits_open_grown = segment_enters_interior(&poly, &a, &b, -1e-7); // interior grown by 1e-7
            let hits_open_shrunk = segment_enters_interior(&poly, &a, &b, 1e-7);
            let parry = !w.is_segment_valid(&a, &b);
            if hits_open_shrunk { prop_assert!(parry, "parry misses a clear crossing"); }
            if !hits_open_grown { prop_assert!(!parry, "parry reports a hit 1e-7 away"); }
        }
    }
}
