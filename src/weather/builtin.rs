//! Built-in synthetic weather, so that habrisk runs with no download. It is *not* a forecast:
//! reports made on it say "synthetic weather — not valid for a flight decision".
//!
//! `midlatitude`: temperature, pressure and density of the US Standard Atmosphere 1976
//! ([`crate::atmosphere`]) with a winter mid-latitude wind profile, uniform in space and time:
//! - westerlies u(z) = 4 + 31·exp(−((z − 11 km)/4.5 km)²) m/s: 4.6 m/s at the surface, a 35 m/s jet
//!   at the 11 km tropopause (the climatological subtropical/polar jet core sits at 200–250 hPa,
//!   10–12 km, with typical winter speeds of 30–50 m/s over the eastern US), falling to ≈ 5 m/s
//!   in the lower stratosphere;
//! - a weak southerly v(z) = 2·exp(−z / 8 km) m/s, so that paths are not exactly zonal.
//!
//! The ground is flat at a given terrain height (the launch altitude of the plan, or 0 m).
//!
//! Evaluation: the profile is tabulated once, on a uniform grid in *geopotential* height
//! H = −2 000 … 84 000 m′ every [`TABLE_STEP_M`] = 50 m′ whose nodes include every USSA 1976
//! layer base (all multiples of 1 000 m′) and sea level (the kink of v), so that each cell lies
//! inside one layer and one branch of v. Inside a cell:
//! - temperature is linear in H (USSA 1976 eq 23: constant lapse rate per layer), interpolated
//!   linearly between the exact node values: exact to rounding;
//! - pressure and both wind components are cubic Hermite interpolants of the exact node values
//!   and exact node derivatives (dp/dH = −p g₀/(R T), USSA 1976 eq 33; du/dH, dv/dH by the chain
//!   rule with dz/dH = r₀²/(r₀ − H)²). The Hermite error bound is h⁴/384 · max|f⁗| (de Boor, *A
//!   Practical Guide to Splines*, ch. II): for pressure (scale height ≥ 6.3 km) that is
//!   (50/6 300)⁴/384 ≈ 1e-11 relative; for the jet, |u⁗| ≤ 31·12/4 500⁴ m⁻⁴·(m/s) gives
//!   ≈ 1.5e-8 m/s;
//! - density likewise (a cubic Hermite interpolant with dρ/dH = ρ(−g₀/(R T) − T′/T), from
//!   ρ = p/(R T)), which keeps a division off the evaluation's critical path.
//!
//! The test `the_table_matches_the_exact_profile` samples the whole range against the exact
//! formulas and holds the documented tolerance [`TABLE_TOLERANCE`] (pressure and density 1e-9
//! relative, temperature 1e-9 K, wind 1e-7 m/s). Outside the table (above 84 000 m′ ≈ 85.1 km)
//! the exact formulas are used. This replaced a `powf` and two `exp` per evaluation, which had
//! been about a third of the standard-profile ensemble's time.

use std::sync::OnceLock;

use super::{AirState, ColumnGrid, Coverage, OutOfCoverage, SurfaceState, Weather, WeatherInfo};
use crate::atmosphere::{
    G0, R_AIR, R0_GEOPOTENTIAL, geometric_from_geopotential, geopotential_from_geometric,
    standard_at, standard_at_geopotential,
};

/// Highest altitude the built-in profile answers for, m (the standard's 86 km).
const TOP_M: f64 = 86_000.0;

/// The westerly component of the `midlatitude` profile, m/s.
pub fn midlatitude_wind_east_mps(alt_m: f64) -> f64 {
    let x = (alt_m - 11_000.0) / 4_500.0;
    4.0 + 31.0 * (-x * x).exp()
}

/// The southerly component of the `midlatitude` profile, m/s.
pub fn midlatitude_wind_north_mps(alt_m: f64) -> f64 {
    2.0 * (-alt_m.max(0.0) / 8_000.0).exp()
}

/// d/dz of [`midlatitude_wind_east_mps`], (m/s)/m.
fn midlatitude_wind_east_dz(alt_m: f64) -> f64 {
    let x = (alt_m - 11_000.0) / 4_500.0;
    -31.0 * 2.0 * x / 4_500.0 * (-x * x).exp()
}

/// d/dz of [`midlatitude_wind_north_mps`] on the side `above` (z > 0) or below sea level,
/// (m/s)/m.
fn midlatitude_wind_north_dz(alt_m: f64, above: bool) -> f64 {
    if above {
        -2.0 / 8_000.0 * (-alt_m.max(0.0) / 8_000.0).exp()
    } else {
        0.0
    }
}

/// The exact air of the `midlatitude` profile at geometric height `alt_m`.
fn midlatitude_exact(alt_m: f64) -> AirState {
    let s = standard_at(alt_m);
    AirState {
        wind_east_mps: midlatitude_wind_east_mps(alt_m),
        wind_north_mps: midlatitude_wind_north_mps(alt_m),
        temperature_k: s.temperature_k,
        pressure_pa: s.pressure_pa,
        density_kg_m3: s.density_kg_m3,
    }
}

/// Spacing of the profile table in geopotential height, m′ (divides 1 000 m′, so that every
/// USSA 1976 layer base and sea level are nodes).
pub const TABLE_STEP_M: f64 = 50.0;
/// Lowest node of the table, m′ (below the −1 000 m the profile answers for).
const TABLE_BOTTOM_M: f64 = -2_000.0;
/// Highest node of the table, m′ (below the 84 852 m′ top of the 1976 layers).
const TABLE_TOP_M: f64 = 84_000.0;

/// Largest deviations of the table from the exact profile that the tests accept: relative
/// pressure and density, absolute temperature (K) and absolute wind (m/s).
pub const TABLE_TOLERANCE: TableTolerance = TableTolerance {
    pressure_relative: 1e-9,
    density_relative: 1e-9,
    temperature_k: 1e-9,
    wind_mps: 1e-7,
};

/// See [`TABLE_TOLERANCE`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TableTolerance {
    pub pressure_relative: f64,
    pub density_relative: f64,
    pub temperature_k: f64,
    pub wind_mps: f64,
}

/// Cubic Hermite coefficients on a cell's local coordinate s ∈ [0, 1]: f = c₀ + s(c₁ + s(c₂ + s c₃)).
type Cubic = [f64; 4];

/// The cubic with values f₀, f₁ and slopes (per unit s) d₀, d₁ at s = 0 and s = 1.
fn hermite(f0: f64, f1: f64, d0: f64, d1: f64) -> Cubic {
    [
        f0,
        d0,
        3.0 * (f1 - f0) - 2.0 * d0 - d1,
        2.0 * (f0 - f1) + d0 + d1,
    ]
}

fn eval_cubic(c: &Cubic, s: f64) -> f64 {
    c[0] + s * (c[1] + s * (c[2] + s * c[3]))
}

/// One cell [H_k, H_k + step] of the table.
#[derive(Clone, Copy, Debug)]
struct TableCell {
    /// Temperature at H_k (K) and its change over the cell (K).
    temperature: [f64; 2],
    pressure: Cubic,
    density: Cubic,
    wind_east: Cubic,
    wind_north: Cubic,
}

/// The `midlatitude` profile tabulated in geopotential height (see the module documentation).
#[derive(Debug)]
struct ProfileTable {
    cells: Vec<TableCell>,
}

impl ProfileTable {
    fn build() -> ProfileTable {
        let n = ((TABLE_TOP_M - TABLE_BOTTOM_M) / TABLE_STEP_M).round() as usize;
        let node = |k: usize| TABLE_BOTTOM_M + k as f64 * TABLE_STEP_M;
        let cells = (0..n)
            .map(|k| {
                let (h0, h1) = (node(k), node(k + 1));
                let (z0, z1) = (
                    geometric_from_geopotential(h0),
                    geometric_from_geopotential(h1),
                );
                let (a0, a1) = (standard_at_geopotential(h0), standard_at_geopotential(h1));
                // dz/dH = r₀²/(r₀ − H)² (derivative of the inverse of USSA 1976 eq 18).
                let dz_dh = |h: f64| (R0_GEOPOTENTIAL / (R0_GEOPOTENTIAL - h)).powi(2);
                // Hydrostatic equation in geopotential height: dp/dH = −p g₀/(R T).
                let dp = |a: &crate::atmosphere::StandardAir| {
                    -a.pressure_pa * G0 / (R_AIR * a.temperature_k)
                };
                // ρ = p/(R T): dρ/dH = ρ (p′/p − T′/T), with the cell's (one layer's) lapse rate.
                let lapse = (a1.temperature_k - a0.temperature_k) / TABLE_STEP_M;
                let drho = |a: &crate::atmosphere::StandardAir, lapse: f64| {
                    a.density_kg_m3 * (-G0 / (R_AIR * a.temperature_k) - lapse / a.temperature_k)
                };
                // v has a kink at sea level, a node: the cell's side decides the derivative.
                let above = h0 + h1 > 0.0;
                let s = TABLE_STEP_M;
                TableCell {
                    temperature: [a0.temperature_k, a1.temperature_k - a0.temperature_k],
                    pressure: hermite(a0.pressure_pa, a1.pressure_pa, dp(&a0) * s, dp(&a1) * s),
                    density: hermite(
                        a0.density_kg_m3,
                        a1.density_kg_m3,
                        drho(&a0, lapse) * s,
                        drho(&a1, lapse) * s,
                    ),
                    wind_east: hermite(
                        midlatitude_wind_east_mps(z0),
                        midlatitude_wind_east_mps(z1),
                        midlatitude_wind_east_dz(z0) * dz_dh(h0) * s,
                        midlatitude_wind_east_dz(z1) * dz_dh(h1) * s,
                    ),
                    wind_north: hermite(
                        midlatitude_wind_north_mps(z0),
                        midlatitude_wind_north_mps(z1),
                        midlatitude_wind_north_dz(z0, above) * dz_dh(h0) * s,
                        midlatitude_wind_north_dz(z1, above) * dz_dh(h1) * s,
                    ),
                }
            })
            .collect();
        ProfileTable { cells }
    }

    /// The tabulated air at geometric height `alt_m`; the exact formulas outside the table.
    fn air(&self, alt_m: f64) -> AirState {
        let x = (geopotential_from_geometric(alt_m) - TABLE_BOTTOM_M) * (1.0 / TABLE_STEP_M);
        // For x ≥ 0 the truncating cast is the floor (and cheaper than a `floor` call on the
        // baseline x86-64 target); a negative, too large or NaN x has no cell.
        let cell = if x >= 0.0 {
            self.cells.get(x as usize)
        } else {
            None
        };
        let Some(c) = cell else {
            return midlatitude_exact(alt_m);
        };
        let s = x - (x as usize) as f64;
        AirState {
            wind_east_mps: eval_cubic(&c.wind_east, s),
            wind_north_mps: eval_cubic(&c.wind_north, s),
            temperature_k: c.temperature[0] + s * c.temperature[1],
            pressure_pa: eval_cubic(&c.pressure, s),
            density_kg_m3: eval_cubic(&c.density, s),
        }
    }
}

/// The table of the `midlatitude` profile, built on first use (≈ 1 700 cells, under a
/// millisecond) and shared by every instance and thread.
fn midlatitude_table() -> &'static ProfileTable {
    static TABLE: OnceLock<ProfileTable> = OnceLock::new();
    TABLE.get_or_init(ProfileTable::build)
}

/// The built-in synthetic weather.
#[derive(Clone, Debug)]
pub struct BuiltinWeather {
    name: String,
    terrain_m: f64,
    table: &'static ProfileTable,
}

/// Names of the built-in profiles.
pub const PROFILES: &[&str] = &["midlatitude"];

impl BuiltinWeather {
    /// The named profile over flat ground at `terrain_m`; `None` for an unknown name.
    pub fn new(name: &str, terrain_m: f64) -> Option<BuiltinWeather> {
        PROFILES.contains(&name).then(|| BuiltinWeather {
            name: name.to_string(),
            terrain_m,
            table: midlatitude_table(),
        })
    }
}

impl Weather for BuiltinWeather {
    fn air(
        &self,
        _time_unix_s: f64,
        _lat_deg: f64,
        _lon_deg: f64,
        alt_m: f64,
    ) -> Result<AirState, OutOfCoverage> {
        if !(-1_000.0..=TOP_M).contains(&alt_m) {
            return Err(OutOfCoverage);
        }
        Ok(self.table.air(alt_m))
    }

    fn surface(&self, _t: f64, _lat: f64, _lon: f64) -> Result<SurfaceState, OutOfCoverage> {
        Ok(SurfaceState {
            terrain_m: self.terrain_m,
            albedo: None,
            ground_temperature_k: None,
        })
    }

    fn columns(&self) -> ColumnGrid {
        ColumnGrid::HALF_DEGREE
    }

    fn info(&self) -> WeatherInfo {
        WeatherInfo {
            kind: "builtin".to_string(),
            description: format!(
                "built-in synthetic profile `{}`: US Standard Atmosphere 1976 with westerlies and a 35 m/s jet at 11 km, flat ground at {} m",
                self.name, self.terrain_m
            ),
            run: None,
            files: Vec::new(),
            synthetic: true,
            coverage: Coverage::GLOBAL,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_jet_peaks_at_eleven_kilometres() {
        assert!((midlatitude_wind_east_mps(11_000.0) - 35.0).abs() < 1e-12);
        assert!(midlatitude_wind_east_mps(0.0) < 5.0);
        assert!(midlatitude_wind_east_mps(25_000.0) < 5.0);
        assert!(midlatitude_wind_east_mps(9_000.0) < 35.0);
    }

    #[test]
    fn the_wind_derivatives_are_those_of_the_profile() {
        for z in [-500.0, 1.0, 3_000.0, 9_000.0, 11_000.0, 14_321.0, 30_000.0] {
            let d = 1e-3;
            let du =
                (midlatitude_wind_east_mps(z + d) - midlatitude_wind_east_mps(z - d)) / (2.0 * d);
            assert!(
                (du - midlatitude_wind_east_dz(z)).abs() < 1e-9,
                "du/dz at {z}"
            );
            let dv =
                (midlatitude_wind_north_mps(z + d) - midlatitude_wind_north_mps(z - d)) / (2.0 * d);
            assert!(
                (dv - midlatitude_wind_north_dz(z, z > 0.0)).abs() < 1e-9,
                "dv/dz at {z}"
            );
        }
    }

    #[test]
    fn the_table_matches_the_exact_profile() {
        let table = midlatitude_table();
        let tol = TABLE_TOLERANCE;
        let (mut ep, mut er, mut et, mut ew) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        // Every 0.7 m over the whole range (not commensurate with the 50 m′ cells), plus every
        // node and layer base from both sides.
        let mut heights: Vec<f64> = (0..)
            .map(|i| -1_000.0 + 0.7 * i as f64)
            .take_while(|z| *z <= TOP_M)
            .collect();
        for h in [
            0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_000.0,
        ] {
            let z = geometric_from_geopotential(h);
            heights.extend([z - 1e-7, z, z + 1e-7]);
        }
        for z in heights {
            let a = table.air(z);
            let e = midlatitude_exact(z);
            ep = ep.max(((a.pressure_pa - e.pressure_pa) / e.pressure_pa).abs());
            er = er.max(((a.density_kg_m3 - e.density_kg_m3) / e.density_kg_m3).abs());
            et = et.max((a.temperature_k - e.temperature_k).abs());
            ew = ew
                .max((a.wind_east_mps - e.wind_east_mps).abs())
                .max((a.wind_north_mps - e.wind_north_mps).abs());
        }
        assert!(ep < tol.pressure_relative, "pressure {ep:e}");
        assert!(er < tol.density_relative, "density {er:e}");
        assert!(et < tol.temperature_k, "temperature {et:e}");
        assert!(ew < tol.wind_mps, "wind {ew:e}");
        eprintln!("table vs exact: p {ep:e} rel, rho {er:e} rel, T {et:e} K, wind {ew:e} m/s");
    }

    #[test]
    fn the_table_is_exact_at_the_published_layer_bases() {
        let w = BuiltinWeather::new("midlatitude", 0.0).unwrap();
        // USSA 1976 Table 4 at 11 000 m′ and 20 000 m′: 216.65 K, 22 632 Pa and 5 474.9 Pa.
        let z11 = geometric_from_geopotential(11_000.0);
        let a = w.air(0.0, 0.0, 0.0, z11).unwrap();
        assert!((a.temperature_k - 216.65).abs() < 1e-9);
        assert!(
            (a.pressure_pa - 22_632.06).abs() < 0.01,
            "{}",
            a.pressure_pa
        );
        let z20 = geometric_from_geopotential(20_000.0);
        let a = w.air(0.0, 0.0, 0.0, z20).unwrap();
        assert!((a.pressure_pa - 5_474.89).abs() < 0.01, "{}", a.pressure_pa);
        // Above the table the exact formulas answer.
        let a = w.air(0.0, 0.0, 0.0, 85_500.0).unwrap();
        assert_eq!(a, midlatitude_exact(85_500.0));
    }

    #[test]
    fn air_is_the_standard_atmosphere() {
        let w = BuiltinWeather::new("midlatitude", 0.0).unwrap();
        let a = w.air(0.0, 39.0, -77.0, 0.0).unwrap();
        assert_eq!(a.pressure_pa, 101_325.0);
        assert!(w.air(0.0, 39.0, -77.0, 90_000.0).is_err());
        assert!(BuiltinWeather::new("tropical", 0.0).is_none());
        assert!(w.info().synthetic);
    }
}
