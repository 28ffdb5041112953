//! The NWP-ensemble breakdown of an assessment (issue 14): which forecasts drive the risk and
//! how much of the landing spread is the forecast's.
//!
//! Per NWP member m (the Monte Carlo members flown on it, `i mod M`): the members that entered
//! and landed in each zone, k_m of n_m, with the two-sided Clopper–Pearson interval at the
//! report's confidence (C. J. Clopper, E. S. Pearson, *Biometrika* 26 (1934) 404–413; each end at
//! α/2, [`crate::stats::binomial`]); and the centroid of its landings.
//!
//! Spread split (law of total variance, applied to the squared distance of the landings from
//! their overall mean in a local plane): with n landings, n_m of them on NWP member m, overall
//! mean x̄, member means x̄_m,
//!
//! ```text
//!   (1/n) Σ_i |x_i − x̄|²  =  Σ_m (n_m/n) |x̄_m − x̄|²   +   Σ_m (n_m/n) (1/n_m) Σ_{i∈m} |x_i − x̄_m|²
//!        total                 between members (forecast)       mean within member (model)
//! ```
//!
//! exact with these (divisor n) variances. The plane is the equirectangular projection about
//! the overall mean, x = R cos φ̄ Δλ, y = R Δφ (Snyder, USGS Prof. Paper 1395, eqs 12-1, 12-2),
//! as [`crate::stats::landing_dispersion`] uses; values are reported in km².

use serde::Serialize;

use super::digest::{MemberEnd, Tally};
use crate::Result;
use crate::atmosphere::R_EARTH;
use crate::outcome::FlightStatus;
use crate::stats::binomial::{clopper_pearson_lower, clopper_pearson_upper};

/// k of n with p = k/n and its two-sided Clopper–Pearson interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MemberProbability {
    pub k: u64,
    pub p: f64,
    pub lo: f64,
    pub hi: f64,
}

impl MemberProbability {
    /// k of n at two-sided `confidence` (each end at (1 − confidence)/2); `None` when n = 0.
    pub fn of(k: u64, n: u64, confidence: f64) -> Result<Option<MemberProbability>> {
        if n == 0 {
            return Ok(None);
        }
        let half = (1.0 - confidence) / 2.0;
        Ok(Some(MemberProbability {
            k,
            p: k as f64 / n as f64,
            lo: clopper_pearson_lower(k, n, half)?,
            hi: clopper_pearson_upper(k, n, half)?,
        }))
    }
}

/// One zone's probabilities on one NWP member.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NwpZone {
    pub id: String,
    pub entry: Option<MemberProbability>,
    pub landing: Option<MemberProbability>,
}

/// What the Monte Carlo members flown on one NWP member did.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NwpMemberSummary {
    /// The GRIB2 perturbation number (0: the control).
    pub nwp_member: u32,
    pub members: u64,
    pub landed: u64,
    pub unknown: u64,
    pub zones: Vec<NwpZone>,
    /// Centroid of this member's landings (arithmetic mean in the local plane), degrees.
    pub landing_center_lat_deg: Option<f64>,
    pub landing_center_lon_deg: Option<f64>,
    /// Mean squared distance of this member's landings from their centroid, km².
    pub within_variance_km2: Option<f64>,
}

/// The landing spread split into forecast and model parts (module doc), km².
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SpreadSplit {
    /// (1/n) Σ |x_i − x̄|².
    pub total_km2: f64,
    /// Between NWP members: Σ (n_m/n) |x̄_m − x̄|² (the forecast's spread).
    pub forecast_km2: f64,
    /// Mean within NWP member: Σ (n_m/n) · within_m (the paper's perturbations: the model's).
    pub model_km2: f64,
    /// forecast / total.
    pub forecast_fraction: f64,
}

/// `summary.json` `"nwp_breakdown"`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NwpBreakdown {
    pub members: Vec<NwpMemberSummary>,
    pub spread: Option<SpreadSplit>,
    pub confidence: f64,
    pub note: String,
}

const NOTE: &str = "Per NWP member: Monte Carlo member i flies NWP member i mod M. Intervals are \
two-sided Clopper-Pearson at the report's confidence, per member (not corrected for the number \
of members or zones; the decision uses the whole ensemble). Spread: law of total variance of the \
landings' squared distance from their mean, total = forecast (between members' centroids) + \
model (mean within-member), km^2, divisor n.";

/// The breakdown of an ensemble flown on NWP members: `tallies` per NWP member (in assignment
/// order), `ends` every member's end (with its `nwp_member`), `zone_ids` in load order.
pub fn breakdown(
    tallies: &[(u32, Tally)],
    ends: &[MemberEnd],
    zone_ids: &[String],
    confidence: f64,
) -> Result<NwpBreakdown> {
    let landed: Vec<&MemberEnd> = ends
        .iter()
        .filter(|e| e.status == FlightStatus::Landed && e.nwp_member.is_some())
        .collect();
    // The local plane about the overall mean (latitude arithmetic, longitude circular).
    let n = landed.len() as f64;
    let plane = (!landed.is_empty()).then(|| {
        let lat0 = landed.iter().map(|e| e.end_lat_deg).sum::<f64>() / n;
        let (s, c) = landed.iter().fold((0.0, 0.0), |(s, c), e| {
            let l = e.end_lon_deg.to_radians();
            (s + l.sin(), c + l.cos())
        });
        let lon0 = f64::atan2(s, c).to_degrees();
        (lat0, lon0)
    });
    let xy = |e: &MemberEnd| -> (f64, f64) {
        let (lat0, lon0) = plane.unwrap_or((0.0, 0.0));
        let dlon = (e.end_lon_deg - lon0 + 540.0).rem_euclid(360.0) - 180.0;
        (
            R_EARTH * lat0.to_radians().cos() * dlon.to_radians() / 1e3,
            R_EARTH * (e.end_lat_deg - lat0).to_radians() / 1e3,
        )
    };
    let all: Vec<(f64, f64)> = landed.iter().map(|e| xy(e)).collect();
    let mean = |pts: &[(f64, f64)]| -> (f64, f64) {
        let k = pts.len() as f64;
        (
            pts.iter().map(|p| p.0).sum::<f64>() / k,
            pts.iter().map(|p| p.1).sum::<f64>() / k,
        )
    };
    let msd = |pts: &[(f64, f64)], m: (f64, f64)| -> f64 {
        pts.iter()
            .map(|p| (p.0 - m.0).powi(2) + (p.1 - m.1).powi(2))
            .sum::<f64>()
            / pts.len() as f64
    };
    let mut members = Vec::with_capacity(tallies.len());
    let (mut between, mut within) = (0.0, 0.0);
    let overall = (!all.is_empty()).then(|| mean(&all));
    for (nwp, t) in tallies {
        let pts: Vec<(f64, f64)> = landed
            .iter()
            .filter(|e| e.nwp_member == Some(*nwp))
            .map(|e| xy(e))
            .collect();
        let mut zones = Vec::with_capacity(zone_ids.len());
        for (z, id) in zone_ids.iter().enumerate() {
            let count = |v: &[u64]| v.get(z).copied().unwrap_or(0);
            zones.push(NwpZone {
                id: id.clone(),
                entry: MemberProbability::of(count(&t.entries), t.members, confidence)?,
                landing: MemberProbability::of(count(&t.landings), t.members, confidence)?,
            });
        }
        let (mut clat, mut clon, mut w) = (None, None, None);
        if let (false, Some(o), Some((lat0, lon0))) = (pts.is_empty(), overall, plane) {
            let m = mean(&pts);
            let wm = msd(&pts, m);
            let share = pts.len() as f64 / n;
            between += share * ((m.0 - o.0).powi(2) + (m.1 - o.1).powi(2));
            within += share * wm;
            let lat = lat0 + (m.1 * 1e3 / R_EARTH).to_degrees();
            let lon = lon0 + (m.0 * 1e3 / (R_EARTH * lat0.to_radians().cos())).to_degrees();
            clat = Some(lat);
            clon = Some((lon + 540.0).rem_euclid(360.0) - 180.0);
            w = Some(wm);
        }
        members.push(NwpMemberSummary {
            nwp_member: *nwp,
            members: t.members,
            landed: t.landed,
            unknown: t.unknown(),
            zones,
            landing_center_lat_deg: clat,
            landing_center_lon_deg: clon,
            within_variance_km2: w,
        });
    }
    let spread = overall.map(|o| {
        let total = msd(&all, o);
        SpreadSplit {
            total_km2: total,
            forecast_km2: between,
            model_km2: within,
            forecast_fraction: if total > 0.0 { between / total } else { 0.0 },
        }
    });
    Ok(NwpBreakdown {
        members,
        spread,
        confidence,
        note: NOTE.to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(member: u64, nwp: u32, lat: f64, lon: f64) -> MemberEnd {
        MemberEnd {
            member,
            status: FlightStatus::Landed,
            launch_unix_s: 0.0,
            end_unix_s: 1.0,
            end_lat_deg: lat,
            end_lon_deg: lon,
            burst_alt_m: f64::NAN,
            nwp_member: Some(nwp),
        }
    }

    /// Two members 2 km apart in latitude, each with two landings ±0.5 km about its centroid:
    /// between = 1 km² (each centroid 1 km from the mean), within = 0.25 km², total = 1.25 km².
    #[test]
    fn total_variance_splits_into_between_and_within() {
        let km = (1.0e3 / R_EARTH).to_degrees(); // 1 km of latitude, degrees
        let ends = [
            end(0, 0, 40.0 - 1.5 * km, 10.0),
            end(1, 1, 40.0 + 0.5 * km, 10.0),
            end(2, 0, 40.0 - 0.5 * km, 10.0),
            end(3, 1, 40.0 + 1.5 * km, 10.0),
        ];
        let mut t = Tally::new(1);
        t.members = 2;
        t.landed = 2;
        t.landings = vec![1];
        let b = breakdown(&[(0, t.clone()), (1, t)], &ends, &["Z".into()], 0.95).unwrap();
        let s = b.spread.unwrap();
        assert!((s.forecast_km2 - 1.0).abs() < 1e-9, "{s:?}");
        assert!((s.model_km2 - 0.25).abs() < 1e-9, "{s:?}");
        assert!((s.total_km2 - 1.25).abs() < 1e-9, "{s:?}");
        assert!((s.forecast_fraction - 0.8).abs() < 1e-9);
        let c0 = b.members[0].landing_center_lat_deg.unwrap();
        assert!((c0 - (40.0 - km)).abs() < 1e-9);
        // 1 of 2 landed in the zone: Clopper–Pearson 95 %: [0.0126, 0.9874]
        // (1 − 0.025^(1/2) = 0.8419 is the k = 0 upper end; here the ends are
        // 1 − √0.975 = 0.01258 and √0.975 = 0.98742).
        let l = b.members[0].zones[0].landing.unwrap();
        assert_eq!(l.k, 1);
        assert!((l.lo - (1.0 - 0.975f64.sqrt())).abs() < 1e-6, "{l:?}");
        assert!((l.hi - 0.975f64.sqrt()).abs() < 1e-6, "{l:?}");
    }
}
