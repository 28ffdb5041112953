//! The NWP ensemble page (issue 14): per NWP member, how many Monte Carlo members flew it, the
//! zones' landing and entry probabilities with their Clopper–Pearson intervals, the landing
//! centroid and spread; then the split of the landing spread into forecast and model parts
//! ([`crate::ensemble::nwp`]). Absent for deterministic weather.

use super::*;
use crate::ensemble::nwp::{MemberProbability, NwpBreakdown};

pub(super) fn nwp_pages(data: &ReportData) -> Vec<Canvas> {
    let Some(b) = &data.nwp else {
        return Vec::new();
    };
    nwp_flow(b, data.confidence).pages
}

fn nwp_flow(b: &NwpBreakdown, confidence: f64) -> Flow {
    let mut f = Flow::new("NWP ensemble: which forecasts drive the risk");
    f.para(
        MARGIN,
        CONTENT_W,
        BuiltinFont::Helvetica,
        8.0,
        BLACK,
        &format!(
            "Monte Carlo member i flew NWP member i mod {} (perturbation numbers below; 0 is the \
             control), with the paper's perturbations on top. Per member: k of n with the \
             two-sided Clopper-Pearson {:.0} % interval (per member, not corrected for \
             multiplicity: the decision uses the whole ensemble).",
            b.members.len(),
            confidence * 100.0
        ),
    );
    if let Some(s) = &b.spread {
        f.section("Landing spread: forecast vs model (law of total variance)");
        f.field(
            "total",
            &format!(
                "{:.1} km² (mean squared distance from the mean landing)",
                s.total_km2
            ),
            60.0,
            8.0,
        );
        f.field(
            "forecast",
            &format!(
                "{:.1} km² ({:.0} %): between the NWP members' landing centroids",
                s.forecast_km2,
                s.forecast_fraction * 100.0
            ),
            60.0,
            8.0,
        );
        f.field(
            "model",
            &format!(
                "{:.1} km² ({:.0} %): mean spread within an NWP member (the paper's perturbations)",
                s.model_km2,
                (1.0 - s.forecast_fraction) * 100.0
            ),
            60.0,
            8.0,
        );
    }
    f.section("Per NWP member");
    let zone_ids: Vec<String> = b
        .members
        .first()
        .map(|m| m.zones.iter().map(|z| z.id.clone()).collect())
        .unwrap_or_default();
    f.line(
        MARGIN,
        BuiltinFont::CourierBold,
        7.0,
        BLACK,
        &format!(
            "{} {} {} {} {}",
            col("NWP", 4),
            col("n", 6),
            col("landed", 7),
            col("centroid", 22),
            col("spread (rms km)", 15)
        ),
    );
    for m in &b.members {
        let centroid = match (m.landing_center_lat_deg, m.landing_center_lon_deg) {
            (Some(la), Some(lo)) => fmt_latlon(la, lo),
            _ => "-".to_string(),
        };
        let spread = m
            .within_variance_km2
            .map_or("-".to_string(), |v| format!("{:.1}", v.sqrt()));
        f.line(
            MARGIN,
            BuiltinFont::Courier,
            7.0,
            BLACK,
            &format!(
                "{} {} {} {} {}",
                col(&m.nwp_member.to_string(), 4),
                col(&m.members.to_string(), 6),
                col(&m.landed.to_string(), 7),
                col(&centroid, 22),
                col(&spread, 15)
            ),
        );
    }
    for (z, id) in zone_ids.iter().enumerate() {
        f.section(&format!("Zone {id}: landing and entry by NWP member"));
        for m in &b.members {
            let Some(zone) = m.zones.get(z) else { continue };
            let fmt = |p: &Option<MemberProbability>| match p {
                None => "-".to_string(),
                Some(p) => format!(
                    "{} of {} p {:.3} [{:.3}, {:.3}]",
                    p.k, m.members, p.p, p.lo, p.hi
                ),
            };
            f.line(
                MARGIN,
                BuiltinFont::Courier,
                7.0,
                BLACK,
                &format!(
                    "{} landing {}   entry {}",
                    col(&m.nwp_member.to_string(), 4),
                    col(&fmt(&zone.landing), 36),
                    fmt(&zone.entry)
                ),
            );
        }
    }
    f
}
