//! Reading the shipped zone files (`zones/*.geojson`) and measuring footprints, for
//! `tests/shipped_zones.rs` and `tests/shipped_zones_real_data.rs`. Uses the geojson and geo
//! crates directly, independent of the crate's own zone loader.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use geo::{
    Closest, ClosestPoint, Coord, Densify, Destination, Distance, Euclidean, Geodesic,
    GeodesicArea, LineString, MultiPolygon, Orient, Point, Polygon, orient::Direction,
};

/// WGS-84 semi-major axis, m, and first eccentricity squared (NIMA TR8350.2 table 3.1).
const WGS84_A_M: f64 = 6_378_137.0;
const WGS84_E2: f64 = 6.694_379_990_14e-3;

/// One feature of a shipped zone file.
pub struct ShippedZone {
    pub file: String,
    pub id: String,
    pub properties: serde_json::Map<String, serde_json::Value>,
    pub geometry: geojson::Geometry,
}

impl ShippedZone {
    pub fn str_prop(&self, key: &str) -> &str {
        self.properties
            .get(key)
            .and_then(|v| v.as_str())
            .unwrap_or_else(|| panic!("{} {}: no string property {key}", self.file, self.id))
    }

    pub fn f64_prop(&self, key: &str) -> f64 {
        self.properties
            .get(key)
            .and_then(|v| v.as_f64())
            .unwrap_or_else(|| panic!("{} {}: no number property {key}", self.file, self.id))
    }

    /// The footprint as polygons in (lon, lat) degrees; a circle (Point + radius_m) becomes a
    /// 720-gon built with WGS-84 geodesic destinations (chord sag ≤ 0.6 m for 30 NM).
    pub fn footprint(&self) -> MultiPolygon<f64> {
        match &self.geometry.value {
            geojson::GeometryValue::Point { coordinates: c } => {
                let r = self.f64_prop("radius_m");
                MultiPolygon(vec![geodesic_circle(c[0], c[1], r, 720)])
            }
            geojson::GeometryValue::Polygon { .. } => {
                let p = Polygon::<f64>::try_from(&self.geometry)
                    .unwrap_or_else(|e| panic!("{}: {e}", self.id));
                MultiPolygon(vec![p])
            }
            geojson::GeometryValue::MultiPolygon { .. } => {
                MultiPolygon::<f64>::try_from(&self.geometry)
                    .unwrap_or_else(|e| panic!("{}: {e}", self.id))
            }
            other => panic!("{}: unexpected geometry {other:?}", self.id),
        }
    }

    pub fn single_footprint(&self) -> Polygon<f64> {
        let mp = self.footprint();
        assert_eq!(mp.0.len(), 1, "{}: expected one polygon", self.id);
        mp.0[0].clone()
    }
}

pub fn zones_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("zones")
}

/// Every feature of every `zones/*.geojson`, files in name order.
pub fn shipped_zones() -> Vec<ShippedZone> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(zones_dir())
        .expect("zones/ exists")
        .map(|e| e.expect("dir entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "geojson"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no zones/*.geojson");
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable zone file");
        let gj: geojson::GeoJson = text
            .parse()
            .unwrap_or_else(|e| panic!("{}: not GeoJSON: {e}", f.display()));
        let geojson::GeoJson::FeatureCollection(fc) = gj else {
            panic!("{}: not a FeatureCollection", f.display());
        };
        let file = f.file_name().expect("name").to_string_lossy().into_owned();
        for feat in fc.features {
            let properties = feat.properties.clone().expect("feature has properties");
            let id = properties
                .get("id")
                .and_then(|v| v.as_str())
                .unwrap_or_else(|| panic!("{file}: a feature has no string id"))
                .to_string();
            let geometry = feat
                .geometry
                .unwrap_or_else(|| panic!("{file} {id}: no geometry"));
            out.push(ShippedZone {
                file: file.clone(),
                id,
                properties,
                geometry,
            });
        }
    }
    out
}

pub fn zone(id: &str) -> ShippedZone {
    shipped_zones()
        .into_iter()
        .find(|z| z.id == id)
        .unwrap_or_else(|| panic!("no shipped zone {id}"))
}

/// A closed `n`-gon on the WGS-84 geodesic circle of `radius_m` about (lon, lat), counter-clockwise.
pub fn geodesic_circle(lon: f64, lat: f64, radius_m: f64, n: usize) -> Polygon<f64> {
    let c = Point::new(lon, lat);
    let mut ring: Vec<Coord<f64>> = (0..n)
        .map(|i| {
            // Bearings clockwise from north; reversed below for a counter-clockwise ring.
            let bearing = 360.0 * i as f64 / n as f64;
            Geodesic.destination(c, bearing, radius_m).0
        })
        .collect();
    ring.reverse();
    ring.push(ring[0]);
    Polygon::new(LineString(ring), vec![])
}

/// Geodesic (WGS-84) area of a footprint, m². The rings are first wound the Simple Features way
/// (exterior counter-clockwise), which geo's Karney area assumes: a clockwise exterior would
/// measure the rest of the earth.
pub fn area_m2(mp: &MultiPolygon<f64>) -> f64 {
    mp.orient(Direction::Default).geodesic_area_unsigned()
}

/// A local plane about latitude `lat0_deg`: x east, y north, metres, with the WGS-84 prime-vertical
/// and meridian radii of curvature at `lat0_deg` (equirectangular; distances between nearby
/// points within ~60 km of the origin are right to ≲ 1 %, more than enough to compare two
/// outlines a few hundred metres apart).
pub struct LocalPlane {
    lon0: f64,
    lat0: f64,
    m_per_deg_lon: f64,
    m_per_deg_lat: f64,
}

impl LocalPlane {
    pub fn new(lon0: f64, lat0: f64) -> Self {
        let phi = lat0.to_radians();
        let w = (1.0 - WGS84_E2 * phi.sin().powi(2)).sqrt();
        let n = WGS84_A_M / w;
        let m = WGS84_A_M * (1.0 - WGS84_E2) / w.powi(3);
        Self {
            lon0,
            lat0,
            m_per_deg_lon: n * phi.cos() * std::f64::consts::PI / 180.0,
            m_per_deg_lat: m * std::f64::consts::PI / 180.0,
        }
    }

    pub fn project(&self, ls: &LineString<f64>) -> LineString<f64> {
        ls.coords()
            .map(|c| Coord {
                x: (c.x - self.lon0) * self.m_per_deg_lon,
                y: (c.y - self.lat0) * self.m_per_deg_lat,
            })
            .collect()
    }
}

/// Largest distance from a point of `a` (densified every 20 m) to the outline `b`, m.
fn directed_m(a: &LineString<f64>, b: &LineString<f64>) -> f64 {
    let dense = Euclidean.densify(a, 20.0);
    dense
        .points()
        .map(|p| match b.closest_point(&p) {
            Closest::Intersection(q) | Closest::SinglePoint(q) => Euclidean.distance(p, q),
            Closest::Indeterminate => f64::INFINITY,
        })
        .fold(0.0, f64::max)
}

/// Hausdorff distance between the exterior outlines of two footprints, m.
pub fn hausdorff_m(a: &Polygon<f64>, b: &Polygon<f64>) -> f64 {
    let c = a.exterior().0[0];
    let plane = LocalPlane::new(c.x, c.y);
    let pa = plane.project(a.exterior());
    let pb = plane.project(b.exterior());
    directed_m(&pa, &pb).max(directed_m(&pb, &pa))
}

/// Even-odd point in ring (boundary points count either way; used away from boundaries).
pub fn ring_contains(ring: &LineString<f64>, lon: f64, lat: f64) -> bool {
    let mut inside = false;
    for w in ring.0.windows(2) {
        let (a, b) = (w[0], w[1]);
        if (a.y > lat) != (b.y > lat) && lon < a.x + (lat - a.y) * (b.x - a.x) / (b.y - a.y) {
            inside = !inside;
        }
    }
    inside
}
