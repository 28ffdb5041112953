//! Drag of a latex balloon (paper II.D): the Reynolds number (eq 14), the drag coefficient as a
//! function of it — Conner & Arena's latex-balloon fit (default), Morrison's smooth-sphere
//! correlation, or a constant — and the quasi-static terminal speed of eq 19 solved consistently
//! with C_d(Re(w)).
//!
//! Sources:
//! - J. P. Conner and A. S. Arena, "Near Space Balloon Performance Predictions", AIAA 2010-37
//!   (48th AIAA Aerospace Sciences Meeting, 2010): the piecewise fit of C_d(Re) from latex
//!   balloon flights, as DESIGN.md (Physics) states it.
//! - F. A. Morrison, *An Introduction to Fluid Mechanics*, Cambridge University Press, 2013,
//!   eq 8.83 ("Data correlation for drag coefficient for sphere", valid for Re < 10⁶).
//! - A. Sóbester et al., "High-Altitude Gas Balloon Trajectory Prediction: A Monte Carlo Model",
//!   AIAA J. 52(4), 2014, and its code ASTRA (`astra/flight_tools.py`, `balloonDrag`): a
//!   flight-fitted latex C_d at two levels with a transition in Re ([`LatexDragLaw`], made C¹ here); the
//!   default law is that form with constants fitted to 79 EOSS flights
//!   ([`crate::physics::calibration`], docs/validation.md).

use crate::plan::DragChoice;

/// Lower bound of the Conner & Arena polynomial, Re.
pub const CONNER_RE_LOW: f64 = 1.0e5;
/// Upper bound of the Conner & Arena polynomial, Re.
pub const CONNER_RE_HIGH: f64 = 1.2e6;
/// Conner & Arena subcritical C_d (Re < 1e5).
pub const CONNER_CD_SUBCRITICAL: f64 = 0.498_260_9;
/// Conner & Arena supercritical C_d (Re ≥ 1.2e6).
pub const CONNER_CD_SUPERCRITICAL: f64 = 0.141_602_4;

/// Reynolds number of the balloon, eq 14: Re = 2 ρ∞ v∞ r / μ∞ (density kg/m³, speed relative to
/// the air m/s, radius m, dynamic viscosity Pa·s). Uses |v|.
pub fn reynolds_number(
    density_kg_m3: f64,
    radius_m: f64,
    speed_mps: f64,
    viscosity_pa_s: f64,
) -> f64 {
    2.0 * density_kg_m3 * speed_mps.abs() * radius_m / viscosity_pa_s
}

/// Conner & Arena (2010) latex-balloon C_d(Re):
/// 0.4982609 for Re < 1e5;
/// 0.7119 − 2.568e-6 Re + 4.707e-12 Re² − 4.04e-18 Re³ + 1.309e-24 Re⁴ for 1e5 ≤ Re < 1.2e6;
/// 0.1416024 for Re ≥ 1.2e6.
/// The constants equal the polynomial at the bounds (to 1e-15), so the fit is continuous in value
/// (its slope jumps at both bounds).
pub fn conner_cd(re: f64) -> f64 {
    if re < CONNER_RE_LOW {
        CONNER_CD_SUBCRITICAL
    } else if re < CONNER_RE_HIGH {
        // Horner form of the quartic, same coefficients.
        0.7119 + re * (-2.568e-6 + re * (4.707e-12 + re * (-4.04e-18 + re * 1.309e-24)))
    } else {
        CONNER_CD_SUPERCRITICAL
    }
}

/// Morrison (2013) eq 8.83, smooth sphere:
/// C_d = 24/Re + 2.6 (Re/5) / (1 + (Re/5)^1.52) + 0.411 (Re/263000)^−7.94 / (1 + (Re/263000)^−8)
///       + 0.25 (Re/10⁶) / (1 + Re/10⁶).
/// Published for Re < 10⁶; habrisk uses it unchanged above (it stays between 0.13 and 0.25).
/// Re is floored at 1e-6 (Stokes regime) so that Re = 0 cannot divide by zero.
pub fn morrison_cd(re: f64) -> f64 {
    let re = re.max(1e-6);
    let a = re / 5.0;
    let b = re / 263_000.0;
    let c = re / 1.0e6;
    24.0 / re
        + 2.6 * a / (1.0 + a.powf(1.52))
        + 0.411 * b.powf(-7.94) / (1.0 + b.powf(-8.0))
        + 0.25 * c / (1.0 + c)
}

/// Re at which Morrison's Re²·C_d has its local maximum just before the drag crisis
/// (Re²C_d ≈ 1.9242e10 there; it falls to a local minimum ≈ 1.3631e10 at Re ≈ 3.53e5 and rises
/// again). Found by a 1-unit scan of eq 8.83; `tests::morrison_crisis_is_a_local_maximum` checks it.
pub const MORRISON_CRISIS_RE: f64 = 240_113.0;

/// A latex balloon's C_d in ASTRA's two-level form (Sóbester et al. 2014): `cd_low` below the
/// transition Reynolds number a = `re_transition`, falling over `re_width` to `cd_high` above
/// b = a + `re_width`.
///
/// ASTRA falls linearly in Re, which puts a kink (a jump of dC_d/dRe) at both ends of the fall.
/// habrisk falls along the cubic Hermite smoothstep s(t) = 3t² − 2t³ (the C¹ Hermite interpolant
/// with zero end slopes; Ebert et al., *Texturing and Modeling*, 3rd ed. 2003, §2.1) in log–log
/// coordinates: with t = ln(Re/a)/ln(b/a) ∈ [0, 1],
/// ln C_d = ln cd_low + s(t)·ln(cd_high/cd_low), continuous in value and slope at both ends, the
/// geometric mean √(cd_low·cd_high) at the geometric midpoint √(ab).
///
/// The quasi-static ascent speed solves C_d(Re)·Re² = c (eq 19); it is a continuous function of
/// the lift only where Re²C_d increases with Re, i.e. d ln C_d / d ln Re > −2. The steepest slope
/// of this fall is 1.5·ln(cd_low/cd_high)/ln(b/a) (at t = ½). ASTRA's 11 % width with EOSS's
/// levels (0.51 → 0.18) has a mean slope of −10: Re²C_d drops by 2.3× across the fall, the speed
/// jumps by ≈ 70 % where the balloon's Re crosses it, and RK4 at a 20 s step loses its order on
/// that jump (the starter's landing moved 13 m by day and 70 m at night against a 1.25 s
/// reference, with the kink smoothed or not). [`LatexDragLaw::monotone_width`] gives the narrowest
/// fall whose steepest slope is −1.5 (b/a = cd_low/cd_high): Re²C_d then grows at least as
/// Re^½, the speed is C¹ in the lift, and the fitted laws use at least that width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LatexDragLaw {
    pub cd_low: f64,
    pub cd_high: f64,
    /// Re where the fall begins.
    pub re_transition: f64,
    /// Width of the fall, in Re.
    pub re_width: f64,
}

/// ASTRA's published means (MANIFEST: 0.425 below Re 3.296e5, 0.225 above, over 0.363e5).
pub const ASTRA_LATEX: LatexDragLaw = LatexDragLaw {
    cd_low: 0.425,
    cd_high: 0.225,
    re_transition: 3.296e5,
    re_width: 0.363e5,
};

/// The cubic Hermite smoothstep 3t² − 2t³ on [0, 1]: 0 → 0, 1 → 1, slope 0 at both ends.
fn smoothstep(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

impl LatexDragLaw {
    /// Narrowest fall, in Re, that keeps Re²C_d increasing with a margin: the fall ends at
    /// b = a·cd_low/cd_high (so Re·C_d is equal at both ends), its steepest log–log slope is
    /// −1.5 and Re²C_d grows at least as Re^½ (see the type's doc). 0 when cd_high ≥ cd_low.
    pub fn monotone_width(cd_low: f64, cd_high: f64, re_transition: f64) -> f64 {
        re_transition * (cd_low / cd_high - 1.0).max(0.0)
    }

    /// Fraction t ∈ (0, 1) of the fall in ln Re, or None on a level.
    fn fraction(&self, re: f64) -> Option<f64> {
        let (a, b) = (self.re_transition, self.re_transition + self.re_width);
        (re > a && re < b).then(|| (re / a).ln() / (b / a).ln())
    }

    /// C_d at a Reynolds number.
    pub fn cd(&self, re: f64) -> f64 {
        if re <= self.re_transition {
            self.cd_low
        } else if re >= self.re_transition + self.re_width {
            self.cd_high
        } else {
            self.cd_on_fall(self.fraction(re).unwrap_or(0.0))
        }
    }

    /// dC_d/dRe (per unit Re): 0 on the levels; on the fall
    /// C_d · 6t(1 − t) · ln(cd_high/cd_low) / (Re · ln(b/a)).
    pub fn dcd_dre(&self, re: f64) -> f64 {
        self.cd_and_slope(re).1
    }

    /// C_d and dC_d/dRe at one Re from one evaluation of the fall (the ascent's Newton step needs
    /// both; [`Self::cd`] and [`Self::dcd_dre`] give the same values).
    fn cd_and_slope(&self, re: f64) -> (f64, f64) {
        match self.fraction(re) {
            None => (self.cd(re), 0.0),
            Some(t) => {
                let cd = self.cd_on_fall(t);
                let span = ((self.re_transition + self.re_width) / self.re_transition).ln();
                let slope =
                    cd * 6.0 * t * (1.0 - t) * (self.cd_high / self.cd_low).ln() / (re * span);
                (cd, slope)
            }
        }
    }

    /// C_d at the fraction t of the fall: the smoothstep between the two levels in ln C_d.
    fn cd_on_fall(&self, t: f64) -> f64 {
        crate::fastmath::exp(self.cd_low.ln() + smoothstep(t) * (self.cd_high / self.cd_low).ln())
    }

    /// Whether Re²C_d(Re) increases strictly across the fall: its log–log slope is 2 + the fall's,
    /// and the smoothstep's steepest log–log slope is 1.5·ln(cd_low/cd_high)/ln(b/a), so the law
    /// is monotonic when that is below 2 (every law at least [`Self::monotone_width`] wide, the
    /// fitted ones among them; ASTRA's narrow published fall is not).
    fn re2cd_is_monotonic(&self) -> bool {
        let b_over_a = (self.re_transition + self.re_width) / self.re_transition;
        self.cd_high >= self.cd_low || 1.5 * (self.cd_low / self.cd_high).ln() < 2.0 * b_over_a.ln()
    }

    /// Smallest root of C_d(Re)·Re² = c (see [`PreparedLatex::solve`], which this builds for
    /// one call).
    #[cfg(test)]
    fn solve(&self, c: f64) -> f64 {
        PreparedLatex::new(*self).solve(c)
    }
}

/// A [`LatexDragLaw`] with what its fall needs besides Re computed once: ln cd_low,
/// ln(cd_high/cd_low), ln(b/a), whether Re²C_d is monotonic and the C_d at the middle of the
/// fall (Newton's first guess). The ascent solves eq 19 at every evaluation and the fall had
/// recomputed these logarithms at every C_d (six `ln` per Newton step, eight more per solve:
/// 10 % of a full-physics member, issue 17). The expressions are those of [`LatexDragLaw::cd`]
/// and [`LatexDragLaw::dcd_dre`] in the same order, so every value is bit for bit the law's
/// (tested).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedLatex {
    law: LatexDragLaw,
    /// b = a + width, Re.
    re_end: f64,
    /// ln cd_low.
    ln_cd_low: f64,
    /// ln(cd_high/cd_low).
    ln_ratio: f64,
    /// ln(b/a).
    span: f64,
    /// [`LatexDragLaw::re2cd_is_monotonic`].
    monotonic: bool,
    /// C_d at (a + b)/2.
    cd_mid: f64,
}

impl PreparedLatex {
    /// The law with its constants.
    pub fn new(law: LatexDragLaw) -> PreparedLatex {
        let re_end = law.re_transition + law.re_width;
        let mut p = PreparedLatex {
            law,
            re_end,
            ln_cd_low: law.cd_low.ln(),
            ln_ratio: (law.cd_high / law.cd_low).ln(),
            span: (re_end / law.re_transition).ln(),
            monotonic: law.re2cd_is_monotonic(),
            cd_mid: 0.0,
        };
        p.cd_mid = p.cd(0.5 * (law.re_transition + re_end));
        p
    }

    /// Fraction t ∈ (0, 1) of the fall in ln Re, or None on a level
    /// ([`LatexDragLaw::fraction`]).
    #[inline]
    fn fraction(&self, re: f64) -> Option<f64> {
        let a = self.law.re_transition;
        (re > a && re < self.re_end).then(|| (re / a).ln() / self.span)
    }

    /// C_d at the fraction t of the fall ([`LatexDragLaw::cd_on_fall`]).
    #[inline]
    fn cd_on_fall(&self, t: f64) -> f64 {
        crate::fastmath::exp(self.ln_cd_low + smoothstep(t) * self.ln_ratio)
    }

    /// C_d at a Reynolds number ([`LatexDragLaw::cd`]).
    #[inline]
    pub fn cd(&self, re: f64) -> f64 {
        if re <= self.law.re_transition {
            self.law.cd_low
        } else if re >= self.re_end {
            self.law.cd_high
        } else {
            self.cd_on_fall(self.fraction(re).unwrap_or(0.0))
        }
    }

    /// C_d and dC_d/dRe ([`LatexDragLaw::cd_and_slope`]).
    #[inline]
    fn cd_and_slope(&self, re: f64) -> (f64, f64) {
        match self.fraction(re) {
            None => (self.cd(re), 0.0),
            Some(t) => {
                let cd = self.cd_on_fall(t);
                let slope = cd * 6.0 * t * (1.0 - t) * self.ln_ratio / (re * self.span);
                (cd, slope)
            }
        }
    }

    /// Smallest root of C_d(Re)·Re² = c, piece by piece: the constant pieces in closed form; on
    /// the fall, where Re²C_d is monotonic, Newton's method kept inside the bracket (bisection as
    /// the fallback; typically 3–5 steps), else bisection on 32 sub-intervals, each halved 60
    /// times, for the smallest root. The ascent calls this at every stage: the monotonic path
    /// replaced ≈ 90 evaluations of C_d (an `ln` and an `exp` each) per call (issue 17).
    pub fn solve(&self, c: f64) -> f64 {
        let law = &self.law;
        let low = (c / law.cd_low).sqrt();
        if low <= law.re_transition {
            return low;
        }
        let (a, b) = (law.re_transition, self.re_end);
        let g = |re: f64| self.cd(re) * re * re - c;
        if self.monotonic {
            if g(b) <= 0.0 {
                // The root is on the upper level.
                return (c / law.cd_high).sqrt().max(b);
            }
            // g(a) < 0 < g(b) (low > a) and g increases: one root inside.
            let (mut lo, mut hi) = (a, b);
            let mut x = (c / self.cd_mid).sqrt().clamp(a, b);
            for _ in 0..100 {
                let (cd, dcd) = self.cd_and_slope(x);
                let gx = cd * x * x - c;
                if gx < 0.0 {
                    lo = x;
                } else {
                    hi = x;
                }
                let slope = dcd * x * x + 2.0 * x * cd;
                let step = gx / slope;
                if step.abs() <= 1e-13 * x || hi - lo <= 1e-13 * x {
                    return (x - step).clamp(lo, hi);
                }
                let next = x - step;
                x = if next > lo && next < hi {
                    next
                } else {
                    0.5 * (lo + hi)
                };
            }
            return x;
        }
        let n = 32;
        let mut lo = a;
        for k in 1..=n {
            let hi = a + (b - a) * k as f64 / n as f64;
            if g(lo) <= 0.0 && g(hi) >= 0.0 {
                let (mut x0, mut x1) = (lo, hi);
                for _ in 0..60 {
                    let m = 0.5 * (x0 + x1);
                    if g(m) < 0.0 {
                        x0 = m;
                    } else {
                        x1 = m;
                    }
                }
                return 0.5 * (x0 + x1);
            }
            lo = hi;
        }
        (c / law.cd_high).sqrt().max(b)
    }
}

/// How C_d is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DragModel {
    /// ASTRA's two-level latex form with the given constants (the default, fitted).
    Latex(LatexDragLaw),
    /// Conner & Arena (2010), latex balloons.
    Conner,
    /// Morrison (2013), smooth sphere.
    Morrison,
    /// A constant C_d.
    Constant(f64),
}

impl DragModel {
    /// The model a plan's choice names; `calibrated` is the calibration's latex law.
    pub fn from_choice(choice: DragChoice, calibrated: LatexDragLaw) -> Self {
        match choice {
            DragChoice::Calibrated => DragModel::Latex(calibrated),
            DragChoice::Astra => DragModel::Latex(ASTRA_LATEX),
            other => DragModel::from(other),
        }
    }
}

impl From<DragChoice> for DragModel {
    /// `calibrated` maps to the shipped EOSS fit here; use [`DragModel::from_choice`] with a
    /// plan's own calibration.
    fn from(choice: DragChoice) -> Self {
        match choice {
            DragChoice::Calibrated => {
                DragModel::Latex(crate::physics::calibration::Calibration::EOSS.drag)
            }
            DragChoice::Astra => DragModel::Latex(ASTRA_LATEX),
            DragChoice::Conner => DragModel::Conner,
            DragChoice::Morrison => DragModel::Morrison,
            DragChoice::Constant(cd) => DragModel::Constant(cd),
        }
    }
}

impl DragModel {
    /// C_d at a Reynolds number.
    pub fn cd(&self, re: f64) -> f64 {
        match *self {
            DragModel::Latex(law) => law.cd(re),
            DragModel::Conner => conner_cd(re),
            DragModel::Morrison => morrison_cd(re),
            DragModel::Constant(cd) => cd,
        }
    }

    /// A short human description for reports.
    pub fn describe(&self) -> String {
        match *self {
            DragModel::Latex(l) => format!(
                "latex two-level Cd(Re) (ASTRA form): {} below Re {:.4e}, {} above Re {:.4e}",
                l.cd_low,
                l.re_transition,
                l.cd_high,
                l.re_transition + l.re_width
            ),
            DragModel::Conner => "Conner & Arena 2010 latex fit Cd(Re)".to_string(),
            DragModel::Morrison => "Morrison 2013 sphere correlation Cd(Re)".to_string(),
            DragModel::Constant(cd) => format!("constant Cd = {cd}"),
        }
    }
}

/// The solution of the quasi-static force balance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TerminalSpeed {
    /// Ascent speed, m/s (≥ 0).
    pub speed_mps: f64,
    /// Reynolds number at that speed (eq 14).
    pub reynolds: f64,
    /// Effective C_d (model value × scale factor).
    pub cd: f64,
}

/// Quasi-static speed at which drag balances a net upward force (eq 19):
/// F = ½ ρ s C_d(Re) A w², with Re = 2ρ r w/μ (eq 14) and s the C_d scale factor.
///
/// Substituting w = Re μ / (2ρ r) gives one equation in Re: s C_d(Re) Re² = 8 ρ F r² / (A μ²),
/// solved here by a bracketed Illinois (modified regula falsi) iteration in ln Re that always
/// terminates (at most 100 steps, bracket kept). Where Re²C_d(Re) is not monotonic (Morrison's
/// correlation between Re ≈ 2.4e5 and 3.5e5) the smallest root is taken: the branch a balloon
/// accelerating from rest reaches first. Conner & Arena's Re²C_d is monotonic (tested).
///
/// Returns speed 0 (not NaN) when the net force is ≤ 0 or an input is not physical.
pub fn terminal_speed(
    model: DragModel,
    cd_scale: f64,
    net_force_n: f64,
    density_kg_m3: f64,
    radius_m: f64,
    area_m2: f64,
    viscosity_pa_s: f64,
) -> TerminalSpeed {
    PreparedDrag::new(model).terminal_speed(
        cd_scale,
        net_force_n,
        density_kg_m3,
        radius_m,
        area_m2,
        viscosity_pa_s,
    )
}

/// A [`DragModel`] ready to be solved many times: the latex law's constants computed once
/// ([`PreparedLatex`]). Every value is the model's own, bit for bit; an ascent holds one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedDrag {
    model: DragModel,
    latex: Option<PreparedLatex>,
}

impl PreparedDrag {
    /// The model with its constants.
    pub fn new(model: DragModel) -> PreparedDrag {
        let latex = match model {
            DragModel::Latex(law) => Some(PreparedLatex::new(law)),
            _ => None,
        };
        PreparedDrag { model, latex }
    }

    /// The model.
    pub fn model(&self) -> DragModel {
        self.model
    }

    /// C_d at a Reynolds number ([`DragModel::cd`]).
    #[inline]
    pub fn cd(&self, re: f64) -> f64 {
        match &self.latex {
            Some(l) => l.cd(re),
            None => self.model.cd(re),
        }
    }

    /// [`terminal_speed`] with this model.
    pub fn terminal_speed(
        &self,
        cd_scale: f64,
        net_force_n: f64,
        density_kg_m3: f64,
        radius_m: f64,
        area_m2: f64,
        viscosity_pa_s: f64,
    ) -> TerminalSpeed {
        let inputs_ok = net_force_n > 0.0
            && density_kg_m3 > 0.0
            && radius_m > 0.0
            && area_m2 > 0.0
            && viscosity_pa_s > 0.0
            && cd_scale > 0.0
            && net_force_n.is_finite();
        if !inputs_ok {
            return TerminalSpeed {
                speed_mps: 0.0,
                reynolds: 0.0,
                cd: cd_scale * self.cd(0.0),
            };
        }
        let target = 8.0 * density_kg_m3 * net_force_n * radius_m * radius_m
            / (area_m2 * viscosity_pa_s * viscosity_pa_s);
        let re = match &self.latex {
            Some(l) => l.solve(target / cd_scale),
            None => solve_reynolds(self.model, cd_scale, target),
        };
        let cd = cd_scale * self.cd(re);
        TerminalSpeed {
            speed_mps: re * viscosity_pa_s / (2.0 * density_kg_m3 * radius_m),
            reynolds: re,
            cd,
        }
    }
}

/// Solve C_d(Re)·Re² = c for Conner & Arena's fit, piece by piece: the two constant pieces in
/// closed form, the quartic piece (where Re²C_d is increasing, tested) by Newton's method kept
/// inside the bracket [1e5, 1.2e6] with bisection as the fallback. At most 60 steps; typically 4.
fn solve_conner(c: f64) -> f64 {
    let sub = (c / CONNER_CD_SUBCRITICAL).sqrt();
    if sub < CONNER_RE_LOW {
        return sub;
    }
    let sup = (c / CONNER_CD_SUPERCRITICAL).sqrt();
    if sup >= CONNER_RE_HIGH {
        return sup;
    }
    // f(Re) = Re² P(Re) − c, increasing on the bracket, f(lo) < 0 ≤ f(hi) here.
    let f = |re: f64| {
        let p = conner_cd(re);
        let dp = -2.568e-6 + re * (2.0 * 4.707e-12 + re * (-3.0 * 4.04e-18 + re * 4.0 * 1.309e-24));
        (re * re * p - c, 2.0 * re * p + re * re * dp)
    };
    let (mut lo, mut hi) = (CONNER_RE_LOW, CONNER_RE_HIGH);
    // Start from the subcritical guess.
    let mut x = sub.clamp(lo, hi);
    for _ in 0..60 {
        let (fx, dfx) = f(x);
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let step = fx / dfx;
        // Converged (this also catches fx == 0 exactly, where x is a bracket end).
        if step.abs() <= 1e-12 * x {
            return x - step;
        }
        let next = x - step;
        x = if next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
    }
    x
}

/// Solve s·C_d(Re)·Re² = target for Re (smallest root; see [`terminal_speed`]).
fn solve_reynolds(model: DragModel, scale: f64, target: f64) -> f64 {
    match model {
        DragModel::Constant(cd) => return (target / (scale * cd)).sqrt(),
        DragModel::Conner => return solve_conner(target / scale),
        DragModel::Latex(law) => return PreparedLatex::new(law).solve(target / scale),
        DragModel::Morrison => {}
    }
    let ln_target = target.ln();
    // g(x) = ln(s C_d(e^x)) + 2x − ln target, increasing where Re²C_d is.
    let g = |x: f64| (scale * model.cd(x.exp())).ln() + 2.0 * x - ln_target;
    // Starting bracket from C_d bounds 0.05..1, widened if needed (Morrison's Stokes branch has
    // C_d > 1 below Re ≈ 100).
    let mut a = 0.5 * (ln_target - (scale * 1.0).ln());
    let mut b = 0.5 * (ln_target - (scale * 0.05).ln());
    // Morrison: keep the bracket on one monotonic side of the crisis maximum so that the root
    // found is the smallest one.
    let (mut floor_a, mut cap_b) = (f64::NEG_INFINITY, f64::INFINITY);
    if model == DragModel::Morrison {
        let x_star = MORRISON_CRISIS_RE.ln();
        if g(x_star) >= 0.0 {
            cap_b = x_star;
        } else {
            floor_a = x_star;
        }
    }
    b = b.min(cap_b);
    a = a.max(floor_a);
    if a >= b {
        if cap_b.is_finite() {
            a = b - 1.0;
        } else {
            b = a + 1.0;
        }
    }
    let mut ga = g(a);
    let mut widen = 0;
    while ga > 0.0 && widen < 60 {
        a = (a - 1.0).max(floor_a);
        ga = g(a);
        widen += 1;
    }
    let mut gb = g(b);
    widen = 0;
    while gb < 0.0 && widen < 60 {
        b = (b + 1.0).min(cap_b);
        gb = g(b);
        widen += 1;
    }
    if !(ga <= 0.0 && gb >= 0.0) {
        // Cannot happen for the three models (C_d is bounded and positive); fall back to the
        // constant-C_d answer at the starting guess rather than return NaN.
        return (target / (scale * model.cd(a.exp()))).sqrt();
    }
    // Illinois iteration.
    let mut side = 0i8;
    let mut x = b;
    for _ in 0..100 {
        let denom = gb - ga;
        x = if denom.abs() > 0.0 {
            (a * gb - b * ga) / denom
        } else {
            0.5 * (a + b)
        };
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let gx = g(x);
        if gx.abs() < 1e-13 || (b - a) < 1e-12 {
            break;
        }
        if gx > 0.0 {
            b = x;
            gb = gx;
            if side == 1 {
                ga *= 0.5;
            }
            side = 1;
        } else {
            a = x;
            ga = gx;
            if side == -1 {
                gb *= 0.5;
            }
            side = -1;
        }
    }
    x.exp()
}

#[cfg(test)]
mod tests;
