//! Measuring a model on real flights (issue 12; docs/validation.md): each case flown and compared
//! with its log ([`evaluate_case`]), the figures of the goals over a set of results
//! ([`Summary`]), k-fold cross-validation of the fit ([`cross_validate`]), and the film check of
//! the burst factors ([`burst_factors_with_film`]). The fitting itself is in [`super::fit`].

use crate::error::Result;
use crate::flight::log::analysis::{ground_distance_m, metrics_of_path};
use crate::outcome::FlightStatus;
use crate::physics::calibration::Calibration;

use super::fit::{
    BURST_RANGE, BURST_SEARCH_MARGIN_S, FlightCase, Model, burst_factor, fit, mean, median,
};
use crate::ensemble::draws::weibull_quantile as drawn_quantile;

/// One held-back flight: real against predicted.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    pub name: String,
    pub balloon_size_g: f64,
    pub observed_mean_ascent_mps: Option<f64>,
    pub predicted_mean_ascent_mps: Option<f64>,
    pub observed_burst_m: f64,
    pub predicted_burst_m: Option<f64>,
    /// Burst altitudes of the 5 % and 95 % burst-diameter quantiles.
    pub burst_range_m: (Option<f64>, Option<f64>),
    pub observed_descent_s: Option<f64>,
    pub predicted_descent_s: Option<f64>,
    /// Model position where its descent reaches the log's last altitude, to the log's last
    /// sample, m.
    pub landing_error_m: Option<f64>,
    /// Some flown flight (nominal or a quantile) did not burst and land.
    pub floated: bool,
}

/// The figures of issue 12's goals over a set of results.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub flights: usize,
    pub ascent_median_abs_error: f64,
    pub ascent_mean_bias: f64,
    pub burst_median_abs_error_m: f64,
    pub burst_range_coverage: f64,
    pub descent_median_abs_error: f64,
    pub descent_mean_bias: f64,
    pub landing_median_error_m: f64,
    pub floats: usize,
}

impl Summary {
    /// Relative errors are (predicted − observed)/observed.
    pub fn of(results: &[CaseResult]) -> Summary {
        let rel = |o: Option<f64>, p: Option<f64>| -> Option<f64> { Some((p? - o?) / o?) };
        let ascent: Vec<f64> = results
            .iter()
            .filter_map(|r| rel(r.observed_mean_ascent_mps, r.predicted_mean_ascent_mps))
            .collect();
        let descent: Vec<f64> = results
            .iter()
            .filter_map(|r| rel(r.observed_descent_s, r.predicted_descent_s))
            .collect();
        let burst: Vec<f64> = results
            .iter()
            .filter_map(|r| Some((r.predicted_burst_m? - r.observed_burst_m).abs()))
            .collect();
        let covered = results
            .iter()
            .filter(|r| match r.burst_range_m {
                (Some(lo), Some(hi)) => r.observed_burst_m >= lo && r.observed_burst_m <= hi,
                _ => false,
            })
            .count();
        Summary {
            flights: results.len(),
            ascent_median_abs_error: median(ascent.iter().map(|x| x.abs()).collect()),
            ascent_mean_bias: mean(&ascent),
            burst_median_abs_error_m: median(burst),
            burst_range_coverage: covered as f64 / results.len() as f64,
            descent_median_abs_error: median(descent.iter().map(|x| x.abs()).collect()),
            descent_mean_bias: mean(&descent),
            landing_median_error_m: median(
                results.iter().filter_map(|r| r.landing_error_m).collect(),
            ),
            floats: results.iter().filter(|r| r.floated).count(),
        }
    }
}

/// Fly one case with a model and compare (three flights: the nominal burst factor, and the 5 %
/// and 95 % quantiles of the burst distribution).
pub fn evaluate_case(case: &FlightCase, model: &Model) -> Result<CaseResult> {
    let m = &case.metrics;
    let observed_burst_m = m.burst.map(|b| b.alt_m).unwrap_or(f64::NAN);
    let cut = Some(m.landing.alt_m);
    let max = 8.0 * 3600.0;
    let c = &model.calibration;
    let (status, points) = case.fly(
        model,
        case.nominal_burst_diameter_m * model.nominal_burst_factor,
        max,
    )?;
    let p = metrics_of_path(&points, cut);
    let mut floated = status != FlightStatus::Landed;
    let mut range = [None, None];
    for (slot, q) in range.iter_mut().zip([BURST_RANGE.0, BURST_RANGE.1]) {
        let factor = drawn_quantile(c.burst_weibull_scale, c.burst_weibull_shape, q);
        let (s, pts) = case.fly(model, case.nominal_burst_diameter_m * factor, max)?;
        floated |= s != FlightStatus::Landed;
        *slot = metrics_of_path(&pts, cut)
            .and_then(|x| x.burst)
            .map(|b| b.alt_m);
    }
    let landing_error_m = p.as_ref().filter(|_| !floated).map(|p| {
        ground_distance_m(
            p.landing.lat_deg,
            p.landing.lon_deg,
            m.landing.lat_deg,
            m.landing.lon_deg,
        )
    });
    Ok(CaseResult {
        name: case.log.name.clone(),
        balloon_size_g: case.log.fill.balloon_size_g.unwrap_or(f64::NAN),
        observed_mean_ascent_mps: m.mean_ascent_rate_mps,
        predicted_mean_ascent_mps: p.as_ref().and_then(|p| p.mean_ascent_rate_mps),
        observed_burst_m,
        predicted_burst_m: p.as_ref().and_then(|p| p.burst).map(|b| b.alt_m),
        burst_range_m: (range[0], range[1]),
        observed_descent_s: m.descent_time_s,
        predicted_descent_s: p.as_ref().and_then(|p| p.descent_time_s),
        landing_error_m,
        floated,
    })
}

/// k-fold cross-validation: flight i is in fold i mod k; each fold is flown with the calibration
/// fitted on the others. Returns the results in case order and the k calibrations.
pub fn cross_validate(
    cases: &[FlightCase],
    k: usize,
) -> Result<(Vec<CaseResult>, Vec<Calibration>)> {
    let usable: Vec<&FlightCase> = cases.iter().filter(|c| c.burst_naturally()).collect();
    let mut results: Vec<Option<CaseResult>> = vec![None; usable.len()];
    let mut cals = Vec::new();
    for fold in 0..k {
        let train: Vec<FlightCase> = usable
            .iter()
            .enumerate()
            .filter(|(i, _)| i % k != fold)
            .map(|(_, c)| (*c).clone())
            .collect();
        let cal = fit(&train, &format!("fold {fold} of {k}"))?;
        let model = Model::calibrated(cal.clone());
        for (i, c) in usable.iter().enumerate().filter(|(i, _)| i % k == fold) {
            results[i] = Some(evaluate_case(c, &model)?);
        }
        cals.push(cal);
    }
    Ok((results.into_iter().flatten().collect(), cals))
}

/// Evaluate every usable case with one model (no fitting): the "before" figures.
pub fn evaluate_all(cases: &[FlightCase], model: &Model) -> Result<Vec<CaseResult>> {
    cases
        .iter()
        .filter(|c| c.burst_naturally())
        .map(|c| evaluate_case(c, model))
        .collect()
}

/// The burst factors a model implies on every usable case (for the day/night and film
/// temperature checks of docs/validation.md), with the film temperature at burst, K.
pub fn burst_factors_with_film(
    cases: &[FlightCase],
    model: &Model,
) -> Result<Vec<(String, f64, f64)>> {
    let mut out = Vec::new();
    for c in cases.iter().filter(|c| c.burst_naturally()) {
        let Some(b) = c.metrics.burst else { continue };
        let Some(x) = burst_factor(c, model)? else {
            continue;
        };
        let max = b.time_unix_s - c.metrics.launch.time_unix_s + BURST_SEARCH_MARGIN_S;
        let (_, pts) = c.fly(model, 99.0, max)?;
        let film = pts
            .iter()
            .find(|p| p.point.alt_m >= b.alt_m)
            .map(|p| p.film_temperature_k - p.air_temperature_k)
            .unwrap_or(f64::NAN);
        out.push((c.log.name.clone(), x, film));
    }
    Ok(out)
}
