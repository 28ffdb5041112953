//! Descriptive statistics of the members that landed: the distribution of a scalar (burst
//! altitude, flight time) and the landing dispersion with its 50 % and 95 % ellipses.
//!
//! Both are deterministic and independent of the order of their input (members finish in any
//! order under rayon): the input is sorted (a copy) before anything is summed.

use crate::atmosphere::R_EARTH;
use crate::outcome::{Distribution, Ellipse, LandingDispersion, LatLon};
use crate::{Error, Result};

/// Probability contents of the ellipses reported.
pub const ELLIPSE_LEVELS: [f64; 2] = [0.5, 0.95];

/// Summary of `values`: n, mean, sample standard deviation (divisor n − 1; 0 for one value), min,
/// the 5 %, 50 % and 95 % quantiles and max. `None` for no values; an internal error for a
/// non-finite value (the ensemble produces none).
///
/// Quantiles are Hyndman & Fan (1996) type 7, R's default and numpy's `linear`: with the sorted
/// values x₁ ≤ … ≤ xₙ, h = (n − 1)q, Q(q) = x_{⌊h⌋+1} + (h − ⌊h⌋)(x_{⌊h⌋+2} − x_{⌊h⌋+1})
/// (R. J. Hyndman, Y. Fan, "Sample quantiles in statistical packages", *The American
/// Statistician* 50 (1996) 361–365).
///
/// ```
/// let d = habrisk::stats::describe::distribution(&[3.0, 1.0, 2.0, 4.0, 5.0]).unwrap().unwrap();
/// assert_eq!((d.n, d.mean, d.p50, d.min, d.max), (5, 3.0, 3.0, 1.0, 5.0));
/// assert!((d.p05 - 1.2).abs() < 1e-12 && (d.p95 - 4.8).abs() < 1e-12);
/// ```
pub fn distribution(values: &[f64]) -> Result<Option<Distribution>> {
    if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
        return Err(Error::Internal(format!(
            "distribution of a sample containing {bad}"
        )));
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (Some(&min), Some(&max)) = (sorted.first(), sorted.last()) else {
        return Ok(None);
    };
    let n = sorted.len();
    let mean = compensated_sum(sorted.iter().copied()) / n as f64;
    let sd = if n > 1 {
        let ss = compensated_sum(sorted.iter().map(|v| (v - mean) * (v - mean)));
        (ss / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    Ok(Some(Distribution {
        n: n as u64,
        mean,
        sd,
        min,
        p05: quantile_sorted(&sorted, 0.05),
        p50: quantile_sorted(&sorted, 0.5),
        p95: quantile_sorted(&sorted, 0.95),
        max,
    }))
}

/// Hyndman–Fan type 7 quantile of a sorted, non-empty slice (0 for an empty one, never used).
fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return 0.0;
    }
    let h = (n - 1) as f64 * q;
    let i = h.floor() as usize;
    let frac = h - h.floor();
    match (sorted.get(i), sorted.get(i + 1)) {
        (Some(&a), Some(&b)) => a + frac * (b - a),
        (Some(&a), None) => a,
        _ => sorted.last().copied().unwrap_or(0.0),
    }
}

/// Neumaier's compensated summation (A. Neumaier, *ZAMM* 54 (1974) 39–51): the mean of 100 000
/// flight times does not drift with their number.
fn compensated_sum(values: impl Iterator<Item = f64>) -> f64 {
    let mut sum = 0.0_f64;
    let mut c = 0.0_f64;
    for v in values {
        let t = sum + v;
        if sum.abs() >= v.abs() {
            c += (sum - t) + v;
        } else {
            c += (v - t) + sum;
        }
        sum = t;
    }
    sum + c
}

/// Wraps a longitude difference or value to [−180, 180).
fn wrap_deg(lon: f64) -> f64 {
    (lon + 180.0).rem_euclid(360.0) - 180.0
}

/// Landing dispersion of `points` = (latitude°, longitude°) of the members that landed. `None`
/// for no points; an internal error for a non-finite or out-of-range coordinate.
///
/// - Mean: latitude is the arithmetic mean; longitude is averaged *unwrapped* about the circular
///   mean direction atan2(Σ sin λ, Σ cos λ), so landings on both sides of the antimeridian
///   (179.9° and −179.9°) average to −180° (= 180°), not 0°. The result is wrapped to [−180, 180).
/// - Local plane: east and north offsets from the mean by the equirectangular (equidistant
///   cylindrical) projection with standard parallel φ̄: x = R cos φ̄ Δλ, y = R Δφ, R = 6 371 009 m
///   (J. P. Snyder, *Map Projections — A Working Manual*, USGS Prof. Paper 1395, 1987, p. 91,
///   eqs. 12-1, 12-2). Adequate over the tens of kilometres of a landing spread; it degenerates
///   within a few degrees of a pole.
/// - Covariance: the sample covariance (divisor n − 1) of (x, y), m².
/// - Ellipses: for a bivariate normal, the region (x − μ)ᵀ Σ⁻¹ (x − μ) ≤ s holds probability
///   level when s is the χ²(2) quantile, s = −2 ln(1 − level) (χ²(2) is exponential with mean 2);
///   the semi-axes are √(s λ₁), √(s λ₂) with λ₁ ≥ λ₂ the eigenvalues of Σ, and the major axis is
///   at θ = ½ atan2(2 σ_en, σ_ee − σ_nn) from east, i.e. azimuth 90° − θ clockwise from north, in
///   [0°, 180°). An isotropic spread has no major axis; its azimuth is then reported as 90°.
pub fn landing_dispersion(points: &[(f64, f64)]) -> Result<Option<LandingDispersion>> {
    if let Some(&(lat, lon)) = points
        .iter()
        .find(|(lat, lon)| !(lat.is_finite() && lon.is_finite() && lat.abs() <= 90.0))
    {
        return Err(Error::Internal(format!(
            "landing dispersion of a point at latitude {lat}, longitude {lon}"
        )));
    }
    if points.is_empty() {
        return Ok(None);
    }
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let n = sorted.len() as f64;

    let mean_lat = compensated_sum(sorted.iter().map(|p| p.0)) / n;
    let sin_sum = compensated_sum(sorted.iter().map(|p| p.1.to_radians().sin()));
    let cos_sum = compensated_sum(sorted.iter().map(|p| p.1.to_radians().cos()));
    let reference = if sin_sum == 0.0 && cos_sum == 0.0 {
        0.0
    } else {
        sin_sum.atan2(cos_sum).to_degrees()
    };
    let mean_offset = compensated_sum(sorted.iter().map(|p| wrap_deg(p.1 - reference))) / n;
    let mean_lon = wrap_deg(reference + mean_offset);

    let east_scale = R_EARTH * mean_lat.to_radians().cos();
    let offsets: Vec<(f64, f64)> = sorted
        .iter()
        .map(|&(lat, lon)| {
            (
                east_scale * wrap_deg(lon - mean_lon).to_radians(),
                R_EARTH * (lat - mean_lat).to_radians(),
            )
        })
        .collect();
    let divisor = if offsets.len() > 1 { n - 1.0 } else { 1.0 };
    let mx = compensated_sum(offsets.iter().map(|o| o.0)) / n;
    let my = compensated_sum(offsets.iter().map(|o| o.1)) / n;
    let see = compensated_sum(offsets.iter().map(|o| (o.0 - mx) * (o.0 - mx))) / divisor;
    let snn = compensated_sum(offsets.iter().map(|o| (o.1 - my) * (o.1 - my))) / divisor;
    let sen = compensated_sum(offsets.iter().map(|o| (o.0 - mx) * (o.1 - my))) / divisor;

    // Eigenvalues of the symmetric 2×2 [[see, sen], [sen, snn]].
    let half_trace = 0.5 * (see + snn);
    let radius = (0.25 * (see - snn) * (see - snn) + sen * sen).sqrt();
    let major = (half_trace + radius).max(0.0);
    let minor = (half_trace - radius).max(0.0);
    let theta_from_east = 0.5 * (2.0 * sen).atan2(see - snn);
    let azimuth_deg = (90.0 - theta_from_east.to_degrees()).rem_euclid(180.0);

    let ellipses = ELLIPSE_LEVELS
        .iter()
        .map(|&level| {
            let s = -2.0 * (-level).ln_1p();
            Ellipse {
                level,
                semi_major_m: (s * major).sqrt(),
                semi_minor_m: (s * minor).sqrt(),
                azimuth_deg,
            }
        })
        .collect();
    Ok(Some(LandingDispersion {
        n: sorted.len() as u64,
        mean: LatLon {
            lat: mean_lat,
            lon: mean_lon,
        },
        covariance_m2: [[see, sen], [sen, snn]],
        ellipses,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_longitudes_in_range() {
        assert_eq!(wrap_deg(190.0), -170.0);
        assert_eq!(wrap_deg(-190.0), 170.0);
        assert_eq!(wrap_deg(180.0), -180.0);
        assert_eq!(wrap_deg(0.0), 0.0);
    }

    #[test]
    fn type_7_quantiles_match_r() {
        // R: quantile(1:10, c(.05, .5, .95)) → 1.45, 5.5, 9.55.
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert!((quantile_sorted(&v, 0.05) - 1.45).abs() < 1e-12);
        assert!((quantile_sorted(&v, 0.5) - 5.5).abs() < 1e-12);
        assert!((quantile_sorted(&v, 0.95) - 9.55).abs() < 1e-12);
        assert_eq!(quantile_sorted(&[7.0], 0.95), 7.0);
    }
}
