//! Where the landing error on a flight's own winds comes from (docs/validation.md, "Landing error,
//! decomposed").
//!
//! On a horizontally uniform sounding the drift of a phase depends only on how long the balloon
//! spends at each altitude: the displacement is Σ u(z)·Δt(z) over altitude cells (winds of the
//! ascent's sounding on the way up, of the descent's on the way down). So the landing can be
//! recomposed from three parts taken either from the real log or from the model's flight: the
//! ascent's time per altitude cell, the burst altitude, and the descent's time per cell. With all
//! three real the sounding meets its own log (what is left is the sounding's construction: layer
//! averages, the wind between layer centres, the landing cut); replacing one part by the model's
//! shows the landing error that part alone causes.
//!
//! Where a part's own source has no time for a cell (the real ascent above the real burst when
//! the model bursts higher, say) the other source's time is used.

use crate::atmosphere::R_EARTH;
use crate::flight::integrator::TrackPoint;
use crate::flight::log::analysis::{TrackSample, ground_distance_m};
use crate::flight::log::sounding::FlightWinds;
use crate::weather::Weather;

use super::fit::FlightCase;

/// Height of an altitude cell of the recomposition, m (finer than the soundings' 250 m layers, so
/// the winds between layer centres are followed as the integrator interpolates them).
pub const CELL_M: f64 = 50.0;

/// Which source a part of the flight is taken from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    Real,
    Model,
}

/// A recomposition: the source of the ascent's timing, of the burst altitude and of the
/// descent's timing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Oracle {
    pub ascent: Part,
    pub burst: Part,
    pub descent: Part,
}

/// The recompositions of the docs' table, with their labels.
pub const ORACLES: [(&str, Oracle); 5] = [
    (
        "all real (the sounding meets its own log)",
        Oracle {
            ascent: Part::Real,
            burst: Part::Real,
            descent: Part::Real,
        },
    ),
    (
        "model ascent rates only",
        Oracle {
            ascent: Part::Model,
            burst: Part::Real,
            descent: Part::Real,
        },
    ),
    (
        "model burst altitude only",
        Oracle {
            ascent: Part::Real,
            burst: Part::Model,
            descent: Part::Real,
        },
    ),
    (
        "model descent rates only",
        Oracle {
            ascent: Part::Real,
            burst: Part::Real,
            descent: Part::Model,
        },
    ),
    (
        "all model (recomposed)",
        Oracle {
            ascent: Part::Model,
            burst: Part::Model,
            descent: Part::Model,
        },
    ),
];

/// One flight's two runs (up to the top, from the top down), times relative to their start.
#[derive(Clone, Debug)]
struct Runs {
    up: Vec<(f64, f64)>,
    down: Vec<(f64, f64)>,
    top_m: f64,
}

impl Runs {
    /// Split a track at its highest point; (time since the run's start s, altitude m).
    fn of(track: &[TrackSample]) -> Option<Runs> {
        let (k, top) = track
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.alt_m.total_cmp(&b.1.alt_m))?;
        let t0 = track.first()?.time_unix_s;
        let up = track[..=k]
            .iter()
            .map(|s| (s.time_unix_s - t0, s.alt_m))
            .collect();
        let down = track[k..]
            .iter()
            .map(|s| (s.time_unix_s - top.time_unix_s, s.alt_m))
            .collect();
        Some(Runs {
            up,
            down,
            top_m: top.alt_m,
        })
    }
}

/// First time a run reaches altitude z (going up when `up`, else down), linear between samples.
fn first_time(run: &[(f64, f64)], z: f64, up: bool) -> Option<f64> {
    let reached = |a: f64| if up { a >= z } else { a <= z };
    if reached(run.first()?.1) {
        return Some(run[0].0);
    }
    run.windows(2).find_map(|w| {
        let ((t0, z0), (t1, z1)) = (w[0], w[1]);
        (reached(z1) && z1 != z0).then(|| t0 + (z - z0) / (z1 - z0) * (t1 - t0))
    })
}

/// Time a run spends between z0 and z1 (in its direction of travel), s.
fn cell_time(run: &[(f64, f64)], z0: f64, z1: f64, up: bool) -> Option<f64> {
    let dt = first_time(run, z1, up)? - first_time(run, z0, up)?;
    (dt >= 0.0).then_some(dt)
}

/// Move (lat, lon) by east/north metres at altitude h on the integrator's sphere (R + h).
fn step(lat: f64, lon: f64, east_m: f64, north_m: f64, h: f64) -> (f64, f64) {
    let r = R_EARTH + h;
    let lat2 = lat + (north_m / r).to_degrees();
    let lon2 = lon + (east_m / (r * lat.to_radians().cos())).to_degrees();
    (lat2, lon2)
}

/// Wind of a phase at altitude z (the sounding is horizontally uniform and steady), m/s.
fn wind(winds: &FlightWinds, descending: bool, z: f64) -> (f64, f64) {
    let s = match (&winds.descent, descending) {
        (Some(d), true) => d,
        _ => &winds.ascent,
    };
    s.air(0.0, 0.0, 0.0, z)
        .map(|a| (a.wind_east_mps, a.wind_north_mps))
        .unwrap_or((0.0, 0.0))
}

/// The landing error of one recomposition of a case, m: the recomposed point where the descent
/// reaches the log's last altitude, to the log's last sample. `model` is the model's flight on
/// the case's winds. `None` when a run cannot be split or a cell has no time in either source.
pub fn recomposed_landing_error_m(
    case: &FlightCase,
    model: &[TrackPoint],
    oracle: Oracle,
) -> Option<f64> {
    let m = &case.metrics;
    let burst = m.burst?;
    let real_track: Vec<TrackSample> = case
        .log
        .samples
        .iter()
        .filter(|s| s.time_unix_s >= m.launch.time_unix_s)
        .map(|s| TrackSample {
            time_unix_s: s.time_unix_s,
            lat_deg: s.lat_deg,
            lon_deg: s.lon_deg,
            alt_m: s.alt_m,
        })
        .collect();
    let model_track: Vec<TrackSample> = model
        .iter()
        .map(|p| TrackSample {
            time_unix_s: p.point.time_unix_s,
            lat_deg: p.point.lat_deg,
            lon_deg: p.point.lon_deg,
            alt_m: p.point.alt_m,
        })
        .collect();
    let real = Runs::of(&real_track)?;
    let modelled = Runs::of(&model_track)?;
    let pick = |p: Part| match p {
        Part::Real => (&real, &modelled),
        Part::Model => (&modelled, &real),
    };
    let top = match oracle.burst {
        Part::Real => burst.alt_m,
        Part::Model => modelled.top_m,
    };
    let bottom_up = m.launch.alt_m;
    let cut = m.landing.alt_m;
    let (mut lat, mut lon) = (m.launch.lat_deg, m.launch.lon_deg);
    // Ascent, launch → top.
    let (first, other) = pick(oracle.ascent);
    let mut z = bottom_up;
    while z < top {
        let z1 = (z + CELL_M).min(top);
        let dt = cell_time(&first.up, z, z1, true).or_else(|| cell_time(&other.up, z, z1, true))?;
        let (u, v) = wind(&case.sounding, false, 0.5 * (z + z1));
        (lat, lon) = step(lat, lon, u * dt, v * dt, 0.5 * (z + z1));
        z = z1;
    }
    // Descent, top → the log's last altitude.
    let (first, other) = pick(oracle.descent);
    let mut z = top;
    while z > cut {
        let z1 = (z - CELL_M).max(cut);
        let dt = cell_time(&first.down, z, z1, false)
            .or_else(|| cell_time(&other.down, z, z1, false))?;
        let (u, v) = wind(&case.sounding, true, 0.5 * (z + z1));
        (lat, lon) = step(lat, lon, u * dt, v * dt, 0.5 * (z + z1));
        z = z1;
    }
    Some(ground_distance_m(
        lat,
        lon,
        m.landing.lat_deg,
        m.landing.lon_deg,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_time_interpolates_and_cell_time_follows_the_direction() {
        let up = [(0.0, 1000.0), (100.0, 1500.0), (300.0, 2500.0)];
        assert_eq!(first_time(&up, 1000.0, true), Some(0.0));
        assert!((first_time(&up, 1250.0, true).unwrap() - 50.0).abs() < 1e-12);
        assert!((first_time(&up, 2000.0, true).unwrap() - 200.0).abs() < 1e-12);
        assert_eq!(first_time(&up, 3000.0, true), None);
        assert!((cell_time(&up, 1250.0, 2000.0, true).unwrap() - 150.0).abs() < 1e-12);
        let down = [(0.0, 2500.0), (50.0, 1500.0)];
        assert!((cell_time(&down, 2500.0, 2000.0, false).unwrap() - 25.0).abs() < 1e-12);
        assert_eq!(cell_time(&down, 1500.0, 1000.0, false), None);
    }

    /// 1 km north on the sphere of radius R + h is (1000 / (R + h)) rad of latitude; 1 km east
    /// at 60° N is twice the longitude of 1 km east at the equator.
    #[test]
    fn a_step_is_metres_on_the_sphere() {
        let (lat, lon) = step(0.0, 0.0, 0.0, 1000.0, 0.0);
        assert!((lat - (1000.0 / R_EARTH).to_degrees()).abs() < 1e-15 && lon == 0.0);
        let (_, e0) = step(0.0, 0.0, 1000.0, 0.0, 0.0);
        let (_, e60) = step(60.0, 0.0, 1000.0, 0.0, 0.0);
        assert!((e60 / e0 - 2.0).abs() < 1e-12);
    }
}
