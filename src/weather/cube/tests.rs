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
        let hz: Vec<f64> = (0..nlev as usize)
            .map(|k| c.mix_z(&corners, k).unwrap())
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

/// A 6×7 cube over 3 times and 20 levels whose fields vary with every coordinate and carry a
/// hashed ripple (so no value lies on a round fixed-point grid): the 16-bit test's data.
fn rippled_cube() -> Cube {
    let axes = CubeAxes {
        lat0_deg: 35.0,
        dlat_deg: 0.5,
        nlat: 6,
        lon0_deg: -80.0,
        dlon_deg: 0.5,
        nlon: 7,
        lon_wraps: false,
    };
    let times = vec![0.0, 10_800.0, 21_600.0];
    let nlev = 20;
    let levels: Vec<f64> = (0..nlev).map(|k| 100_000.0 * 0.82f64.powi(k)).collect();
    let ripple = |n: usize| {
        let h = (n as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
        h as f64 / f64::from(1u32 << 24) - 0.5
    };
    let mut data = Vec::new();
    for t in 0..3 {
        for i in 0..6 {
            for j in 0..7 {
                for k in 0..nlev as usize {
                    let n = ((t * 6 + i) * 7 + j) * 20 + k;
                    let (fi, fj, ft) = (i as f64, j as f64, t as f64);
                    let z = 1500.0 * k as f64 + 40.0 * fi - 25.0 * fj + 10.0 * ft + ripple(n);
                    let u = 5.0 + 2.0 * k as f64 + 3.0 * fi + ft + ripple(n + 7);
                    let v = -4.0 + 1.5 * fj - 0.5 * k as f64 + ripple(n + 13);
                    let temp = 288.0 - 5.0 * k as f64 + 0.7 * fj + ripple(n + 29);
                    data.extend([z, u, v, temp].map(|x| x as f32));
                }
            }
        }
    }
    Cube::new(axes, times, levels, data, vec![0.0; 42], None, None).unwrap()
}

#[test]
fn sixteen_bit_fields_round_within_half_a_step_and_give_the_same_air() {
    let f32_cube = rippled_cube();
    let mut q = f32_cube.clone();
    assert!(!q.is_compact() && q.compact_step(0, 0).is_none());
    q.compact().unwrap();
    assert!(q.is_compact());
    // Half the bytes (plus the per-level scale: 20 levels × 4 fields × 16 bytes).
    assert_eq!(
        q.field_bytes(),
        f32_cube.field_bytes() / 2 + 20 * 4 * 16,
        "16-bit storage"
    );
    // Every node within half a step of its f32 value (plus the f32 rounding of `node`).
    let nlev = 20;
    let mut max_step = [0.0f64; 4];
    for k in 0..nlev {
        for (f, m) in max_step.iter_mut().enumerate() {
            let step = q.compact_step(k, f).unwrap();
            // The step of a level and field is its range over 2 · 32 767.
            let vals: Vec<f64> = (0..3)
                .flat_map(|t| (0..6).flat_map(move |i| (0..7).map(move |j| (t, i, j))))
                .map(|(t, i, j)| f64::from(f32_cube.node(t, i, j, k, f).unwrap()))
                .collect();
            let lo = vals.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!((step - (hi - lo) / 65_534.0).abs() <= 1e-12 * hi.abs().max(1.0));
            *m = m.max(step);
            for t in 0..3 {
                for i in 0..6 {
                    for j in 0..7 {
                        let a = f64::from(f32_cube.node(t, i, j, k, f).unwrap());
                        let b = f64::from(q.node(t, i, j, k, f).unwrap());
                        let ulp = a.abs() * f64::from(f32::EPSILON);
                        assert!((a - b).abs() <= 0.5 * step + ulp, "{t} {i} {j} {k} {f}");
                    }
                }
            }
        }
    }
    // The air anywhere: u = a + f (b − a) between the bracketing levels, each blend within half
    // a step, and the fraction f moved by the heights' rounding, ≤ step_z / Δz: so |Δu| ≤
    // step_u/2 + |Δu/Δz| step_z, with Δu/Δz ≤ 2/1500 per m here (v, T smaller); ln p the same
    // way with |Δ ln p| = ln(1/0.82) per level.
    let dz_min = 1500.0 - 2.0 * 65.0;
    let grad = 2.0 / dz_min;
    let tol_u = 0.5 * max_step[1] + grad * max_step[0] + 1e-9;
    let tol_t = 0.5 * max_step[3] + 5.5 / dz_min * max_step[0] + 1e-9;
    let tol_lnp = (1.0f64 / 0.82).ln() / dz_min * max_step[0] + 1e-12;
    let mut worst = 0.0f64;
    for n in 0..4000 {
        let (t, lat, lon) = (
            (n % 97) as f64 * 21_600.0 / 96.0,
            35.0 + (n % 37) as f64 * 2.5 / 36.0,
            -80.0 + (n % 41) as f64 * 3.0 / 40.0,
        );
        let alt = -800.0 + 7.1 * n as f64;
        match (
            f32_cube.air_at(t, lat, lon, alt),
            q.air_at(t, lat, lon, alt),
        ) {
            (Ok(a), Ok(b)) => {
                worst = worst.max((a.u_mps - b.u_mps).abs());
                assert!((a.u_mps - b.u_mps).abs() <= tol_u, "u at {n}");
                assert!((a.v_mps - b.v_mps).abs() <= tol_u, "v at {n}");
                assert!(
                    (a.temperature_k - b.temperature_k).abs() <= tol_t,
                    "T at {n}"
                );
                assert!(
                    (a.pressure_pa / b.pressure_pa).ln().abs() <= tol_lnp,
                    "p at {n}"
                );
            }
            (Err(_), Err(_)) => {}
            // Only within a rounding of the top level or the margin below the lowest.
            (a, b) => panic!("coverage differs at {n} (alt {alt}): {a:?} vs {b:?}"),
        }
    }
    // The bound is met with room, not by luck of the sample: the rounding shows, tiny.
    assert!(worst > 0.0 && worst < 0.01, "{worst}");
}

#[test]
fn sixteen_bit_heights_that_would_cross_leave_the_cube_as_it_was() {
    // Two columns; level 0 spans 0..10 000 m and level 1 2 000..12 000 m over them, so both
    // round in steps of 10 000 / 65 534 = 0.152 59 m. In the second column the two levels lie
    // 1 mm apart (5 000 and 5 000.001 m, f32 5 000.000 98): level 0 rounds to its offset 5 000
    // (q = 0), level 1 to 7 000 − 13 107 × 0.152 59 = 4 999.97 m (q = round(−13 106.79)) —
    // below level 0.
    let axes = CubeAxes {
        lat0_deg: 0.0,
        dlat_deg: 1.0,
        nlat: 2,
        lon0_deg: 0.0,
        dlon_deg: 1.0,
        nlon: 2,
        lon_wraps: false,
    };
    let z = [
        [0.0, 2_000.0],
        [5_000.0, 5_000.001],
        [10_000.0, 12_000.0],
        [7.0e3, 9.0e3],
    ];
    let data: Vec<f32> = z
        .iter()
        .flat_map(|c| [c[0], 1.0, 2.0, 280.0, c[1], 3.0, 4.0, 270.0])
        .map(|x| x as f32)
        .collect();
    let levels = vec![100_000.0, 80_000.0];
    let mut c = Cube::new(axes, vec![0.0], levels, data, vec![0.0; 4], None, None).unwrap();
    let before = c.air_at(0.0, 0.0, 1.0, 5_000.000_5);
    assert!(before.is_ok());
    let e = c.compact().unwrap_err();
    assert!(
        e.contains("would not increase from level 0 to 1 in column 1"),
        "{e}"
    );
    assert!(!c.is_compact());
    assert_eq!(c.air_at(0.0, 0.0, 1.0, 5_000.000_5), before);
}
