//! The support polygon \[4.8\]: hand cases and properties of the hull and the margin.

use dany_core::zmp::{SupportPolygon, convex_hull, foot_corners};
use proptest::prelude::*;

fn points() -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec([-1.0..1.0f64, -1.0..1.0], 1..32)
}

/// Brute-force distance from `p` to the segment `[a, b]` by dense sampling refined
/// with a ternary search (independent of the library's projection formula).
fn brute_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = |t: f64| {
        ((a[0] + t * (b[0] - a[0]) - p[0]).powi(2) + (a[1] + t * (b[1] - a[1]) - p[1]).powi(2))
            .sqrt()
    };
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if d(m1) < d(m2) { hi = m2 } else { lo = m1 }
    }
    d(0.5 * (lo + hi)).min(d(0.0)).min(d(1.0))
}

proptest! {
    #[test]
    fn hull_is_convex_made_of_input_points_and_contains_them(pts in points()) {
        let poly = SupportPolygon::<32>::new(&pts).unwrap();
        let v = poly.vertices();
        for vertex in v {
            prop_assert!(pts.contains(vertex));
            prop_assert!(poly.margin(*vertex).abs() <= 1e-12, "vertex margin {}", poly.margin(*vertex));
        }
        if v.len() >= 3 {
            for i in 0..v.len() {
                let (a, b, c) = (v[i], v[(i + 1) % v.len()], v[(i + 2) % v.len()]);
                let turn = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
                prop_assert!(turn > 0.0, "not a strict left turn at {b:?}");
            }
        }
        for p in &pts {
            prop_assert!(poly.margin(*p) >= -1e-12, "input point {p:?} outside: {}", poly.margin(*p));
        }
        // The heap-backed hull is the same.
        prop_assert_eq!(convex_hull(&pts).unwrap(), v.to_vec());
    }

    #[test]
    fn margin_sign_is_contains(pts in points(), q in prop::collection::vec([-1.5..1.5f64, -1.5..1.5], 20)) {
        let poly = SupportPolygon::<32>::new(&pts).unwrap();
        for p in q.iter().chain(pts.iter()).chain(poly.vertices()) {
            prop_assert_eq!(poly.contains(*p), poly.margin(*p) >= 0.0, "at {:?}", p);
        }
    }

    #[test]
    fn margin_magnitude_is_the_distance_to_the_boundary(pts in points(), p in [-1.5..1.5f64, -1.5..1.5]) {
        let poly = SupportPolygon::<32>::new(&pts).unwrap();
        let v = poly.vertices();
        let boundary = match v.len() {
            1 => ((p[0] - v[0][0]).powi(2) + (p[1] - v[0][1]).powi(2)).sqrt(),
            _ => (0..v.len()).map(|i| brute_segment_distance(p, v[i], v[(i + 1) % v.len()])).fold(f64::INFINITY, f64::min),
        };
        prop_assert!((poly.margin(p).abs() - boundary).abs() < 1e-9, "{} vs {}", poly.margin(p), boundary);
    }

    #[test]
    fn margin_is_translation_invariant(pts in points(), p in [-1.5..1.5f64, -1.5..1.5], shift in [-5.0..5.0f64, -5.0..5.0]) {
        let moved: Vec<[f64; 2]> = pts.iter().map(|q| [q[0] + shift[0], q[1] + shift[1]]).collect();
        let (a, b) = (SupportPolygon::<32>::new(&pts).unwrap(), SupportPolygon::<32>::new(&moved).unwrap());
        let m = b.margin([p[0] + shift[0], p[1] + shift[1]]);
        prop_assert!((a.margin(p) - m).abs() < 1e-9, "{} vs {}", a.margin(p), m);
    }
}

#[test]
fn double_support_of_two_feet() {
    // Feet 0.10 x 0.06 m, centres at y = ±0.04 m, the left one 0.03 m ahead.
    let left = foot_corners([0.03, 0.04], 0.0, 0.10, 0.06).unwrap();
    let right = foot_corners([0.0, -0.04], 0.0, 0.10, 0.06).unwrap();
    let both = SupportPolygon::<32>::new([left, right].as_flattened()).unwrap();
    assert_eq!(both.vertices().len(), 6);
    // By hand: the left sole spans x in [-0.02, 0.08], y in [0.01, 0.07]; the right one
    // x in [-0.05, 0.05], y in [-0.07, -0.01]. The hull's slanted front edge joins
    // (0.05, -0.07) to (0.08, 0.01), its rear edge (-0.02, 0.07) to (-0.05, -0.01); the
    // other edges are x = -0.05, x = 0.08, y = ±0.07.
    let line_dist = |p: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])).abs()
            / ((b[0] - a[0]).hypot(b[1] - a[1]))
    };
    let p = [0.015, 0.0];
    let expect = line_dist(p, [0.05, -0.07], [0.08, 0.01])
        .min(line_dist(p, [-0.02, 0.07], [-0.05, -0.01]))
        .min(0.015 + 0.05)
        .min(0.07);
    assert!((expect - 0.0049 / 0.0073f64.sqrt()).abs() < 1e-15);
    assert!(both.contains(p));
    assert!(
        (both.margin(p) - expect).abs() < 1e-15,
        "{} vs {expect}",
        both.margin(p)
    );
    // Single support on the right foot: the midline point is outside, 0.01 m away.
    let single = SupportPolygon::<32>::new(&right).unwrap();
    assert!(!single.contains([0.0, 0.0]));
    assert!((single.margin([0.0, 0.0]) + 0.01).abs() < 1e-15);
    // A rotated foot keeps its size.
    let turned =
        SupportPolygon::<32>::new(&foot_corners([0.0, 0.0], 0.7, 0.10, 0.06).unwrap()).unwrap();
    assert!((turned.margin([0.0, 0.0]) - 0.03).abs() < 1e-15);
}
