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
//! Evaluation: the profile is tabulated once, on a uniform grid in geometric height
//! z = −1 000 … 85 000 m every [`TABLE_STEP_M`] = 50 m (a grid in z, not in geopotential height,
//! so that a lookup needs no division). Each quantity is continuous but has kinks: temperature at
//! the USSA 1976 layer bases (Table 4: geopotential 11, 20, 32, 47, 51 and 71 km′) and v at sea
//! level (a node). A cell holding a layer base is split there into two pieces, so that every
//! piece lies inside one layer and one branch of v, where the quantities are smooth. On each
//! piece temperature, pressure, density and both wind components are cubic Hermite interpolants
//! of the exact values and exact one-sided derivatives at the piece's ends:
//! - dT/dz = L · dH/dz with the layer's lapse rate L (USSA 1976 eq 23) and
//!   dH/dz = (r₀/(r₀ + z))² (from eq 18);
//! - dp/dz = −p g₀/(R T) · dH/dz (hydrostatic equation, USSA 1976 eq 33);
//! - dρ/dz = ρ (−g₀/(R T) − L/T) · dH/dz (from ρ = p/(R T), eq 42);
//! - du/dz, dv/dz of the formulas above.
//!
//! The Hermite error is at most h⁴/384 · max|f⁗| on a piece of length h (de Boor, *A Practical
//! Guide to Splines*, ch. II): for pressure and density (scale height ≥ 6.3 km) ≈
//! (50/6 300)⁴/384 ≈ 1e-11 relative; for temperature L·H⁗ ≈ 0.0065 · 24/r₀³ K/m⁴ puts it below
//! rounding; for the jet |u⁗| ≤ 31·12/4 500⁴ (m/s)/m⁴ gives ≈ 1.5e-8 m/s. The test
//! `the_table_matches_the_exact_profile` samples the whole range, and both sides of every kink,
//! against the exact formulas and holds [`TABLE_TOLERANCE`] (pressure and density 1e-9 relative,
//! temperature 1e-9 K, wind 1e-7 m/s); `flights_on_the_table_match_flights_on_the_exact_profile`
//! flies standard-profile members on both (landings agree to 1e-9°). Above the table (85–86 km)
//! the exact formulas answer.
//! The table replaced a `powf` and two `exp` per evaluation, about a third of the
//! standard-profile ensemble's time.

use std::sync::OnceLock;

use super::{AirState, ColumnGrid, Coverage, OutOfCoverage, SurfaceState, Weather, WeatherInfo};
use crate::atmosphere::{
    G0, R_AIR, R0_GEOPOTENTIAL, geometric_from_geopotential, geopotential_from_geometric,
    standard_at,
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

/// Spacing of the profile table in geometric height, m.
pub const TABLE_STEP_M: f64 = 50.0;
/// Lowest node of the table, m (the bottom of what the profile answers for).
const TABLE_BOTTOM_M: f64 = -1_000.0;
/// Highest node of the table, m (below the 86 km top of the 1976 layers, where the isothermal
/// extension would be a kink).
const TABLE_TOP_M: f64 = 85_000.0;
/// Geopotential heights of the USSA 1976 layer bases above sea level, m′ (Table 4).
const LAYER_BASES_M: [f64; 6] = [11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0];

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

/// A cubic in σ, the offset from a piece's start in units of the table step:
/// f = c₀ + σ(c₁ + σ(c₂ + σ c₃)).
type Cubic = [f64; 4];

/// The cubic Hermite interpolant on σ ∈ [0, w] with values f₀, f₁ and derivatives (per unit σ)
/// d₀, d₁ at its ends: the standard form in u = σ/w, with cᵢ divided by wⁱ.
fn hermite(w: f64, f0: f64, f1: f64, d0: f64, d1: f64) -> Cubic {
    let (d0, d1) = (d0 * w, d1 * w);
    [
        f0,
        d0 / w,
        (3.0 * (f1 - f0) - 2.0 * d0 - d1) / (w * w),
        (2.0 * (f0 - f1) + d0 + d1) / (w * w * w),
    ]
}

fn eval_cubic(c: &Cubic, sigma: f64) -> f64 {
    c[0] + sigma * (c[1] + sigma * (c[2] + sigma * c[3]))
}

/// The exact profile and its one-sided z-derivatives at one end of a piece.
struct Node {
    air: AirState,
    /// d/dz of (T, p, ρ, u, v).
    slope: [f64; 5],
}

/// The exact profile at `z` with the derivatives of the layer of lapse rate `lapse` (K/m′) and
/// the branch of v `above` sea level or not.
fn node(z: f64, lapse: f64, above: bool) -> Node {
    let air = midlatitude_exact(z);
    // dH/dz = (r₀/(r₀ + z))² (USSA 1976 eq 18 differentiated).
    let dh_dz = (R0_GEOPOTENTIAL / (R0_GEOPOTENTIAL + z)).powi(2);
    let t = air.temperature_k;
    let hydro = -G0 / (R_AIR * t);
    Node {
        air,
        slope: [
            lapse * dh_dz,
            air.pressure_pa * hydro * dh_dz,
            air.density_kg_m3 * (hydro - lapse / t) * dh_dz,
            midlatitude_wind_east_dz(z),
            midlatitude_wind_north_dz(z, above),
        ],
    }
}

/// The five interpolants of one piece of a cell.
#[derive(Clone, Copy, Debug)]
struct Piece {
    temperature: Cubic,
    pressure: Cubic,
    density: Cubic,
    wind_east: Cubic,
    wind_north: Cubic,
}

impl Piece {
    /// The piece from z₀ to z₁, inside one layer and one branch of v.
    fn new(z0: f64, z1: f64) -> Piece {
        // The layer's lapse rate from the exact temperatures (T is linear in H in a layer).
        let (h0, h1) = (
            geopotential_from_geometric(z0),
            geopotential_from_geometric(z1),
        );
        let lapse = (standard_at(z1).temperature_k - standard_at(z0).temperature_k) / (h1 - h0);
        let above = z0 + z1 > 0.0;
        let (a, b) = (node(z0, lapse, above), node(z1, lapse, above));
        let w = (z1 - z0) / TABLE_STEP_M;
        let cubic = |i: usize, f0: f64, f1: f64| {
            hermite(
                w,
                f0,
                f1,
                a.slope[i] * TABLE_STEP_M,
                b.slope[i] * TABLE_STEP_M,
            )
        };
        Piece {
            temperature: cubic(0, a.air.temperature_k, b.air.temperature_k),
            pressure: cubic(1, a.air.pressure_pa, b.air.pressure_pa),
            density: cubic(2, a.air.density_kg_m3, b.air.density_kg_m3),
            wind_east: cubic(3, a.air.wind_east_mps, b.air.wind_east_mps),
            wind_north: cubic(4, a.air.wind_north_mps, b.air.wind_north_mps),
        }
    }

    fn air(&self, sigma: f64) -> AirState {
        AirState {
            wind_east_mps: eval_cubic(&self.wind_east, sigma),
            wind_north_mps: eval_cubic(&self.wind_north, sigma),
            temperature_k: eval_cubic(&self.temperature, sigma),
            pressure_pa: eval_cubic(&self.pressure, sigma),
            density_kg_m3: eval_cubic(&self.density, sigma),
        }
    }
}

/// One cell [z_k, z_k + step] of the table: one piece, or two split at a layer base.
#[derive(Clone, Debug)]
struct TableCell {
    /// Where the upper piece starts, in steps from z_k; +∞ for a cell with one piece.
    split: f64,
    lower: Piece,
    upper: Option<Box<Piece>>,
}

/// The `midlatitude` profile tabulated in geometric height (see the module documentation).
#[derive(Debug)]
struct ProfileTable {
    cells: Vec<TableCell>,
}

impl ProfileTable {
    fn build() -> ProfileTable {
        let n = ((TABLE_TOP_M - TABLE_BOTTOM_M) / TABLE_STEP_M).round() as usize;
        let kinks = LAYER_BASES_M.map(geometric_from_geopotential);
        let cells = (0..n)
            .map(|k| {
                let z0 = TABLE_BOTTOM_M + k as f64 * TABLE_STEP_M;
                let z1 = z0 + TABLE_STEP_M;
                match kinks.iter().find(|&&zb| zb > z0 && zb < z1) {
                    Some(&zb) => TableCell {
                        split: (zb - z0) / TABLE_STEP_M,
                        lower: Piece::new(z0, zb),
                        upper: Some(Box::new(Piece::new(zb, z1))),
                    },
                    None => TableCell {
                        split: f64::INFINITY,
                        lower: Piece::new(z0, z1),
                        upper: None,
                    },
                }
            })
            .collect();
        ProfileTable { cells }
    }

    /// The tabulated air at geometric height `alt_m`; the exact formulas outside the table.
    fn air(&self, alt_m: f64) -> AirState {
        let x = (alt_m - TABLE_BOTTOM_M) * (1.0 / TABLE_STEP_M);
        // A negative, too large or NaN x has no cell. Inside, the truncating cast to i32 is the
        // floor (cheaper than a `floor` call on the baseline x86-64 target, and than a cast
        // through u64).
        if !(x >= 0.0 && x < self.cells.len() as f64) {
            return midlatitude_exact(alt_m);
        }
        let k = x as i32;
        let Some(c) = self.cells.get(k as usize) else {
            return midlatitude_exact(alt_m);
        };
        let s = x - f64::from(k);
        match &c.upper {
            Some(upper) if s >= c.split => upper.air(s - c.split),
            _ => c.lower.air(s),
        }
    }
}

/// The table of the `midlatitude` profile, built on first use (1 720 cells, about a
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
        // Every 0.7 m over the whole range (not commensurate with the 50 m cells), plus every
        // node, cell middle and kink from both sides.
        let mut heights: Vec<f64> = (0..)
            .map(|i| -1_000.0 + 0.7 * i as f64)
            .take_while(|z| *z <= TOP_M)
            .collect();
        for z in LAYER_BASES_M
            .map(geometric_from_geopotential)
            .into_iter()
            .chain([0.0, TABLE_BOTTOM_M, TABLE_TOP_M])
        {
            heights.extend([z - 1e-7, z, z + 1e-7, z - 1e-3, z + 1e-3]);
        }
        for k in 0..1_720 {
            let z = TABLE_BOTTOM_M + k as f64 * TABLE_STEP_M;
            heights.extend([z, z + 0.5 * TABLE_STEP_M]);
        }
        let heights = heights
            .into_iter()
            .filter(|z| (-1_000.0..=TOP_M).contains(z));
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
        // The layer bases are split points of their cells (one cell per base).
        let table = midlatitude_table();
        assert_eq!(table.cells.iter().filter(|c| c.upper.is_some()).count(), 6);
    }

    /// The same profile from the exact formulas, to fly against the table.
    struct Exact(BuiltinWeather);

    impl Weather for Exact {
        fn air(&self, _t: f64, _lat: f64, _lon: f64, z: f64) -> Result<AirState, OutOfCoverage> {
            if !(-1_000.0..=TOP_M).contains(&z) {
                return Err(OutOfCoverage);
            }
            Ok(midlatitude_exact(z))
        }
        fn surface(&self, t: f64, lat: f64, lon: f64) -> Result<SurfaceState, OutOfCoverage> {
            self.0.surface(t, lat, lon)
        }
        fn columns(&self) -> ColumnGrid {
            self.0.columns()
        }
        fn info(&self) -> WeatherInfo {
            self.0.info()
        }
    }

    /// End to end: standard-profile members flown on the table land where they land on the exact
    /// formulas, to far better than the 1e-6° and 1 ms that `members.csv` prints.
    #[test]
    fn flights_on_the_table_match_flights_on_the_exact_profile() {
        use crate::ensemble::{EnsembleSpec, LaunchSite, NoZones, StandardModels, fly_member};
        use crate::ensemble::{MemberDraw, WindErrorField};
        use crate::plan::Uncertainty;
        let table = BuiltinWeather::new("midlatitude", 150.0).unwrap();
        let exact = Exact(table.clone());
        let models = StandardModels {
            ascent_rate_mps: 5.0,
            burst_altitude_m: 30_000.0,
            descent_rate_mps: 5.0,
        };
        let u = Uncertainty::default();
        fn spec<'a>(
            w: &'a dyn Weather,
            models: &'a StandardModels,
            u: &'a Uncertainty,
        ) -> EnsembleSpec<'a> {
            EnsembleSpec {
                weather: w,
                models,
                zones: &NoZones,
                uncertainty: u,
                seed: 3,
                launch: LaunchSite {
                    time_unix_s: 1.777e9,
                    lat_deg: 39.657,
                    lon_deg: -77.934,
                    alt_m: None,
                },
                time_step_s: 60.0,
                max_duration_s: 6.0 * 3600.0,
                keep_paths_below: 0,
                keep_every_s: 60.0,
            }
        }
        let (mut dpos, mut dt) = (0.0f64, 0.0f64);
        for member in 0..20 {
            let draw = MemberDraw::draw(&u, 3, member);
            let end = |w: &dyn Weather| {
                let field =
                    WindErrorField::new(3, member, w.columns(), u.wind_direction_deg, u.wind_speed);
                let r = fly_member(&spec(w, &models, &u), &draw, &field, &mut |_| {}).unwrap();
                assert_eq!(r.status, crate::outcome::FlightStatus::Landed);
                r.end.state
            };
            let (a, b) = (end(&table), end(&exact));
            dpos = dpos
                .max((a.lat_deg - b.lat_deg).abs())
                .max((a.lon_deg - b.lon_deg).abs());
            dt = dt.max((a.t_s - b.t_s).abs());
            assert!((a.alt_m - b.alt_m).abs() < 1e-6, "member {member}");
        }
        assert!(dpos < 1e-9, "landing moved by {dpos:e}°");
        assert!(dt < 1e-5, "landing time moved by {dt:e} s");
        eprintln!("table vs exact flights: landing within {dpos:e}°, {dt:e} s");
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
