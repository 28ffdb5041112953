//! Zone geometry on load: circles to polygons, long edges densified along great circles, and
//! longitudes unwrapped across the antimeridian. Coordinates are `[lon, lat]` degrees.

use geo::{Destination, Geodesic, Haversine, InterpolatePoint, Point};

/// Vertices of a circle polygon. The polygon is *circumscribed* (its edges touch the circle from
/// outside, so it never misses an entry); its largest distance from the circle, at a vertex, is
/// r (1/cos(π/n) − 1), which for n = 72 is 0.095 % of the radius (< 0.1 %, the schema's promise).
pub const CIRCLE_VERTICES: usize = 72;

/// Tolerance of the great-circle densification, m: every straight longitude/latitude edge stays
/// within this distance of the great circle through its ends.
pub const DENSIFY_TOLERANCE_M: f64 = 1.0;

/// A closed ring (first = last) approximating the circle of `radius_m` about `center` (lon, lat),
/// with vertices at geodesic (WGS 84, Karney 2013 via geographiclib) destination points.
pub fn circle_ring(center: [f64; 2], radius_m: f64) -> Vec<[f64; 2]> {
    let n = CIRCLE_VERTICES;
    let step = 360.0 / n as f64;
    // Circumscribed polygon: vertices at r / cos(π/n), edge midpoints at r (plane geometry; the
    // curvature correction is of order (r/R)², negligible below thousands of km).
    let r_vertex = radius_m / (std::f64::consts::PI / n as f64).cos();
    let c = Point::new(center[0], center[1]);
    let mut ring: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let p = Geodesic.destination(c, i as f64 * step, r_vertex);
            [p.x(), p.y()]
        })
        .collect();
    unwrap_ring(&mut ring);
    if let Some(&first) = ring.first() {
        ring.push(first);
    }
    ring
}

/// Shifts longitudes by multiples of 360° so that no edge spans more than 180°: a ring written
/// as 179 → −179 becomes 179 → 181. Returns the net longitude change around the ring (0 unless
/// the ring encircles a pole).
pub fn unwrap_ring(ring: &mut [[f64; 2]]) -> f64 {
    let mut prev: Option<f64> = None;
    for c in ring.iter_mut() {
        if let Some(p) = prev {
            while c[0] - p > 180.0 {
                c[0] -= 360.0;
            }
            while c[0] - p < -180.0 {
                c[0] += 360.0;
            }
        }
        prev = Some(c[0]);
    }
    match (ring.first(), ring.last()) {
        (Some(f), Some(l)) => l[0] - f[0],
        _ => 0.0,
    }
}

/// Inserts points along each edge of a closed ring until every straight lon/lat edge is within
/// [`DENSIFY_TOLERANCE_M`] of the great circle (spherical, haversine intermediate point) between
/// its ends: recursive bisection at the great-circle midpoint.
pub fn densify_ring(ring: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out = Vec::with_capacity(ring.len());
    for w in ring.windows(2) {
        if let [a, b] = w {
            out.push(*a);
            bisect(*a, *b, 0, &mut out);
        }
    }
    if let Some(&last) = ring.last() {
        out.push(last);
    }
    out
}

fn bisect(a: [f64; 2], b: [f64; 2], depth: u32, out: &mut Vec<[f64; 2]>) {
    // Edges under ~2 km deviate from the great circle by millimetres: skip the trigonometry.
    let mid_lat = 0.5 * (a[1] + b[1]);
    let kx = 111_320.0 * mid_lat.to_radians().cos();
    let dx = (b[0] - a[0]) * kx;
    let dy = (b[1] - a[1]) * 110_574.0;
    if depth > 16 || dx * dx + dy * dy < 2000.0 * 2000.0 {
        return;
    }
    let m = Haversine.point_at_ratio_between(Point::new(a[0], a[1]), Point::new(b[0], b[1]), 0.5);
    let mut mlon = m.x();
    let ref_lon = 0.5 * (a[0] + b[0]);
    while mlon - ref_lon > 180.0 {
        mlon -= 360.0;
    }
    while mlon - ref_lon < -180.0 {
        mlon += 360.0;
    }
    let ex = (mlon - ref_lon) * kx;
    let ey = (m.y() - mid_lat) * 110_574.0;
    if ex * ex + ey * ey <= DENSIFY_TOLERANCE_M * DENSIFY_TOLERANCE_M {
        return;
    }
    let mid = [mlon, m.y()];
    bisect(a, mid, depth + 1, out);
    out.push(mid);
    bisect(mid, b, depth + 1, out);
}

/// The area of a footprint on the WGS 84 ellipsoid, m², whatever the winding of its rings: each
/// polygon is first oriented (exterior counter-clockwise, holes clockwise), because geo's
/// geodesic area (Karney 2013, geographiclib) reads a clockwise exterior as the rest of the Earth
/// and `geodesic_area_unsigned` then gives the Earth's area minus the zone's (issue 15). Holes
/// are subtracted; the polygons of a MultiPolygon are added (overlaps count twice, like the
/// file's own polygons).
pub fn footprint_area_m2(footprint: &geo::MultiPolygon<f64>) -> f64 {
    use geo::GeodesicArea;
    use geo::orient::{Direction, Orient};
    footprint
        .0
        .iter()
        .map(|p| p.orient(Direction::Default).geodesic_area_signed().max(0.0))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::Distance;

    #[test]
    fn circle_vertices_are_within_0_1_percent_of_the_radius() {
        let c = [-77.0364, 38.8594];
        let r = 55_560.0; // 30 NM
        let ring = circle_ring(c, r);
        assert_eq!(ring.len(), CIRCLE_VERTICES + 1);
        assert_eq!(ring.first(), ring.last());
        let cp = Point::new(c[0], c[1]);
        for w in ring.windows(2) {
            let (a, b) = (Point::new(w[0][0], w[0][1]), Point::new(w[1][0], w[1][1]));
            let dv = Geodesic.distance(cp, a);
            assert!(dv >= r && dv < r * 1.001, "vertex at {dv}");
            let m = Point::new(0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()));
            let dm = Geodesic.distance(cp, m);
            assert!((dm - r).abs() < r * 0.001, "edge midpoint at {dm}");
        }
    }

    #[test]
    fn unwrap_across_the_antimeridian() {
        let mut ring = vec![
            [179.0, 0.0],
            [-179.0, 0.0],
            [-179.0, 1.0],
            [179.0, 1.0],
            [179.0, 0.0],
        ];
        assert_eq!(unwrap_ring(&mut ring), 0.0);
        assert_eq!(ring[1], [181.0, 0.0]);
        assert_eq!(ring[3], [179.0, 1.0]);
    }

    #[test]
    fn a_meridian_and_a_short_edge_get_no_vertices() {
        // A meridian is a great circle: the edge 40°N → 50°N along 0° is its own great circle
        // and needs no vertex. An edge of 0.03° of longitude along 60°N is 111 320 · cos 60° ·
        // 0.03 = 1 670 m long, under the 2 km below which no edge is bisected (at the equator's
        // scale, 3 340 m, it would be).
        for edge in [[[0.0, 40.0], [0.0, 50.0]], [[10.0, 60.0], [10.03, 60.0]]] {
            assert_eq!(densify_ring(&edge), edge.to_vec());
        }
    }

    #[test]
    fn long_edges_follow_the_great_circle() {
        // An east-west edge along 45°N over 20° of longitude: the great circle bulges poleward
        // (its vertex is at 45.44°N by Napier's rules: tan φ_max = tan 45° / cos 10°).
        let ring = vec![[0.0, 45.0], [20.0, 45.0], [20.0, 40.0], [0.0, 45.0]];
        let d = densify_ring(&ring);
        assert!(d.len() > ring.len() + 8);
        let top = d.iter().map(|c| c[1]).fold(f64::MIN, f64::max);
        let expected = (45f64.to_radians().tan() / 10f64.to_radians().cos())
            .atan()
            .to_degrees();
        assert!((top - expected).abs() < 1e-3, "{top} vs {expected}");
    }
}
