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

use super::{AirState, ColumnGrid, Coverage, OutOfCoverage, SurfaceState, Weather, WeatherInfo};
use crate::atmosphere::standard_at;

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

/// The built-in synthetic weather.
#[derive(Clone, Debug)]
pub struct BuiltinWeather {
    name: String,
    terrain_m: f64,
}

/// Names of the built-in profiles.
pub const PROFILES: &[&str] = &["midlatitude"];

impl BuiltinWeather {
    /// The named profile over flat ground at `terrain_m`; `None` for an unknown name.
    pub fn new(name: &str, terrain_m: f64) -> Option<BuiltinWeather> {
        PROFILES.contains(&name).then(|| BuiltinWeather {
            name: name.to_string(),
            terrain_m,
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
        let s = standard_at(alt_m);
        Ok(AirState {
            wind_east_mps: midlatitude_wind_east_mps(alt_m),
            wind_north_mps: midlatitude_wind_north_mps(alt_m),
            temperature_k: s.temperature_k,
            pressure_pa: s.pressure_pa,
            density_kg_m3: s.density_kg_m3,
        })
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
    fn air_is_the_standard_atmosphere() {
        let w = BuiltinWeather::new("midlatitude", 0.0).unwrap();
        let a = w.air(0.0, 39.0, -77.0, 0.0).unwrap();
        assert_eq!(a.pressure_pa, 101_325.0);
        assert!(w.air(0.0, 39.0, -77.0, 90_000.0).is_err());
        assert!(BuiltinWeather::new("tropical", 0.0).is_none());
        assert!(w.info().synthetic);
    }
}
