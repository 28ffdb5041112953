//! Tests of the drag laws and the terminal-speed solve.

use super::*;

fn poly(re: f64) -> f64 {
    0.7119 - 2.568e-6 * re + 4.707e-12 * re * re - 4.04e-18 * re.powi(3) + 1.309e-24 * re.powi(4)
}

/// The published constants are the polynomial's values at the bounds: the jump is below 1e-15
/// at Re = 1e5 and below 1e-15 at Re = 1.2e6 (measured: 0 and 1.9e-16 in f64 with the Horner form, 4.6e-16 with powers).
#[test]
fn conner_fit_is_continuous_at_both_bounds() {
    // The jump of the published fit itself: polynomial at the bound minus the constant.
    eprintln!(
        "Conner jumps: at 1e5 {:e}, at 1.2e6 {:e}",
        poly(CONNER_RE_LOW) - CONNER_CD_SUBCRITICAL,
        CONNER_CD_SUPERCRITICAL - conner_cd(CONNER_RE_HIGH * (1.0 - 1e-15))
    );
    let below = conner_cd(CONNER_RE_LOW * (1.0 - 1e-12));
    let at = conner_cd(CONNER_RE_LOW);
    assert!((below - at).abs() < 1e-12, "jump at 1e5: {}", below - at);
    assert!((at - 0.498_260_9).abs() < 1e-12);
    let below = conner_cd(CONNER_RE_HIGH * (1.0 - 1e-12));
    let at = conner_cd(CONNER_RE_HIGH);
    assert!((below - at).abs() < 1e-9, "jump at 1.2e6: {}", below - at);
    assert!((poly(CONNER_RE_HIGH) - CONNER_CD_SUPERCRITICAL).abs() < 1e-12);
    assert!((poly(CONNER_RE_LOW) - CONNER_CD_SUBCRITICAL).abs() < 1e-12);
}

#[test]
fn conner_horner_form_equals_the_published_polynomial() {
    for re in [1e5, 2e5, 5e5, 8e5, 1.037e6, 1.19e6] {
        assert!((conner_cd(re) - poly(re)).abs() < 1e-12, "{re}");
    }
    // Minimum of the fit inside the range: 0.11916 at Re ≈ 1.037e6 (a scan of the quartic).
    assert!((conner_cd(1.037_156e6) - 0.119_16).abs() < 1e-4);
}

#[test]
fn conner_re2_cd_is_monotonic_so_the_ascent_rate_is_unique() {
    let mut last = 0.0;
    let mut re: f64 = 1e3;
    while re < 1e7 {
        let f = conner_cd(re) * re * re;
        assert!(f > last, "not increasing at Re {re}");
        last = f;
        re *= 1.001;
    }
}

/// Morrison (2013) Fig. 8.13 reads C_d ≈ 0.4 on the Newton plateau (Re 1e3–2e5) and ≈ 0.1
/// after the crisis; values of eq 8.83 computed by hand: 24.67 at Re 1, 0.4838 at 1e3,
/// 0.4257 at 1e5, 0.0930 at 4e5, 0.1296 at 1e6.
#[test]
fn morrison_known_values() {
    for (re, cd) in [
        (1.0, 24.672_93),
        (1e3, 0.483_761),
        (1e5, 0.425_712),
        (4e5, 0.093_047),
        (1e6, 0.129_589),
    ] {
        assert!(
            (morrison_cd(re) - cd).abs() < 1e-5,
            "Re {re}: {}",
            morrison_cd(re)
        );
    }
    assert!(morrison_cd(0.0).is_finite());
}

#[test]
fn morrison_crisis_is_a_local_maximum() {
    let f = |re: f64| morrison_cd(re) * re * re;
    let s = MORRISON_CRISIS_RE;
    assert!(f(s) >= f(s - 200.0) && f(s) >= f(s + 200.0));
    assert!((f(s) - 1.924_24e10).abs() < 1e6);
}

#[test]
fn terminal_speed_balances_the_force() {
    let (rho, r, mu) = (1.225, 1.0, 1.789e-5);
    let area = std::f64::consts::PI * r * r;
    for model in [
        DragModel::Conner,
        DragModel::Morrison,
        DragModel::Constant(0.25),
    ] {
        for force in [0.01, 1.0, 10.0, 100.0, 1000.0] {
            for scale in [0.8, 1.0, 1.2] {
                let t = terminal_speed(model, scale, force, rho, r, area, mu);
                let re = reynolds_number(rho, r, t.speed_mps, mu);
                assert!((re - t.reynolds).abs() <= 1e-6 * re);
                let drag = 0.5 * rho * scale * model.cd(re) * area * t.speed_mps.powi(2);
                assert!(
                    (drag - force).abs() < 1e-8 * force,
                    "{model:?} F {force} s {scale}: drag {drag}"
                );
            }
        }
    }
}

#[test]
fn no_lift_no_speed_and_never_nan() {
    let t = terminal_speed(DragModel::Conner, 1.0, -3.0, 1.2, 1.0, 3.1, 1.8e-5);
    assert_eq!(t.speed_mps, 0.0);
    let t = terminal_speed(DragModel::Morrison, 1.0, 0.0, 1.2, 1.0, 3.1, 1.8e-5);
    assert_eq!(t.speed_mps, 0.0);
    let t = terminal_speed(DragModel::Conner, 1.0, f64::NAN, 1.2, 1.0, 3.1, 1.8e-5);
    assert_eq!(t.speed_mps, 0.0);
}

/// Morrison between the crisis maximum and minimum has three roots; the solver takes the
/// smallest (Re below 2.4e5).
#[test]
fn morrison_takes_the_subcritical_root_in_the_crisis() {
    let (rho, r, mu) = (1.225, 1.0, 1.789e-5);
    let area = std::f64::consts::PI * r * r;
    // Choose F so that s·C_d·Re² = 1.6e10 (between 1.36e10 and 1.92e10).
    let force = 1.6e10 * area * mu * mu / (8.0 * rho * r * r);
    let t = terminal_speed(DragModel::Morrison, 1.0, force, rho, r, area, mu);
    assert!(t.reynolds < MORRISON_CRISIS_RE, "{}", t.reynolds);
}

/// The log–log smoothstep fall by hand, for ASTRA's constants (0.425 → 0.225 over Re
/// 3.296e5 … 3.659e5): the levels at the ends; at the geometric midpoint √(ab) = 3.47276e5,
/// s = ½, so C_d = √(0.425·0.225) = 0.309 233; at t = ¼ (Re = a·(b/a)^¼ = 3.38323e5),
/// s = 3/16 − 2/64 = 0.15625, so C_d = 0.425·(0.225/0.425)^0.15625 = 0.384 797; the slope at the
/// midpoint is C_d·1.5·ln(0.225/0.425)/(Re·ln(b/a)) = −8.1305e-6 per unit Re.
#[test]
fn the_latex_fall_is_smooth_in_value_and_slope() {
    let l = ASTRA_LATEX;
    let (a, b) = (l.re_transition, l.re_transition + l.re_width);
    assert_eq!(l.cd(a), 0.425);
    assert_eq!(l.cd(b), 0.225);
    let mid = (a * b).sqrt();
    assert!((mid - 3.472_76e5).abs() < 1.0);
    assert!((l.cd(mid) - 0.309_233).abs() < 1e-6, "{}", l.cd(mid));
    let quarter = a * (b / a).powf(0.25);
    assert!(
        (l.cd(quarter) - 0.384_797).abs() < 1e-6,
        "{}",
        l.cd(quarter)
    );
    assert!(
        (l.dcd_dre(mid) - (-8.1305e-6)).abs() < 1e-9,
        "{}",
        l.dcd_dre(mid)
    );
    // Continuity of value and of slope at both ends (one-sided difference quotients agree),
    // and the analytic slope matches a central difference everywhere on the fall.
    for end in [a, b] {
        for eps in [1e-2, 1e-1, 1.0] {
            assert!(
                (l.cd(end - eps) - l.cd(end + eps)).abs() < 1e-9,
                "value at {end}"
            );
            let right = (l.cd(end + eps) - l.cd(end)) / eps;
            let left = (l.cd(end) - l.cd(end - eps)) / eps;
            assert!(
                (right - left).abs() < 1e-9 * (1.0 + eps),
                "slope at {end}: {right} vs {left}"
            );
        }
    }
    for k in 1..20 {
        let re = a + (b - a) * k as f64 / 20.0;
        let fd = (l.cd(re + 1.0) - l.cd(re - 1.0)) / 2.0;
        assert!((fd - l.dcd_dre(re)).abs() < 1e-11, "{re}: {fd}");
    }
    let mut last = l.cd_low;
    for k in 0..=100 {
        let c = l.cd(a + (b - a) * k as f64 / 100.0);
        assert!(c <= last && c >= l.cd_high);
        last = c;
    }
}

/// With the monotone width, Re²C_d increases through the fall (local exponent ≥ ½), so the
/// quasi-static speed is continuous in the lift; with ASTRA's 11 % width and EOSS-like levels
/// it falls, and the speed jumps (the case the width rule exists for).
#[test]
fn the_monotone_width_keeps_the_ascent_speed_continuous() {
    let (cl, ch, a) = (0.5071, 0.1765, 4.495e5);
    let w = LatexDragLaw::monotone_width(cl, ch, a);
    assert!((a + w - a * cl / ch).abs() < 1e-6);
    let smooth = LatexDragLaw {
        cd_low: cl,
        cd_high: ch,
        re_transition: a,
        re_width: w,
    };
    let narrow = LatexDragLaw {
        re_width: 0.11 * a,
        ..smooth
    };
    let f = |l: &LatexDragLaw, re: f64| l.cd(re) * re * re;
    let mut re = 0.9 * a;
    while re < 1.1 * (a + w) {
        let step = 1.001;
        // d ln(Re²C_d)/d ln Re ≥ ½ (with a little slack for the finite difference).
        let slope = (f(&smooth, re * step) / f(&smooth, re)).ln() / step.ln();
        assert!(slope > 0.49, "Re {re}: exponent {slope}");
        re *= step;
    }
    assert!(f(&narrow, 1.11 * a) < 0.5 * f(&narrow, a));
    // The speed at a lift just above and below the top of Re²C_d of the narrow law: a jump
    // of ≈ 65 % (from the low branch near a to the high level, Re ∝ √(c/C_d)) for the narrow
    // law, none for the smooth one.
    let (rho, r, mu) = (1.0, 1.0, 1.8e-5);
    let area = std::f64::consts::PI;
    let force_at = |c: f64| c * area * mu * mu / (8.0 * rho * r * r);
    // The top of the narrow law's Re²C_d (its slope is 0 at a, so the top is just inside).
    let c_top = (0..=10_000)
        .map(|k| f(&narrow, a * (1.0 + 0.11 * k as f64 / 10_000.0)))
        .fold(0.0, f64::max);
    let speed = |l: LatexDragLaw, c: f64| {
        terminal_speed(DragModel::Latex(l), 1.0, force_at(c), rho, r, area, mu).speed_mps
    };
    let jump = speed(narrow, c_top * 1.0001) / speed(narrow, c_top * 0.9999);
    assert!(jump > 1.5, "{jump}");
    let c_mid = f(&smooth, (a * (a + w)).sqrt());
    let ratio = speed(smooth, c_mid * 1.0001) / speed(smooth, c_mid * 0.9999);
    assert!(ratio < 1.001, "{ratio}");
}

#[test]
fn the_monotonic_latex_solve_finds_the_root_a_plain_bisection_finds() {
    // The shipped EOSS law is at least the monotone width: its fast path (Newton in the
    // bracket, closed form on the upper level) must give the root that 200 halvings of
    // [a, b·10] find, for targets across the low level, the fall and the upper level.
    let law = crate::physics::calibration::Calibration::EOSS.drag;
    assert!(law.re2cd_is_monotonic());
    assert!(!ASTRA_LATEX.re2cd_is_monotonic());
    let (a, b) = (law.re_transition, law.re_transition + law.re_width);
    for k in 0..200 {
        let re_true = 0.5 * a * (8.0 * b / a).powf(k as f64 / 199.0);
        let c = law.cd(re_true) * re_true * re_true;
        let (mut lo, mut hi) = (1.0, 10.0 * b);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if law.cd(m) * m * m < c {
                lo = m;
            } else {
                hi = m;
            }
        }
        let re = law.solve(c);
        assert!((re / lo - 1.0).abs() < 1e-12, "Re {re_true}: {re} vs {lo}");
    }
}

#[test]
fn the_latex_law_has_astras_levels_and_its_solver_the_force_balance() {
    // ASTRA's published means: 0.425 below Re 3.296e5, 0.225 above 3.659e5, halfway between.
    assert_eq!(ASTRA_LATEX.cd(1e5), 0.425);
    assert_eq!(ASTRA_LATEX.cd(5e5), 0.225);
    // (habrisk's fall is the log–log smoothstep: the geometric mean at the geometric middle.)
    let mid = (3.296e5f64 * 3.659e5).sqrt();
    assert!((ASTRA_LATEX.cd(mid) - (0.425f64 * 0.225).sqrt()).abs() < 1e-12);
    // Every solution satisfies s C_d(Re) Re² = 8 ρ F r² / (A μ²), on both levels.
    let (rho, r, mu) = (1.0, 1.5, 1.7e-5);
    let area = std::f64::consts::PI * r * r;
    for force in [1.0, 10.0, 40.0, 80.0, 200.0] {
        let t = terminal_speed(DragModel::Latex(ASTRA_LATEX), 1.0, force, rho, r, area, mu);
        let lhs = t.cd * t.reynolds * t.reynolds;
        let rhs = 8.0 * rho * force * r * r / (area * mu * mu);
        assert!((lhs / rhs - 1.0).abs() < 1e-9, "{force}: {lhs} vs {rhs}");
        // The drag equals the force: ½ ρ C_d A w² = F.
        let drag = 0.5 * rho * t.cd * area * t.speed_mps * t.speed_mps;
        assert!((drag / force - 1.0).abs() < 1e-9, "{force}");
    }
}

/// The prepared law (its logarithms computed once) gives the law's own C_d and slope, bit for
/// bit, on both levels, at the ends and across the fall, for the shipped EOSS fit and ASTRA's
/// published law: the ascent's speed is unchanged by the preparation.
#[test]
fn the_prepared_latex_law_is_the_law_bit_for_bit() {
    for law in [
        crate::physics::calibration::Calibration::EOSS.drag,
        ASTRA_LATEX,
    ] {
        let p = PreparedLatex::new(law);
        let (a, b) = (law.re_transition, law.re_transition + law.re_width);
        let mut res: Vec<f64> = (0..=2_000)
            .map(|k| 0.8 * a + (1.3 * b - 0.8 * a) * k as f64 / 2_000.0)
            .collect();
        res.extend([0.0, a, b, a * (1.0 + 1e-15), b * (1.0 - 1e-15), 1e9]);
        for re in res {
            assert_eq!(p.cd(re).to_bits(), law.cd(re).to_bits(), "{re}");
            assert_eq!(
                p.cd_and_slope(re).1.to_bits(),
                law.dcd_dre(re).to_bits(),
                "{re}"
            );
            let d = PreparedDrag::new(DragModel::Latex(law));
            assert_eq!(d.cd(re).to_bits(), DragModel::Latex(law).cd(re).to_bits());
        }
        // The midpoint guess is the law's C_d there.
        assert_eq!(p.cd_mid.to_bits(), law.cd(0.5 * (a + b)).to_bits());
        assert_eq!(p.monotonic, law.re2cd_is_monotonic());
    }
}
