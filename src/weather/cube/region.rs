//! The crop region a flight can reach, and longitude wrapping.

use crate::atmosphere::R_EARTH;

/// The region and time a flight can reach; the cube keeps only the grid points that bracket it.
/// Longitudes in −180..180; `lon_min_deg > lon_max_deg` means the box crosses the antimeridian;
/// `lon_min_deg = -180, lon_max_deg = 180` is every longitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CropRegion {
    pub lat_min_deg: f64,
    pub lat_max_deg: f64,
    pub lon_min_deg: f64,
    pub lon_max_deg: f64,
    pub time_start_unix_s: f64,
    pub time_end_unix_s: f64,
}

impl CropRegion {
    /// Horizontal speed assumed for the crop margin, m/s: above the strongest jet-stream cores
    /// (about 100 m/s; a balloon spends only part of its flight in them).
    pub const MARGIN_SPEED_MPS: f64 = 100.0;
    /// Cap of the horizontal margin, m (a 0.25° cube of ±22° latitude stays well under 1 GB
    /// for a day of hourly fields).
    pub const MAX_MARGIN_M: f64 = 2_500_000.0;
    /// Time margin before launch and after the longest flight, s (launch-time spread).
    pub const TIME_MARGIN_S: f64 = 3_600.0;

    /// Everything within `MARGIN_SPEED_MPS × max_duration_s` (capped at `MAX_MARGIN_M`) of the
    /// launch along a great circle, from `TIME_MARGIN_S` before launch to `TIME_MARGIN_S` after
    /// the longest flight. The box is the exact bounding box of the spherical cap (J. P.
    /// Matuschek, "Finding points within a distance of a latitude/longitude using bounding
    /// coordinates", 2010: Δλ = asin(sin δ / cos φ)); a cap over a pole takes every longitude.
    pub fn around_launch(
        lat_deg: f64,
        lon_deg: f64,
        launch_unix_s: f64,
        max_duration_s: f64,
    ) -> CropRegion {
        let margin_m = (Self::MARGIN_SPEED_MPS * max_duration_s.max(0.0)).min(Self::MAX_MARGIN_M);
        let delta = margin_m / R_EARTH; // angular radius, rad
        let phi = lat_deg.to_radians();
        let lat_min = (phi - delta).to_degrees();
        let lat_max = (phi + delta).to_degrees();
        let (lon_min, lon_max) = if lat_min <= -90.0 || lat_max >= 90.0 || delta.sin() >= phi.cos()
        {
            (-180.0, 180.0)
        } else {
            let dlon = (delta.sin() / phi.cos()).asin().to_degrees();
            (wrap_lon(lon_deg - dlon), wrap_lon(lon_deg + dlon))
        };
        CropRegion {
            lat_min_deg: lat_min.max(-90.0),
            lat_max_deg: lat_max.min(90.0),
            lon_min_deg: lon_min,
            lon_max_deg: lon_max,
            time_start_unix_s: launch_unix_s - Self::TIME_MARGIN_S,
            time_end_unix_s: launch_unix_s + max_duration_s.max(0.0) + Self::TIME_MARGIN_S,
        }
    }

    /// The eastward width of the longitude range, degrees (360 for every longitude).
    pub fn lon_width_deg(&self) -> f64 {
        let w = self.lon_max_deg - self.lon_min_deg;
        if w >= 360.0 || (self.lon_min_deg <= -180.0 && self.lon_max_deg >= 180.0) {
            360.0
        } else {
            w.rem_euclid(360.0)
        }
    }
}

/// A longitude in −180..180 (180 itself maps to −180).
pub fn wrap_lon(lon_deg: f64) -> f64 {
    (lon_deg + 180.0).rem_euclid(360.0) - 180.0
}
