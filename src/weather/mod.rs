//! Weather: the air state at (time, latitude, longitude, altitude) and the surface state under a
//! point, behind one trait so that the flight code never knows which source it reads.
//!
//! Sources: [`builtin`] (a synthetic mid-latitude profile, for demos and tests only),
//! [`sounding`] (a CSV profile, horizontally uniform) and [`grib`] (NOAA GFS GRIB2 into a 4-D
//! [`cube`]). Conventions for every source:
//! - time is seconds since the Unix epoch (UTC), as `f64`;
//! - latitude in degrees north, longitude in degrees east in −180..180 (callers normalise);
//! - altitude is *geometric* height in metres above mean sea level (GFS geopotential heights are
//!   converted on load, see [`crate::atmosphere::geometric_from_geopotential`]);
//! - a point the source does not cover is `Err(OutOfCoverage)`, never a clamped value.

pub mod builtin;
pub mod cube;
pub mod fetch;
pub mod grib;
pub mod grib_writer;
pub mod sounding;

use serde::Serialize;

pub use cube::{Bracket, Needs};

/// Air at one point. Wind components are m/s towards the east (u) and north (v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AirState {
    pub wind_east_mps: f64,
    pub wind_north_mps: f64,
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kg_m3: f64,
}

/// The ground under a point. `albedo` is a fraction 0..1, `ground_temperature_k` the skin
/// temperature; both are `None` where the source has no such field (the thermal model then uses
/// its documented defaults).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceState {
    pub terrain_m: f64,
    pub albedo: Option<f64>,
    pub ground_temperature_k: Option<f64>,
}

/// The point asked for lies outside what the source covers in space, time or height.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OutOfCoverage;

/// The grid of horizontal columns on which the ensemble draws its wind error field (paper V.B: one
/// direction offset and one speed factor per latitude–longitude grid point). Column (i, j) is at
/// latitude `lat0_deg + i·dlat_deg`, longitude `lon0_deg + j·dlon_deg`. A uniform source uses a
/// nominal 0.5° grid, the resolution of the GFS the paper flew on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ColumnGrid {
    pub lat0_deg: f64,
    pub lon0_deg: f64,
    pub dlat_deg: f64,
    pub dlon_deg: f64,
}

impl ColumnGrid {
    /// The nominal 0.5° grid anchored at (0°, 0°).
    pub const HALF_DEGREE: ColumnGrid = ColumnGrid {
        lat0_deg: 0.0,
        lon0_deg: 0.0,
        dlat_deg: 0.5,
        dlon_deg: 0.5,
    };
}

/// What a source covers: a latitude/longitude box (longitudes in −180..180 with
/// `lon_min_deg > lon_max_deg` when the box crosses the antimeridian; a global source has
/// `lon_min_deg = -180, lon_max_deg = 180`) and a time interval (Unix s; infinite for sources
/// without time).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Coverage {
    pub lat_min_deg: f64,
    pub lat_max_deg: f64,
    pub lon_min_deg: f64,
    pub lon_max_deg: f64,
    pub time_start_unix_s: f64,
    pub time_end_unix_s: f64,
}

impl Coverage {
    /// Everywhere, always.
    pub const GLOBAL: Coverage = Coverage {
        lat_min_deg: -90.0,
        lat_max_deg: 90.0,
        lon_min_deg: -180.0,
        lon_max_deg: 180.0,
        time_start_unix_s: f64::NEG_INFINITY,
        time_end_unix_s: f64::INFINITY,
    };

    /// Whether the box and interval contain a point.
    pub fn contains(&self, time_unix_s: f64, lat_deg: f64, lon_deg: f64) -> bool {
        let lon_ok = if self.lon_min_deg <= self.lon_max_deg {
            lon_deg >= self.lon_min_deg && lon_deg <= self.lon_max_deg
        } else {
            lon_deg >= self.lon_min_deg || lon_deg <= self.lon_max_deg
        };
        lon_ok
            && lat_deg >= self.lat_min_deg
            && lat_deg <= self.lat_max_deg
            && time_unix_s >= self.time_start_unix_s
            && time_unix_s <= self.time_end_unix_s
    }
}

/// Provenance of a weather source, for reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WeatherInfo {
    /// "builtin", "sounding" or "gfs".
    pub kind: String,
    /// A human description: the profile name, the sounding path, the GFS run and grid.
    pub description: String,
    /// GFS run (reference time, RFC 3339) when known.
    pub run: Option<String>,
    /// Files read, in order.
    pub files: Vec<String>,
    /// True for synthetic weather: reports then say "synthetic weather — not valid for a flight
    /// decision".
    pub synthetic: bool,
    pub coverage: Coverage,
}

/// A source of air and surface state. Implementations are immutable after loading and shared by
/// all ensemble threads.
pub trait Weather: Send + Sync {
    /// The air at a point; `Err(OutOfCoverage)` outside the source's space, time or height range.
    fn air(
        &self,
        time_unix_s: f64,
        lat_deg: f64,
        lon_deg: f64,
        alt_m: f64,
    ) -> Result<AirState, OutOfCoverage>;

    /// The ground under a point.
    fn surface(
        &self,
        time_unix_s: f64,
        lat_deg: f64,
        lon_deg: f64,
    ) -> Result<SurfaceState, OutOfCoverage>;

    /// The air at a point and, when `needs.surface`, the ground under it, for a flight that
    /// queries along its path: `bracket` is that flight's memory of its last query (a gridded
    /// source reuses the cell, forecast interval and level pair while the path stays in them,
    /// and locates the point once for air and ground). Without `needs.pressure` the pressure
    /// and density may be `NaN`. The default asks [`Weather::air`] and [`Weather::surface`].
    fn sample(
        &self,
        bracket: &mut Bracket,
        time_unix_s: f64,
        lat_deg: f64,
        lon_deg: f64,
        alt_m: f64,
        needs: Needs,
    ) -> Result<(AirState, Option<SurfaceState>), OutOfCoverage> {
        let _ = bracket;
        let air = self.air(time_unix_s, lat_deg, lon_deg, alt_m)?;
        let surface = if needs.surface {
            Some(self.surface(time_unix_s, lat_deg, lon_deg)?)
        } else {
            None
        };
        Ok((air, surface))
    }

    /// The columns of the wind error field.
    fn columns(&self) -> ColumnGrid;

    /// Provenance and coverage.
    fn info(&self) -> WeatherInfo;

    /// The NWP ensemble members this weather flies, as GRIB2 perturbation numbers in the order
    /// Monte Carlo members are assigned to them: member `i` flies `nwp_members()[i mod M]`
    /// ([`Weather::member_weather`]). Empty for deterministic weather.
    fn nwp_members(&self) -> Vec<u32> {
        Vec::new()
    }

    /// The weather Monte Carlo member `member` flies on: `None` for this weather itself (every
    /// deterministic source); an NWP ensemble returns its member `member mod M`.
    fn member_weather(&self, member: u64) -> Option<&dyn Weather> {
        let _ = member;
        None
    }
}
