//! The ZMP criterion \[4.8\]: the support interval and the support polygon.

use crate::Error;
use crate::error::{Interval, Result, finite, non_negative};
use crate::math::{cos, hypot, sin};

/// The sagittal ZMP criterion \[4.8\]: the ZMP must lie in `(min, max)` \[m\], the
/// chapter's `(−x_a, x_b)` (`x_a` behind the reference point P, `x_b` ahead of it):
/// `SupportInterval::new(-x_a, x_b)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportInterval {
    /// Rear end of the support \[m\] (the chapter's `−x_a`).
    pub min: f64,
    /// Front end of the support \[m\] (the chapter's `x_b`).
    pub max: f64,
}

impl SupportInterval {
    /// The interval `[min, max]` \[m\].
    ///
    /// # Errors
    /// [`Error::NotFinite`], or [`Error::OutOfRange`] for `max < min`.
    pub fn new(min: f64, max: f64) -> Result<Self> {
        finite("min", min)?;
        finite("max", max)?;
        if max < min {
            return Err(Error::OutOfRange {
                parameter: "max",
                value: max,
                accepted: Interval::closed_open(min, f64::INFINITY),
            });
        }
        Ok(Self { min, max })
    }

    /// Whether `x` \[m\] lies in the interval, ends included (`margin(x) >= 0`). The
    /// strict criterion of \[4.8\] is `margin(x) > 0`: at an end the foot is about to
    /// rotate.
    #[inline]
    pub fn contains(&self, x: f64) -> bool {
        self.margin(x) >= 0.0
    }

    /// Signed distance \[m\] from `x` to the nearer end: positive inside, 0 on an end,
    /// negative outside. NaN for a NaN `x`.
    #[inline]
    pub fn margin(&self, x: f64) -> f64 {
        (x - self.min).min(self.max - x)
    }
}

/// How many points a [`SupportPolygon`] takes by default: 32, enough for the outlines
/// of both feet with room to spare (a rectangular foot has 4 corners).
pub const DEFAULT_POLYGON_CAPACITY: usize = 32;

/// The support polygon (\[4.8\] in the ground plane): the convex hull of the contact
/// points, or of the outline corners of the feet in contact, `[x, y]` \[m\].
///
/// Allocation-free: it holds at most `N` points (default
/// [`DEFAULT_POLYGON_CAPACITY`]) in a fixed array; [`SupportPolygon::new`] rejects
/// more. For double support pass the corners of both feet,
/// `SupportPolygon::new([left, right].as_flattened())`.
///
/// The hull is built with Andrew's monotone chain: vertices counter-clockwise, no
/// repeated or collinear vertices. Degenerate cases are kept, not rejected: one
/// distinct point gives a point, collinear points give a segment. A degenerate polygon
/// has no inside: its margin is minus the distance to it (0 on it, never positive) and
/// it contains only its own points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPolygon<const N: usize = DEFAULT_POLYGON_CAPACITY> {
    vertices: [[f64; 2]; N],
    len: usize,
}

/// `(b − a) × (c − a)`: positive when `a, b, c` turn counter-clockwise.
#[inline]
fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Distance from `p` to the segment `[a, b]` (0 exactly at either end).
#[inline]
fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
    let len2 = ex * ex + ey * ey;
    let t = if len2 > 0.0 {
        ((p[0] - a[0]) * ex + (p[1] - a[1]) * ey) / len2
    } else {
        0.0
    };
    let closest = if t <= 0.0 {
        a
    } else if t >= 1.0 {
        b
    } else {
        [a[0] + t * ex, a[1] + t * ey]
    };
    hypot(p[0] - closest[0], p[1] - closest[1])
}

/// Sorts the distinct points of `pts` lexicographically and writes their convex hull
/// into `out` (counter-clockwise), returning its size. `out` and `scratch` hold at
/// least `pts.len()` points each: each chain is a subsequence of the distinct points.
fn monotone_chain(pts: &mut [[f64; 2]], out: &mut [[f64; 2]], scratch: &mut [[f64; 2]]) -> usize {
    // −0.0 would sort before +0.0 (`total_cmp`) and break the lexicographic order.
    for p in pts.iter_mut() {
        *p = [p[0] + 0.0, p[1] + 0.0];
    }
    pts.sort_unstable_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    // Remove exact duplicates (adjacent once sorted).
    let mut n = 0;
    for i in 0..pts.len() {
        if n == 0 || pts[i] != pts[n - 1] {
            pts[n] = pts[i];
            n += 1;
        }
    }
    if n <= 2 {
        out[..n].copy_from_slice(&pts[..n]);
        return n;
    }
    // Lower chain (left to right) into `out`, upper chain (right to left) into
    // `scratch`; a vertex is kept only on a strict left turn.
    let lower = half_hull(pts[..n].iter().copied(), out);
    let upper = half_hull(pts[..n].iter().rev().copied(), scratch);
    // Each chain ends where the other starts: drop the last point of each.
    out[lower - 1..lower + upper - 2].copy_from_slice(&scratch[..upper - 1]);
    lower + upper - 2
}

/// One monotone chain of Andrew's algorithm over points sorted along the chain.
fn half_hull(points: impl Iterator<Item = [f64; 2]>, buf: &mut [[f64; 2]]) -> usize {
    let mut k = 0;
    for p in points {
        // Kept only on a strict left turn; a NaN turn (coordinates whose differences
        // overflow) is not one.
        while k >= 2
            && cross(buf[k - 2], buf[k - 1], p).partial_cmp(&0.0)
                != Some(core::cmp::Ordering::Greater)
        {
            k -= 1;
        }
        buf[k] = p;
        k += 1;
    }
    k
}

impl<const N: usize> SupportPolygon<N> {
    /// The convex hull of `points` \[m\] (any order, repeats allowed).
    ///
    /// # Errors
    /// [`Error::Empty`] without points, [`Error::OutOfRange`] for more than `N`
    /// points, [`Error::NotFinite`].
    pub fn new(points: &[[f64; 2]]) -> Result<Self> {
        if points.is_empty() {
            return Err(Error::Empty {
                parameter: "points",
            });
        }
        if points.len() > N {
            return Err(Error::OutOfRange {
                parameter: "points.len()",
                value: points.len() as f64,
                accepted: Interval::closed(1.0, N as f64),
            });
        }
        for p in points {
            finite("points", p[0])?;
            finite("points", p[1])?;
        }
        let mut pts = [[0.0; 2]; N];
        pts[..points.len()].copy_from_slice(points);
        let (mut hull, mut scratch) = ([[0.0; 2]; N], [[0.0; 2]; N]);
        let len = monotone_chain(&mut pts[..points.len()], &mut hull, &mut scratch);
        Ok(Self {
            vertices: hull,
            len,
        })
    }

    /// The convex hull of any number of `points` \[m\], sorted on the heap; the hull
    /// itself must have at most `N` vertices.
    ///
    /// # Errors
    /// As [`SupportPolygon::new`], with [`Error::OutOfRange`] when the hull has more
    /// than `N` vertices.
    #[cfg(feature = "alloc")]
    pub fn from_many(points: &[[f64; 2]]) -> Result<Self> {
        let hull = convex_hull(points)?;
        Self::new(&hull).map_err(|e| match e {
            Error::OutOfRange {
                value, accepted, ..
            } => Error::OutOfRange {
                parameter: "convex hull vertex count",
                value,
                accepted,
            },
            other => other,
        })
    }

    /// The hull's vertices, counter-clockwise \[m\]: 1 (a point), 2 (a segment) or more.
    #[inline]
    pub fn vertices(&self) -> &[[f64; 2]] {
        &self.vertices[..self.len]
    }

    /// Whether the polygon is a point or a segment (it has no inside).
    #[inline]
    pub fn is_degenerate(&self) -> bool {
        self.len < 3
    }

    /// Whether `p` \[m\] is in the polygon, boundary included. Always agrees with
    /// `margin(p) >= 0`. The strict ZMP criterion is `margin(p) > 0`.
    #[inline]
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self.len {
            0 => false,
            1 | 2 => self.distance_outside(p) == 0.0,
            _ => self.inside(p),
        }
    }

    /// Signed distance \[m\] from `p` to the polygon's boundary: positive inside (the
    /// stability margin of the ZMP criterion), 0 on the boundary, negative outside
    /// (minus the distance to the polygon). For a point or a segment, minus the
    /// distance to it. NaN for a NaN `p`.
    pub fn margin(&self, p: [f64; 2]) -> f64 {
        if p[0].is_nan() || p[1].is_nan() {
            return f64::NAN;
        }
        if self.len >= 3 && self.inside(p) {
            let v = self.vertices();
            let mut m = f64::INFINITY;
            for i in 0..v.len() {
                let (a, b) = (v[i], v[(i + 1) % v.len()]);
                m = m.min(cross(a, b, p) / hypot(b[0] - a[0], b[1] - a[1]));
            }
            m
        } else {
            let d = self.distance_outside(p);
            // Strictly negative outside a proper polygon, even if the distance rounds to 0.
            if self.len >= 3 {
                -d.max(f64::MIN_POSITIVE)
            } else {
                -d
            }
        }
    }

    /// All edges turn left of `p` (or pass through it).
    #[inline]
    fn inside(&self, p: [f64; 2]) -> bool {
        let v = self.vertices();
        (0..v.len()).all(|i| cross(v[i], v[(i + 1) % v.len()], p) >= 0.0)
    }

    /// Distance from `p` to the nearest edge (or the point, for one vertex).
    fn distance_outside(&self, p: [f64; 2]) -> f64 {
        let v = self.vertices();
        match v.len() {
            0 => f64::INFINITY,
            1 => hypot(p[0] - v[0][0], p[1] - v[0][1]),
            2 => segment_distance(p, v[0], v[1]),
            n => (0..n)
                .map(|i| segment_distance(p, v[i], v[(i + 1) % n]))
                .fold(f64::INFINITY, f64::min),
        }
    }
}

/// The convex hull of any number of points \[m\] (Andrew's monotone chain), its
/// vertices counter-clockwise without repeats or collinear points.
///
/// # Errors
/// [`Error::Empty`], [`Error::NotFinite`].
#[cfg(feature = "alloc")]
pub fn convex_hull(points: &[[f64; 2]]) -> Result<alloc::vec::Vec<[f64; 2]>> {
    if points.is_empty() {
        return Err(Error::Empty {
            parameter: "points",
        });
    }
    for p in points {
        finite("points", p[0])?;
        finite("points", p[1])?;
    }
    let mut pts = points.to_vec();
    let mut out = alloc::vec![[0.0; 2]; points.len()];
    let mut scratch = out.clone();
    let len = monotone_chain(&mut pts, &mut out, &mut scratch);
    out.truncate(len);
    Ok(out)
}

/// The four corners \[m\] of a rectangular foot sole, counter-clockwise from the rear
/// right: centred on `centre` \[m\], turned by `yaw` \[rad\] about z, `length` \[m\]
/// along the foot and `width` \[m\] across it (the Dany walker's feet are about
/// 0.10 × 0.06 m).
///
/// # Errors
/// [`Error::NotFinite`], [`Error::OutOfRange`] for a negative length or width.
pub fn foot_corners(centre: [f64; 2], yaw: f64, length: f64, width: f64) -> Result<[[f64; 2]; 4]> {
    finite("centre", centre[0])?;
    finite("centre", centre[1])?;
    finite("yaw", yaw)?;
    non_negative("length", length)?;
    non_negative("width", width)?;
    let (c, s) = (cos(yaw), sin(yaw));
    let corner = |u: f64, v: f64| [centre[0] + c * u - s * v, centre[1] + s * u + c * v];
    let (hl, hw) = (0.5 * length, 0.5 * width);
    Ok([
        corner(-hl, -hw),
        corner(hl, -hw),
        corner(hl, hw),
        corner(-hl, hw),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_square_hand_cases() {
        let sq =
            SupportPolygon::<8>::new(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0], [0.5, 0.5]])
                .unwrap();
        assert_eq!(
            sq.vertices(),
            &[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        );
        assert!((sq.margin([0.5, 0.5]) - 0.5).abs() < 1e-15);
        assert!((sq.margin([0.25, 0.5]) - 0.25).abs() < 1e-15);
        assert!((sq.margin([2.0, 0.5]) + 1.0).abs() < 1e-15);
        assert!((sq.margin([2.0, 2.0]) + 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(sq.margin([1.0, 0.3]), 0.0);
        assert!(sq.contains([1.0, 0.3]) && !sq.contains([1.0 + 1e-12, 0.3]));
    }

    #[test]
    fn coordinates_whose_differences_overflow_do_not_panic() {
        let pts = [[1e308, 1e308], [-1e308, -1e308], [1e308, -1e308]];
        let poly = SupportPolygon::<4>::new(&pts).unwrap();
        assert!(poly.vertices().len() <= 3);
    }

    #[test]
    fn negative_zero_coordinates_keep_the_hull() {
        // −0.0 sorted before +0.0 broke the monotone chain and dropped the vertex (0, 0).
        let poly =
            SupportPolygon::<8>::new(&[[-0.0, 1.0], [0.0, 0.0], [0.0, 2.0], [1.0, 1.0]]).unwrap();
        // The hull is the triangle (0, 0), (1, 1), (0, 2) ((0, 1) lies on its edge).
        assert_eq!(poly.vertices().len(), 3);
        assert!(poly.vertices().contains(&[0.0, 0.0]));
        assert!(poly.contains([0.05, 0.5]));
    }

    #[test]
    fn degenerate_polygons() {
        let pt = SupportPolygon::<4>::new(&[[0.1, 0.2], [0.1, 0.2]]).unwrap();
        assert_eq!(pt.vertices(), &[[0.1, 0.2]]);
        assert!(pt.is_degenerate() && pt.contains([0.1, 0.2]) && !pt.contains([0.1, 0.21]));
        assert!((pt.margin([0.1, 0.25]) + 0.05).abs() < 1e-15);

        let seg = SupportPolygon::<4>::new(&[[0.0, 0.0], [2.0, 0.0], [1.0, 0.0]]).unwrap();
        assert_eq!(seg.vertices(), &[[0.0, 0.0], [2.0, 0.0]]);
        assert!(seg.contains([1.5, 0.0]) && seg.contains([2.0, 0.0]) && !seg.contains([1.0, 0.1]));
        assert!((seg.margin([1.0, -0.5]) + 0.5).abs() < 1e-15);
        assert!((seg.margin([3.0, 0.0]) + 1.0).abs() < 1e-15);
    }

    #[test]
    fn capacity_and_bad_points() {
        let pts = [[0.0, 0.0]; 5];
        assert!(matches!(
            SupportPolygon::<4>::new(&pts),
            Err(Error::OutOfRange {
                parameter: "points.len()",
                ..
            })
        ));
        assert!(matches!(
            SupportPolygon::<4>::new(&[]),
            Err(Error::Empty {
                parameter: "points"
            })
        ));
        assert!(matches!(
            SupportPolygon::<4>::new(&[[f64::NAN, 0.0]]),
            Err(Error::NotFinite {
                parameter: "points",
                ..
            })
        ));
        assert!(SupportInterval::new(0.1, -0.1).is_err());
    }

    #[test]
    fn full_capacity_convex_input() {
        // Every point a hull vertex, exactly filling the capacity.
        let mut pts = [[0.0; 2]; 16];
        for (i, p) in pts.iter_mut().enumerate() {
            let a = i as f64 * core::f64::consts::TAU / 16.0;
            *p = [cos(a), sin(a)];
        }
        let poly = SupportPolygon::<16>::new(&pts).unwrap();
        assert_eq!(poly.vertices().len(), 16);
    }

    #[test]
    fn interval_margin() {
        let s = SupportInterval::new(-0.04, 0.06).unwrap();
        assert!((s.margin(0.0) - 0.04).abs() < 1e-15);
        assert!((s.margin(0.05) - 0.01).abs() < 1e-15);
        assert!((s.margin(0.08) + 0.02).abs() < 1e-15);
        assert!(s.contains(0.06) && !s.contains(-0.05));
    }
}
