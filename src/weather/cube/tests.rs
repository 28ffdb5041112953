use super::*;
use crate::atmosphere::R_EARTH;

/// A 3×3 cube, 2 times, 3 levels, with fields linear in every coordinate.
fn linear_cube() -> Cube {
    let axes = CubeAxes {
        lat0_deg: 10.0,
        dlat_deg: 1.0,
        nlat: 3,
        lon0_deg: 20.0,
        dlon_deg: 2.0,
        nlon: 3,
        lon_wraps: false,
    };
    let times = vec![0.0, 3600.0];
    let levels = vec![100_000.0, 50_000.0, 10_000.0];
    let mut data = Vec::new();
    for (ti, _) in times.iter().enumerate() {
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    let z = 1000.0 * k as f32 * 5.0 + 10.0 * i as f32 + 100.0 * ti as f32;
                    data.extend([
                        z,
                        1.0 + j as f32 + k as f32,
                        -(i as f32),
                        280.0 - k as f32 * 10.0,
                    ]);
                }
            }
        }
    }
    Cube::new(axes, times, levels, data, vec![0.0; 9], None, None).unwrap()
}

#[test]
fn grid_nodes_return_their_values() {
    let c = linear_cube();
    let a = c.air_at(0.0, 11.0, 22.0, 5010.0).unwrap();
    assert!((a.u_mps - 3.0).abs() < 1e-9);
    assert!((a.v_mps + 1.0).abs() < 1e-9);
    assert!((a.temperature_k - 270.0).abs() < 1e-9);
    assert!((a.pressure_pa - 50_000.0).abs() < 1e-6);
}

#[test]
fn pressure_is_log_linear_between_levels() {
    let c = linear_cube();
    // Halfway between level 0 (z 10 m at lat 11) and level 1 (5010 m).
    let a = c.air_at(0.0, 11.0, 22.0, 2510.0).unwrap();
    assert!((a.pressure_pa - (100_000.0f64 * 50_000.0).sqrt()).abs() < 1e-6);
    assert!((a.u_mps - 2.5).abs() < 1e-9);
}

#[test]
fn outside_is_out_of_coverage_not_clamped() {
    let c = linear_cube();
    assert!(c.air_at(0.0, 9.99, 22.0, 3000.0).is_err());
    assert!(c.air_at(0.0, 11.0, 24.01, 3000.0).is_err());
    assert!(c.air_at(3600.1, 11.0, 22.0, 3000.0).is_err());
    assert!(c.air_at(-0.1, 11.0, 22.0, 3000.0).is_err());
    assert!(c.air_at(0.0, 11.0, 22.0, 10_010.1).is_err());
    assert!(c.air_at(0.0, 11.0, 22.0, f64::NAN).is_err());
    assert!(c.air_at(0.0, 11.0, 22.0, 10.0 - 1001.0).is_err());
    assert!(c.air_at(3600.0, 12.0, 24.0, 10_120.0).is_ok());
}

#[test]
fn below_the_lowest_level_follows_the_standard_lapse_rate() {
    let c = linear_cube();
    let a = c.air_at(0.0, 10.0, 20.0, -500.0).unwrap();
    assert!((a.temperature_k - (280.0 + 3.25)).abs() < 1e-9);
    // Barometric formula over 500 m: about 6 % more pressure.
    assert!(
        a.pressure_pa > 105_000.0 && a.pressure_pa < 107_000.0,
        "{}",
        a.pressure_pa
    );
    assert!((a.u_mps - 1.0).abs() < 1e-12);
}

#[test]
fn crop_around_launch_is_the_cap_bounding_box() {
    // 3 h at 100 m/s = 1 080 km = 9.71° of latitude.
    let r = CropRegion::around_launch(39.0, -76.9, 1.0e9, 3.0 * 3600.0);
    assert!((r.lat_max_deg - 39.0 - 9.7124).abs() < 1e-3, "{r:?}");
    let dlon = ((1_080_000.0f64 / R_EARTH).sin() / 39f64.to_radians().cos())
        .asin()
        .to_degrees();
    assert!((r.lon_min_deg - (-76.9 - dlon)).abs() < 1e-9);
    assert!(r.time_end_unix_s - r.time_start_unix_s == 3.0 * 3600.0 + 7200.0);
    let polar = CropRegion::around_launch(85.0, 10.0, 0.0, 36_000.0);
    assert_eq!((polar.lon_min_deg, polar.lon_max_deg), (-180.0, 180.0));
    let dateline = CropRegion::around_launch(0.0, 179.0, 0.0, 3600.0);
    assert!(dateline.lon_min_deg > dateline.lon_max_deg);
}

/// A member's cached bracket gives the very numbers of a fresh location along a path that
/// crosses cells, forecast intervals and levels, up and down; terrain comes from the same
/// location, and without `pressure` no pressure is made.
#[test]
fn a_cached_bracket_gives_the_fresh_answer_everywhere() {
    let c = linear_cube();
    let mut b = Bracket::default();
    for n in 0..4000 {
        let s = n as f64 / 4000.0;
        let t = 3600.0 * s;
        let lat = 10.0 + 2.0 * (3.0 * s).fract();
        let lon = 20.0 + 4.0 * s;
        let alt = 9000.0 * (1.0 - (2.0 * s - 1.0).abs()) + 20.0;
        let fresh = c.air_at(t, lat, lon, alt).unwrap();
        let (cached, surface) = c.sample_at(&mut b, t, lat, lon, alt, Needs::ALL).unwrap();
        assert_eq!(fresh, cached, "{t} {lat} {lon} {alt}");
        assert_eq!(surface, Some(c.surface_at(t, lat, lon).unwrap()));
        let (lean, none) = c.sample_at(&mut b, t, lat, lon, alt, Needs::WIND).unwrap();
        assert!(lean.pressure_pa.is_nan() && none.is_none());
        assert_eq!(
            (lean.u_mps, lean.v_mps, lean.temperature_k),
            (fresh.u_mps, fresh.v_mps, fresh.temperature_k)
        );
    }
    // Leaving the cube is still refused with a warm bracket.
    assert!(
        c.sample_at(&mut b, 0.0, 9.0, 22.0, 3000.0, Needs::ALL)
            .is_err()
    );
    assert!(
        c.sample_at(&mut b, 4000.0, 11.0, 22.0, 3000.0, Needs::ALL)
            .is_err()
    );
}

/// The guessed-and-walked bracket equals a full linear scan even where the columns' heights
/// differ by several levels from the cube's mean.
#[test]
fn level_search_matches_a_full_scan() {
    let axes = CubeAxes {
        lat0_deg: 0.0,
        dlat_deg: 1.0,
        nlat: 2,
        lon0_deg: 0.0,
        dlon_deg: 1.0,
        nlon: 2,
        lon_wraps: false,
    };
    let nlev = 20;
    let levels: Vec<f64> = (0..nlev).map(|k| 100_000.0 * 0.8f64.powi(k)).collect();
    let mut data = Vec::new();
    for i in 0..2 {
        for j in 0..2 {
            for k in 0..nlev {
                let z = 1000.0 * k as f32 + 6000.0 * (i * 2 + j) as f32;
                data.extend([z, k as f32, (i + j) as f32, 250.0 + k as f32]);
            }
        }
    }
    let c = Cube::new(axes, vec![0.0], levels, data, vec![0.0; 4], None, None).unwrap();
    for n in 0..2000 {
        let (lat, lon) = ((n % 37) as f64 / 36.0, (n % 41) as f64 / 40.0);
        let alt = -900.0 + 37.0 * n as f64;
        let got = c.air_at(0.0, lat, lon, alt);
        let corners = c.locate(0.0, lat, lon).unwrap();
        let cols = c.columns_of(&corners).unwrap();
        let hz: Vec<f64> = (0..nlev as usize)
            .map(|k| Cube::mix_z(&cols, &corners.w, k))
            .collect();
        match hz.windows(2).position(|p| p[0] <= alt && alt <= p[1]) {
            Some(k) => {
                let f = (alt - hz[k]) / (hz[k + 1] - hz[k]);
                let want = k as f64 + f;
                let a = got.unwrap();
                assert!(
                    (a.u_mps - want).abs() < 1e-9,
                    "{lat} {lon} {alt}: {} vs {want}",
                    a.u_mps
                );
            }
            None if alt > hz[nlev as usize - 1] => assert!(got.is_err()),
            None => assert!(got.is_ok() == (alt >= hz[0] - BELOW_LOWEST_MARGIN_M)),
        }
    }
}
