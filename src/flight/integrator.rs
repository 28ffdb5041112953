//! Fixed-step classical RK4 over the state (lat, lon, alt, T_gas, T_film), with the stage's
//! terminators located inside the step (not "at the last whole step").
//!
//! The film temperature is stiff (time constant 1/λ of a few seconds, against minutes for the
//! flight), which would cap explicit RK4 near hλ = 2.78, i.e. a 7 s step, and a small balloon's
//! gas high up has a time constant of 7 s. Each temperature's equation is therefore split as
//! dT/dt = −λ T + N, with λ the model's `film_relaxation_rate_per_s` / `gas_relaxation_rate_per_s`
//! at the start of the step and N = dT/dt + λ T, and the linear part is integrated exactly: the
//! exponential time-differencing RK4 of S. M. Cox and P. C. Matthews, "Exponential time
//! differencing for stiff systems", J. Comput. Phys. 176, 430–455 (2002), eqs 26–29, with the
//! φ-function form of the weights of A.-K. Kassam and L. N. Trefethen, SIAM J. Sci. Comput. 26,
//! 1214 (2005). For λ = 0 it is the classical RK4 exactly (same stages, same weights), and
//! position and altitude are always integrated by the classical RK4. docs/convergence.md shows
//! the landing converged to centimetres at steps where plain RK4 on the film diverges.
//!
//! Horizontal equations (DESIGN.md, paper III.A: the balloon moves with the wind):
//! dφ/dt = v / (R + h), dλ/dt = u / ((R + h) cos φ), R = 6 371 009 m, φ and λ in radians.
//! Events: after a step from y₀ to y₁ whose event function changes sign, the step length θh with
//! g(y(θh)) = 0 is found by the Illinois variant of regula falsi, re-integrating one RK4 step of
//! length θh from y₀ at each iterate; the event point is that state, to the integrator's accuracy.
//! Leaving the weather's coverage ends the flight at the last point inside, with status
//! `left_coverage` (never clamped).

use std::cell::Cell;

use super::{Conditions, FlightState, PathPoint, VerticalModel};
use crate::atmosphere::R_EARTH;
use crate::fastmath::cos_deg;
use crate::outcome::FlightStatus;
use crate::weather::{Bracket, Needs, OutOfCoverage, SurfaceState, Weather};

/// Perturbs the wind at a point (the ensemble's wind error field); the identity for the nominal
/// flight.
pub trait WindPerturbation {
    /// The perturbed (east, north) wind at a point, m/s.
    fn perturb(&self, lat_deg: f64, lon_deg: f64, east_mps: f64, north_mps: f64) -> (f64, f64);
}

/// No perturbation.
pub struct NoPerturbation;

impl WindPerturbation for NoPerturbation {
    fn perturb(&self, _lat: f64, _lon: f64, east_mps: f64, north_mps: f64) -> (f64, f64) {
        (east_mps, north_mps)
    }
}

/// Which stage a point belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Ascent,
    Descent,
}

/// One accepted point of the path with what the outputs need there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackPoint {
    pub state: FlightState,
    pub point: PathPoint,
    pub phase: Phase,
    pub vertical_speed_mps: f64,
    pub air_temperature_k: f64,
    pub radius_m: f64,
    /// The gas and film temperatures the stage's model uses here, K
    /// ([`VerticalModel::temperatures_k`]: the state's, or the air's when the model does not
    /// integrate them).
    pub gas_temperature_k: f64,
    pub film_temperature_k: f64,
}

/// Settings of one integration.
pub struct FlightSetup<'a> {
    pub weather: &'a dyn Weather,
    pub wind: &'a dyn WindPerturbation,
    /// Absolute launch time, Unix s.
    pub launch_unix_s: f64,
    /// RK4 step, s.
    pub time_step_s: f64,
    /// A flight still aloft after this long ends with status `max_time`, s.
    pub max_duration_s: f64,
}

/// How a flight went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightResult {
    pub status: FlightStatus,
    pub launch: TrackPoint,
    /// The burst point (located inside its step) exactly as the track carries it: the ascent
    /// stage's last point, `Phase::Ascent` (the descent starts from its state and is not
    /// observed again there); `None` if the flight ended before bursting.
    pub burst: Option<TrackPoint>,
    /// The last point: the landing when `status` is `Landed`.
    pub end: TrackPoint,
}

const N: usize = 5;
type Vector = [f64; N];

fn to_vector(s: &FlightState) -> Vector {
    [
        s.lat_deg,
        s.lon_deg,
        s.alt_m,
        s.gas_temperature_k,
        s.film_temperature_k,
    ]
}

fn from_vector(t_s: f64, y: &Vector) -> FlightState {
    FlightState {
        t_s,
        lat_deg: y[0],
        lon_deg: wrap_longitude(y[1]),
        alt_m: y[2],
        gas_temperature_k: y[3],
        film_temperature_k: y[4],
    }
}

/// Longitude into −180..180 as a path crosses the antimeridian.
fn wrap_longitude(lon: f64) -> f64 {
    if (-180.0..180.0).contains(&lon) {
        lon
    } else {
        (lon + 180.0).rem_euclid(360.0) - 180.0
    }
}

fn axpy(y: &Vector, h: f64, k: &Vector) -> Vector {
    let mut out = *y;
    for i in 0..N {
        out[i] += h * k[i];
    }
    out
}

/// Indices of the gas and film temperatures in the state vector.
const GAS: usize = 3;
const FILM: usize = 4;

/// 180/π.
const DEGREES_PER_RADIAN: f64 = 180.0 / std::f64::consts::PI;

/// An evaluated point: the derivative and the conditions it was computed under.
#[derive(Clone, Copy)]
struct Eval {
    dy: Vector,
    at: Conditions,
    /// λ of the gas and film equations, 1/s (see the module doc).
    lambda: [f64; 2],
}

/// 1/k! for k = 0..22.
const INV_FACTORIAL: [f64; 23] = {
    let mut f = [1.0f64; 23];
    let mut k = 1;
    while k < 23 {
        f[k] = f[k - 1] / k as f64;
        k += 1;
    }
    f
};

/// φ₁, φ₂, φ₃ of z (φ₀ = eᶻ, φ_{k+1}(z) = (φ_k(z) − 1/k!)/z; φ_k(0) = 1/k!), for z ≤ 0: the
/// Taylor series Σ zʲ/(j+k)! for |z| < 1 (where the recurrence would cancel), the recurrence
/// otherwise (where it divides errors by |z| ≥ 1).
#[cfg(test)]
fn phi123(z: f64) -> (f64, f64, f64) {
    phi123_from(z, crate::fastmath::exp(z))
}

/// [`phi123`] with `e` = eᶻ already known (the step needs eᶻ itself): for |z| ≥ 1,
/// φ₁ = (eᶻ − 1)/z, where eᶻ − 1 ∈ [−1, −0.63] loses nothing to cancellation (within 2e-16 of
/// `exp_m1`, which this saves).
fn phi123_from(z: f64, e: f64) -> (f64, f64, f64) {
    if z.abs() < 1.0 {
        // Σ_{j=0}^{19} zʲ/(j+k)!: the first omitted term is below 1/20! ≈ 4e-19.
        // Horner from the highest term down.
        let (mut p1, mut p2, mut p3) = (0.0, 0.0, 0.0);
        for j in (0..20).rev() {
            p1 = p1 * z + INV_FACTORIAL[j + 1];
            p2 = p2 * z + INV_FACTORIAL[j + 2];
            p3 = p3 * z + INV_FACTORIAL[j + 3];
        }
        (p1, p2, p3)
    } else {
        let p1 = (e - 1.0) / z;
        let p2 = (p1 - 1.0) / z;
        let p3 = (p2 - 0.5) / z;
        (p1, p2, p3)
    }
}

/// φ₁ alone ([`phi123_from`]'s first value, the same expressions).
fn phi1_from(z: f64, e: f64) -> f64 {
    if z.abs() < 1.0 {
        let mut p1 = 0.0;
        for j in (0..20).rev() {
            p1 = p1 * z + INV_FACTORIAL[j + 1];
        }
        p1
    } else {
        (e - 1.0) / z
    }
}

/// The weights of one exponential RK4 step of length h for one component (Cox & Matthews 2002,
/// eqs 26–29, in Kassam & Trefethen's φ form) with z = −λh:
/// half-step stages u_n e^{z/2} + (h/2) φ₁(z/2) N, and
/// u_{n+1} = eᶻ u_n + h[(φ₁ − 3φ₂ + 4φ₃) N₁ + 2(φ₂ − 2φ₃)(N₂ + N₃) + (4φ₃ − φ₂) N₄].
/// At z = 0 these are RK4's 1, h/2, and h/6, h/3, h/6.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ExponentialWeights {
    /// e^{z/2}.
    half_decay: f64,
    /// (h/2) φ₁(z/2).
    half_gain: f64,
    /// eᶻ.
    decay: f64,
    /// h(φ₁ − 3φ₂ + 4φ₃), h(φ₂ − 2φ₃), h(4φ₃ − φ₂).
    w1: f64,
    w23: f64,
    w4: f64,
}

impl ExponentialWeights {
    fn new(lambda_per_s: f64, h: f64) -> ExponentialWeights {
        let z = -lambda_per_s * h;
        let (decay, half_decay) = (crate::fastmath::exp(z), crate::fastmath::exp(0.5 * z));
        let (p1, p2, p3) = phi123_from(z, decay);
        let half_p1 = phi1_from(0.5 * z, half_decay);
        ExponentialWeights {
            half_decay,
            half_gain: 0.5 * h * half_p1,
            decay,
            w1: h * (p1 - 3.0 * p2 + 4.0 * p3),
            w23: h * (p2 - 2.0 * p3),
            w4: h * (4.0 * p3 - p2),
        }
    }
}

/// One stage's integration: the models, and the flight's memory of its last weather query.
///
/// Evaluations come in two kinds. At accepted points and event tests (`Needs::ALL`) everything
/// is read: the outputs and the zone checker need the pressure (flight levels) and the terrain
/// (AGL limits, the ground). At the inner RK4 stages only what the model's `rates` reads
/// ([`VerticalModel::needs`]) is read; where that excludes the surface, the stage's conditions
/// carry the surface of the last full evaluation (which such a model does not look at).
struct Stepper<'a> {
    setup: &'a FlightSetup<'a>,
    model: &'a dyn VerticalModel,
    stage_needs: Needs,
    bracket: Cell<Bracket>,
    surface: Cell<SurfaceState>,
}

impl<'a> Stepper<'a> {
    fn new(setup: &'a FlightSetup<'a>, model: &'a dyn VerticalModel) -> Stepper<'a> {
        Stepper {
            setup,
            model,
            stage_needs: model.needs(),
            bracket: Cell::new(Bracket::default()),
            surface: Cell::new(SurfaceState {
                terrain_m: f64::NAN,
                albedo: None,
                ground_temperature_k: None,
            }),
        }
    }

    #[inline(always)]
    fn conditions(&self, s: &FlightState, needs: Needs) -> Result<Conditions, OutOfCoverage> {
        let time_unix_s = self.setup.launch_unix_s + s.t_s;
        if !(s.lat_deg.abs() <= 90.0 && s.alt_m.is_finite()) {
            return Err(OutOfCoverage);
        }
        let mut bracket = self.bracket.get();
        let sampled = self.setup.weather.sample(
            &mut bracket,
            time_unix_s,
            s.lat_deg,
            s.lon_deg,
            s.alt_m,
            needs,
        );
        self.bracket.set(bracket);
        let (air, surface) = sampled?;
        let surface = match surface {
            Some(x) => {
                self.surface.set(x);
                x
            }
            None => self.surface.get(),
        };
        Ok(Conditions {
            time_unix_s,
            air,
            surface,
        })
    }

    /// A full evaluation (accepted points, event tests).
    #[inline(always)]
    fn eval(&self, t_s: f64, y: &Vector) -> Result<Eval, OutOfCoverage> {
        self.eval_with(t_s, y, Needs::ALL)
    }

    /// An inner RK4 stage: only what the model reads.
    #[inline(always)]
    fn eval_stage(&self, t_s: f64, y: &Vector) -> Result<Eval, OutOfCoverage> {
        self.eval_with(t_s, y, self.stage_needs)
    }

    #[inline(always)]
    fn eval_with(&self, t_s: f64, y: &Vector, needs: Needs) -> Result<Eval, OutOfCoverage> {
        let s = from_vector(t_s, y);
        // The metric factors (degrees per metre north and east) depend on the state only:
        // computed first, their divisions run while the weather is read instead of after it.
        let r = R_EARTH + s.alt_m;
        let deg_per_m_north = DEGREES_PER_RADIAN / r;
        let deg_per_m_east = DEGREES_PER_RADIAN / (r * cos_deg(s.lat_deg).max(1e-9));
        let at = self.conditions(&s, needs)?;
        let (u, v) = self.setup.wind.perturb(
            s.lat_deg,
            s.lon_deg,
            at.air.wind_east_mps,
            at.air.wind_north_mps,
        );
        let rates = self.model.rates(&s, &at);
        Ok(Eval {
            dy: [
                v * deg_per_m_north,
                u * deg_per_m_east,
                rates.vertical_speed_mps,
                rates.gas_temperature_rate_k_per_s,
                rates.film_temperature_rate_k_per_s,
            ],
            at,
            lambda: [
                rates.gas_relaxation_rate_per_s,
                rates.film_relaxation_rate_per_s,
            ],
        })
    }

    /// One RK4 step of length h from (t, y) whose first stage `e0` is already known: classical
    /// RK4, with the temperatures' linear parts integrated exactly when their λ > 0 (module
    /// doc).
    fn step(&self, t: f64, y: &Vector, e0: &Eval, h: f64) -> Result<Vector, OutOfCoverage> {
        let k1 = &e0.dy;
        if e0.lambda.iter().any(|&l| l > 0.0) {
            return self.step_exponential(t, y, k1, e0.lambda, h);
        }
        // The classical RK4 when nothing is stiff (what `step_exponential` gives at λ = 0 up to
        // rounding, but one path for both made the standard profile 25 % slower, measured).
        let k2 = self.eval_stage(t + 0.5 * h, &axpy(y, 0.5 * h, k1))?.dy;
        let k3 = self.eval_stage(t + 0.5 * h, &axpy(y, 0.5 * h, &k2))?.dy;
        let k4 = self.eval_stage(t + h, &axpy(y, h, &k3))?.dy;
        let mut out = *y;
        for i in 0..N {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        Ok(out)
    }

    /// [`Self::step`] with the gas and film components by exponential RK4 (Cox & Matthews
    /// 2002, eqs 26–29): position and altitude see exactly the classical RK4 stages.
    fn step_exponential(
        &self,
        t: f64,
        y: &Vector,
        k1: &Vector,
        lambda: [f64; 2],
        h: f64,
    ) -> Result<Vector, OutOfCoverage> {
        let thermal = [GAS, FILM];
        let w = lambda.map(|l| ExponentialWeights::new(l, h));
        // N = dT/dt + λ T of each temperature at a stage.
        let n = |k: &Vector, u: &Vector| [0, 1].map(|j| k[thermal[j]] + lambda[j] * u[thermal[j]]);
        let n1 = n(k1, y);
        let mut a = axpy(y, 0.5 * h, k1);
        for (j, &i) in thermal.iter().enumerate() {
            a[i] = w[j].half_decay * y[i] + w[j].half_gain * n1[j];
        }
        let k2 = self.eval_stage(t + 0.5 * h, &a)?.dy;
        let n2 = n(&k2, &a);
        let mut b = axpy(y, 0.5 * h, &k2);
        for (j, &i) in thermal.iter().enumerate() {
            b[i] = w[j].half_decay * y[i] + w[j].half_gain * n2[j];
        }
        let k3 = self.eval_stage(t + 0.5 * h, &b)?.dy;
        let n3 = n(&k3, &b);
        let mut c = axpy(y, h, &k3);
        for (j, &i) in thermal.iter().enumerate() {
            c[i] = w[j].half_decay * a[i] + w[j].half_gain * (2.0 * n3[j] - n1[j]);
        }
        let k4 = self.eval_stage(t + h, &c)?.dy;
        let n4 = n(&k4, &c);
        let mut out = *y;
        for i in 0..N {
            out[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        for (j, &i) in thermal.iter().enumerate() {
            out[i] = w[j].decay * y[i]
                + w[j].w1 * n1[j]
                + 2.0 * w[j].w23 * (n2[j] + n3[j])
                + w[j].w4 * n4[j];
        }
        Ok(out)
    }

    fn track(&self, s: FlightState, e: &Eval, phase: Phase) -> TrackPoint {
        let (gas_temperature_k, film_temperature_k) = self.model.temperatures_k(&s, &e.at);
        TrackPoint {
            state: s,
            point: PathPoint {
                time_unix_s: e.at.time_unix_s,
                lat_deg: s.lat_deg,
                lon_deg: s.lon_deg,
                alt_m: s.alt_m,
                pressure_pa: e.at.air.pressure_pa,
                terrain_m: e.at.surface.terrain_m,
            },
            phase,
            vertical_speed_mps: e.dy[2],
            air_temperature_k: e.at.air.temperature_k,
            radius_m: self.model.radius_m(&s, &e.at),
            gas_temperature_k,
            film_temperature_k,
        }
    }
}

/// The event functions of a stage: its own terminator, and for the descent the ground
/// (altitude − terrain, which ends the flight when it reaches zero).
fn event_value(model: &dyn VerticalModel, phase: Phase, s: &FlightState, at: &Conditions) -> f64 {
    match phase {
        Phase::Ascent => model.terminator(s, at).unwrap_or(f64::NEG_INFINITY),
        Phase::Descent => at.surface.terrain_m - s.alt_m,
    }
}

/// Outcome of running one stage.
enum StageEnd {
    /// The stage's event was reached at this point.
    Event(TrackPoint),
    /// The flight left the weather's coverage after this point.
    LeftCoverage(TrackPoint),
    /// The maximum duration was reached at this point.
    MaxTime(TrackPoint),
    /// The stage's first point is outside the weather.
    StartUncovered,
}

fn run_stage(
    setup: &FlightSetup,
    model: &dyn VerticalModel,
    phase: Phase,
    start: FlightState,
    observer: &mut dyn FnMut(&TrackPoint),
    emit_start: bool,
) -> StageEnd {
    let stepper = Stepper::new(setup, model);
    let h = setup.time_step_s;
    let mut t = start.t_s;
    let mut y = to_vector(&start);
    let Ok(mut e0) = stepper.eval(t, &y) else {
        // Only reachable if the start point itself is uncovered.
        return StageEnd::StartUncovered;
    };
    let mut p0 = stepper.track(from_vector(t, &y), &e0, phase);
    if emit_start {
        observer(&p0);
    }
    let mut g0 = event_value(model, phase, &p0.state, &e0.at);
    if g0 >= 0.0 {
        return StageEnd::Event(p0);
    }
    loop {
        if t >= setup.max_duration_s {
            return StageEnd::MaxTime(p0);
        }
        let y1 = match stepper.step(t, &y, &e0, h) {
            Ok(v) => v,
            Err(OutOfCoverage) => return StageEnd::LeftCoverage(p0),
        };
        let e1 = match stepper.eval(t + h, &y1) {
            Ok(e) => e,
            Err(OutOfCoverage) => return StageEnd::LeftCoverage(p0),
        };
        let s1 = from_vector(t + h, &y1);
        let g1 = event_value(model, phase, &s1, &e1.at);
        if g1 >= 0.0 {
            // Locate the event inside the step: Illinois regula falsi on θ ∈ (0, 1].
            let (mut lo, mut glo, mut hi, mut ghi) = (0.0f64, g0, 1.0f64, g1);
            let mut best = (1.0, y1, e1);
            let mut side = 0i8;
            for _ in 0..30 {
                let theta = (lo - glo * (hi - lo) / (ghi - glo)).clamp(lo, hi);
                let yt = match stepper.step(t, &y, &e0, theta * h) {
                    Ok(v) => v,
                    Err(OutOfCoverage) => break,
                };
                let et = match stepper.eval(t + theta * h, &yt) {
                    Ok(e) => e,
                    Err(OutOfCoverage) => break,
                };
                let gt = event_value(model, phase, &from_vector(t + theta * h, &yt), &et.at);
                if gt.abs() < 1e-6 {
                    // Converged, from either side: this iterate is the event point.
                    best = (theta, yt, et);
                    break;
                }
                if gt >= 0.0 {
                    best = (theta, yt, et);
                    hi = theta;
                    ghi = gt;
                    if side == 1 {
                        glo *= 0.5;
                    }
                    side = 1;
                } else {
                    lo = theta;
                    glo = gt;
                    if side == -1 {
                        ghi *= 0.5;
                    }
                    side = -1;
                }
                if (hi - lo) * h < 1e-6 {
                    break;
                }
            }
            let (theta, ye, ee) = best;
            let se = from_vector(t + theta * h, &ye);
            let pe = stepper.track(se, &ee, phase);
            observer(&pe);
            return StageEnd::Event(pe);
        }
        let p1 = stepper.track(s1, &e1, phase);
        observer(&p1);
        t += h;
        y = y1;
        e0 = e1;
        p0 = p1;
        g0 = g1;
    }
}

/// Fly ascent then descent from `start` (t_s = 0 at launch), calling `observer` with every
/// accepted point in order (launch, each step, burst, each step, landing). Returns `None` when the
/// launch point itself is outside the weather.
pub fn fly(
    setup: &FlightSetup,
    ascent: &dyn VerticalModel,
    descent: &dyn VerticalModel,
    start: FlightState,
    observer: &mut dyn FnMut(&TrackPoint),
) -> Option<FlightResult> {
    let mut launch: Option<TrackPoint> = None;
    let mut first = |p: &TrackPoint| {
        if launch.is_none() {
            launch = Some(*p);
        }
        observer(p);
    };
    let ascent_end = run_stage(setup, ascent, Phase::Ascent, start, &mut first, true);
    let launch = launch?;
    let burst = match ascent_end {
        StageEnd::Event(p) => p,
        StageEnd::LeftCoverage(p) => {
            return Some(FlightResult {
                status: FlightStatus::LeftCoverage,
                launch,
                burst: None,
                end: p,
            });
        }
        StageEnd::MaxTime(p) => {
            return Some(FlightResult {
                status: FlightStatus::MaxTime,
                launch,
                burst: None,
                end: p,
            });
        }
        StageEnd::StartUncovered => return None,
    };
    let descent_end = run_stage(setup, descent, Phase::Descent, burst.state, observer, false);
    let (status, end) = match descent_end {
        StageEnd::Event(p) => (FlightStatus::Landed, p),
        StageEnd::LeftCoverage(p) => (FlightStatus::LeftCoverage, p),
        StageEnd::MaxTime(p) => (FlightStatus::MaxTime, p),
        StageEnd::StartUncovered => (FlightStatus::LeftCoverage, burst),
    };
    Some(FlightResult {
        status,
        launch,
        burst: Some(burst),
        end,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flight::VerticalRates;
    use crate::weather::builtin::BuiltinWeather;

    #[test]
    fn phi_functions_match_their_closed_forms_and_limits() {
        assert_eq!(phi123(0.0), (1.0, 0.5, 1.0 / 6.0));
        // The closed forms, where they do not cancel.
        for z in [-0.3, -0.999_999, -1.000_001, -2.0, -10.0, -60.0] {
            let (p1, p2, p3) = phi123(z);
            let e = f64::exp(z);
            let c1 = (e - 1.0) / z;
            let c2 = (e - 1.0 - z) / (z * z);
            let c3 = (e - 1.0 - z - 0.5 * z * z) / (z * z * z);
            for (a, b) in [(p1, c1), (p2, c2), (p3, c3)] {
                assert!((a - b).abs() <= 1e-10 * b.abs(), "z {z}: {a} vs {b}");
            }
        }
        // Near 0 (where the closed form of φ₃ is wrong in its first digit): two Taylor terms.
        let z = -1e-6;
        let (p1, p2, p3) = phi123(z);
        assert!((p1 - (1.0 + z / 2.0)).abs() < 1e-12);
        assert!((p2 - (0.5 + z / 6.0)).abs() < 1e-12);
        assert!((p3 - (1.0 / 6.0 + z / 24.0)).abs() < 1e-12);
        // φ₁ alone is the triple's first value.
        for z in [-0.2, -0.999, -1.0, -3.0, -8.0] {
            assert_eq!(phi1_from(z, z.exp()), phi123_from(z, z.exp()).0);
        }
        // No jump where the method changes.
        let (a, b) = (phi123(-1.0 + 1e-12), phi123(-1.0 - 1e-12));
        assert!(
            (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12 && (a.2 - b.2).abs() < 1e-12
        );
    }

    #[test]
    fn exponential_weights_are_rk4_at_zero_rate() {
        let w = ExponentialWeights::new(0.0, 8.0);
        assert_eq!((w.half_decay, w.decay), (1.0, 1.0));
        assert!((w.half_gain - 4.0).abs() < 1e-15);
        for x in [w.w1, w.w23, w.w4] {
            assert!((x - 8.0 / 6.0).abs() < 1e-14, "{x}");
        }
    }

    /// A film that relaxes at λ towards a temperature rising linearly in time, carried by a
    /// balloon rising at 1 m/s: T' = −λ(T − a − b t), exactly T = a + b t − b/λ + (T₀ − a +
    /// b/λ) e^{−λt}.
    struct Relaxing {
        lambda: f64,
        report_lambda: bool,
    }
    const A_K: f64 = 250.0;
    const B_K_PER_S: f64 = 0.01;

    impl VerticalModel for Relaxing {
        fn rates(&self, s: &FlightState, _at: &Conditions) -> VerticalRates {
            VerticalRates {
                vertical_speed_mps: 1.0,
                film_temperature_rate_k_per_s: -self.lambda
                    * (s.film_temperature_k - A_K - B_K_PER_S * s.t_s),
                film_relaxation_rate_per_s: if self.report_lambda { self.lambda } else { 0.0 },
                ..VerticalRates::default()
            }
        }
        fn terminator(&self, s: &FlightState, _at: &Conditions) -> Option<f64> {
            Some(s.alt_m - 2150.0)
        }
        fn radius_m(&self, _s: &FlightState, _at: &Conditions) -> f64 {
            0.0
        }
    }

    struct Falling;
    impl VerticalModel for Falling {
        fn rates(&self, _s: &FlightState, _at: &Conditions) -> VerticalRates {
            VerticalRates {
                vertical_speed_mps: -50.0,
                ..VerticalRates::default()
            }
        }
        fn terminator(&self, _s: &FlightState, _at: &Conditions) -> Option<f64> {
            None
        }
        fn radius_m(&self, _s: &FlightState, _at: &Conditions) -> f64 {
            0.0
        }
    }

    /// The film at burst (t = 2000 s) after a flight at step h.
    fn film_at_burst(model: &Relaxing, h: f64) -> f64 {
        let weather = BuiltinWeather::new("midlatitude", 150.0).expect("built-in");
        let setup = FlightSetup {
            weather: &weather,
            wind: &NoPerturbation,
            launch_unix_s: 1.777e9,
            time_step_s: h,
            max_duration_s: 10_000.0,
        };
        let start = FlightState {
            t_s: 0.0,
            lat_deg: 39.0,
            lon_deg: -77.0,
            alt_m: 150.0,
            gas_temperature_k: 288.0,
            film_temperature_k: 280.0,
        };
        let r = fly(&setup, model, &Falling, start, &mut |_| {}).expect("covered");
        let burst = r.burst.expect("burst");
        assert!(
            (burst.state.t_s - 2000.0).abs() < 1e-6,
            "{}",
            burst.state.t_s
        );
        burst.state.film_temperature_k
    }

    #[test]
    fn a_stiff_film_is_integrated_exactly_at_long_steps() {
        let lambda = 0.5; // 1/λ = 2 s, as stiff as the real film
        let t = 2000.0;
        let exact = A_K + B_K_PER_S * t - B_K_PER_S / lambda
            + (280.0 - A_K + B_K_PER_S / lambda) * f64::exp(-lambda * t);
        for h in [1.0, 8.0, 20.0, 50.0] {
            let got = film_at_burst(
                &Relaxing {
                    lambda,
                    report_lambda: true,
                },
                h,
            );
            assert!((got - exact).abs() < 1e-9, "h {h}: {got} vs {exact}");
        }
        // Plain RK4 (λ not reported) is fine at 1 s and diverges at 20 s (hλ = 10 > 2.78).
        let plain = |h| {
            film_at_burst(
                &Relaxing {
                    lambda,
                    report_lambda: false,
                },
                h,
            )
        };
        assert!((plain(1.0) - exact).abs() < 1e-6);
        let diverged = plain(20.0);
        assert!(
            diverged.is_nan() || (diverged - exact).abs() > 1.0,
            "{diverged}"
        );
    }
}
