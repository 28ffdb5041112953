//! The zone files shipped in `zones/` follow the schema of DESIGN.md (Zones) and say what their
//! published definitions say. Self-contained: the comparisons with the FAA files are in
//! `shipped_zones_real_data.rs`.

mod support_zones;

use std::collections::BTreeSet;

use geo::{Contains, Distance, Geodesic, Point, Validation};
use support_zones::{ShippedZone, ring_contains, shipped_zones, zone};

/// One nautical mile and one statute mile, m (exact).
const NM_M: f64 = 1852.0;
const SM_M: f64 = 1609.344;

fn check_limit(z: &ShippedZone, key: &str) {
    let lim = z
        .properties
        .get(key)
        .and_then(|v| v.as_object())
        .unwrap_or_else(|| panic!("{}: no {key} object", z.id));
    let reference = lim.get("ref").and_then(|v| v.as_str());
    match reference {
        Some("UNL") => assert_eq!(key, "upper", "{}: UNL only as an upper limit", z.id),
        Some("SFC" | "AGL" | "MSL" | "STD") => {
            let value = lim.get("value").and_then(|v| v.as_f64());
            assert!(
                value.is_some_and(f64::is_finite),
                "{}: {key} needs a value",
                z.id
            );
            let uom = lim.get("uom").and_then(|v| v.as_str());
            assert!(
                matches!(uom, Some("ft" | "m" | "FL")),
                "{}: {key} uom {uom:?}",
                z.id
            );
            // FL and STD go together: a flight level is a pressure altitude.
            assert_eq!(
                uom == Some("FL"),
                reference == Some("STD"),
                "{}: {key} FL needs ref STD",
                z.id
            );
        }
        other => panic!("{}: {key} ref {other:?}", z.id),
    }
    if let Some(inc) = lim.get("inclusive") {
        assert!(
            inc.is_boolean(),
            "{}: {key}.inclusive must be a boolean",
            z.id
        );
    }
    for k in lim.keys() {
        assert!(
            ["value", "uom", "ref", "inclusive"].contains(&k.as_str()),
            "{}: unexpected key {k} in {key}",
            z.id
        );
    }
}

fn check_ring(z: &ShippedZone, ring: &[geojson::Position]) {
    assert!(ring.len() >= 4, "{}: a ring needs ≥ 4 positions", z.id);
    assert_eq!(ring.first(), ring.last(), "{}: ring not closed", z.id);
    for p in ring {
        assert_eq!(p.as_slice().len(), 2, "{}: positions are [lon, lat]", z.id);
        assert!((-180.0..=180.0).contains(&p[0]) && (-90.0..=90.0).contains(&p[1]));
        // 6 decimals (≈ 0.1 m) is the precision the generator writes.
        for v in p.as_slice() {
            assert!(
                ((v * 1e6).round() / 1e6 - v).abs() < 1e-9,
                "{}: {v} has more than 6 decimals",
                z.id
            );
        }
    }
}

#[test]
fn every_shipped_zone_has_the_schema_properties() {
    let zones = shipped_zones();
    assert!(
        zones.len() >= 8,
        "expected the 8 DC zones, found {}",
        zones.len()
    );
    let mut ids = BTreeSet::new();
    for z in &zones {
        assert!(ids.insert(z.id.clone()), "duplicate id {}", z.id);
        assert!(!z.str_prop("name").is_empty());
        let kind = z.str_prop("kind");
        assert!(
            kind == "restricted_airspace" || kind == "no_landing",
            "{}: kind {kind}",
            z.id
        );
        check_limit(z, "lower");
        check_limit(z, "upper");
        let t = z.f64_prop("threshold");
        assert!(t > 0.0 && t < 1.0, "{}: threshold {t} not in (0, 1)", z.id);
        let source = z.str_prop("source");
        assert!(
            source.len() > 40
                && (source.contains("FAA")
                    || source.contains("published")
                    || source.contains("NRHP")),
            "{}: source does not cite a publication: {source}",
            z.id
        );
        match &z.geometry.value {
            geojson::GeometryValue::Point { coordinates } => {
                let r = z.f64_prop("radius_m");
                assert!(r.is_finite() && r > 0.0, "{}: radius_m {r}", z.id);
                assert_eq!(coordinates.as_slice().len(), 2);
            }
            geojson::GeometryValue::Polygon { coordinates } => {
                for ring in coordinates {
                    check_ring(z, ring);
                }
                let poly = z.single_footprint();
                assert!(
                    poly.is_valid(),
                    "{}: invalid polygon: {:?}",
                    z.id,
                    poly.validation_errors()
                );
                // RFC 7946 §3.1.6: exterior rings counter-clockwise.
                assert!(
                    geo::Area::signed_area(&poly) > 0.0,
                    "{}: exterior ring is clockwise",
                    z.id
                );
            }
            geojson::GeometryValue::MultiPolygon { coordinates } => {
                for ring in coordinates.iter().flatten() {
                    check_ring(z, ring);
                }
                assert!(z.footprint().is_valid(), "{}: invalid multipolygon", z.id);
            }
            other => panic!("{}: geometry {other:?} is not in the schema", z.id),
        }
    }
}

#[test]
fn the_dc_zones_are_all_shipped() {
    let ids: BTreeSet<String> = shipped_zones().into_iter().map(|z| z.id).collect();
    for id in [
        "dc-sfra",
        "dc-frz",
        "p-56a",
        "p-56b",
        "p-40",
        "p-73",
        "chesapeake-bay",
        "dc-urban-core",
    ] {
        assert!(ids.contains(id), "{id} is not shipped");
    }
}

#[test]
fn sfra_and_frz_end_just_below_fl180_by_pressure() {
    for id in ["dc-sfra", "dc-frz"] {
        let z = zone(id);
        assert_eq!(
            z.properties["upper"],
            serde_json::json!({"value": 180, "uom": "FL", "ref": "STD", "inclusive": false}),
            "{id}"
        );
        assert_eq!(
            z.properties["lower"],
            serde_json::json!({"value": 0, "uom": "ft", "ref": "SFC"})
        );
        assert_eq!(z.str_prop("kind"), "restricted_airspace");
    }
}

#[test]
fn sfra_is_30_nm_about_the_dca_vor_dme() {
    let z = zone("dc-sfra");
    let geojson::GeometryValue::Point { coordinates: c } = &z.geometry.value else {
        panic!("the SFRA is a circle");
    };
    // 38°51'34"N 77°02'11"W (FDC NOTAM 4/9433).
    let lat = 38.0 + 51.0 / 60.0 + 34.0 / 3600.0;
    let lon = -(77.0 + 2.0 / 60.0 + 11.0 / 3600.0);
    assert!(
        (c[1] - lat).abs() < 1e-6 && (c[0] - lon).abs() < 1e-6,
        "centre {c:?}"
    );
    assert_eq!(z.f64_prop("radius_m"), 30.0 * NM_M);
}

#[test]
fn prohibited_areas_have_their_published_centres_radii_and_ceilings() {
    // (id, centre lat, centre lon, radius m, ceiling ft MSL, ceiling inclusive)
    let circles = [
        ("p-56b", (38, 55, 17), (77, 4, 1), 0.5 * SM_M, 18000.0, true),
        ("p-40", (39, 38, 53), (77, 28, 0), 3.0 * NM_M, 5000.0, false),
        ("p-73", (38, 42, 28), (77, 5, 10), 0.5 * SM_M, 1500.0, false),
    ];
    let dms =
        |(d, m, s): (i32, i32, i32)| f64::from(d) + f64::from(m) / 60.0 + f64::from(s) / 3600.0;
    for (id, la, lo, r, ceiling, inclusive) in circles {
        let z = zone(id);
        let geojson::GeometryValue::Point { coordinates: c } = &z.geometry.value else {
            panic!("{id} is a circle");
        };
        assert!(
            (c[1] - dms(la)).abs() < 1e-6 && (c[0] + dms(lo)).abs() < 1e-6,
            "{id}"
        );
        assert!((z.f64_prop("radius_m") - r).abs() < 1e-6, "{id}");
        let upper = z.properties["upper"].as_object().expect("upper");
        assert_eq!(upper["value"].as_f64(), Some(ceiling), "{id}");
        assert_eq!(upper["uom"], "ft");
        assert_eq!(upper["ref"], "MSL");
        assert_eq!(
            upper
                .get("inclusive")
                .and_then(|v| v.as_bool())
                .unwrap_or(true),
            inclusive,
            "{id}"
        );
    }
    let p56a = zone("p-56a");
    assert_eq!(
        p56a.properties["upper"],
        serde_json::json!({"value": 18000, "uom": "ft", "ref": "MSL"})
    );
}

#[test]
fn p56a_covers_the_white_house_the_mall_and_the_capitol() {
    let poly = zone("p-56a").single_footprint();
    // White House, Washington Monument, U.S. Capitol (published positions, to ~10 m).
    for (name, lon, lat) in [
        ("White House", -77.036_5, 38.897_7),
        ("Washington Monument", -77.035_3, 38.889_5),
        ("U.S. Capitol", -77.009_1, 38.889_9),
    ] {
        assert!(poly.contains(&Point::new(lon, lat)), "{name} not in P-56A");
    }
    // The Pentagon and Reagan National are outside it.
    assert!(!poly.contains(&Point::new(-77.056_3, 38.871_0)));
    assert!(!poly.contains(&Point::new(-77.040_2, 38.852_1)));
}

#[test]
fn frz_and_the_prohibited_areas_near_dc_lie_inside_the_sfra() {
    let centre = Point::new(
        -(77.0 + 2.0 / 60.0 + 11.0 / 3600.0),
        38.0 + 51.0 / 60.0 + 34.0 / 3600.0,
    );
    for id in ["dc-frz", "p-56a", "p-56b", "p-73"] {
        let fp = zone(id).footprint();
        for c in fp.0.iter().flat_map(|p| p.exterior().coords()) {
            let d = Geodesic.distance(centre, Point(*c));
            assert!(d < 30.0 * NM_M, "{id} vertex {c:?} is {d} m from DCA");
        }
    }
    // P-56A and P-56B are inside the FRZ.
    let frz = zone("dc-frz").single_footprint();
    for id in ["p-56a", "p-56b"] {
        for p in zone(id).footprint().0 {
            assert!(frz.contains(&p), "{id} not inside the FRZ");
        }
    }
    // The FRZ reaches 15 NM from DCA at most (its published arcs are 13 and 15 NM).
    for c in frz.exterior().coords() {
        let d = Geodesic.distance(centre, Point(*c)) / NM_M;
        assert!(d < 15.1, "FRZ vertex {c:?} at {d} NM");
    }
}

#[test]
fn no_landing_zones_hold_the_bay_and_the_district() {
    let bay = zone("chesapeake-bay");
    assert_eq!(bay.str_prop("kind"), "no_landing");
    let ring = bay.single_footprint().exterior().clone();
    // Open water of the bay (the Natural Earth check points) is inside...
    assert!(ring_contains(&ring, -76.10, 37.80));
    assert!(ring_contains(&ring, -76.40, 38.50));
    // ...the towns on either shore are not: Annapolis, Cambridge, Solomons, Cape Charles, Norfolk.
    for (name, lon, lat) in [
        ("Annapolis", -76.492, 38.978),
        ("Cambridge", -76.074, 38.563),
        ("Solomons", -76.454, 38.318),
        ("Cape Charles", -76.016, 37.264),
        ("Norfolk", -76.285, 36.851),
        ("Crisfield", -75.853, 37.983),
        // Islands and points that bound the open bay.
        ("Stevensville, Kent Island", -76.317, 38.981),
        ("Romancoke, Kent Island", -76.329, 38.874),
        ("St. Michaels", -76.224, 38.785),
        ("Tilghman Island", -76.335, 38.710),
        ("Calvert Cliffs nuclear plant", -76.442, 38.435),
        ("Chesapeake Beach", -76.534, 38.686),
        ("Ewell, Smith Island", -76.032, 37.995),
        ("Tangier (town)", -75.993, 37.826),
        ("Reedville", -76.275, 37.845),
        ("Deltaville", -76.335, 37.555),
        ("Hampton", -76.345, 37.030),
    ] {
        assert!(
            !ring_contains(&ring, lon, lat),
            "{name} is inside the bay zone"
        );
    }
    let core = zone("dc-urban-core");
    assert_eq!(core.str_prop("kind"), "no_landing");
    let poly = core.single_footprint();
    assert!(poly.contains(&Point::new(-77.03, 38.90)), "downtown DC");
    assert!(
        poly.contains(&Point::new(-77.056_3, 38.871_0)),
        "the Pentagon (Arlington)"
    );
    assert!(!poly.contains(&Point::new(-76.89, 38.99)), "Greenbelt, MD");
    // The ten-mile square: its sides are 10 statute miles within 0.5 %.
    let c = poly.exterior().0.clone();
    for w in c.windows(2) {
        let side = Geodesic.distance(Point(w[0]), Point(w[1]));
        assert!((side / (10.0 * SM_M) - 1.0).abs() < 0.005, "side {side} m");
    }
}
