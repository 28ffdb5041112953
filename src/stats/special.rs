//! Special functions the binomial bounds need, implemented here so that no statistics crate is
//! pulled in: the log-gamma function (Lanczos), the regularized incomplete beta function
//! (continued fraction, modified Lentz) and the standard normal quantile (Wichura AS 241).
//!
//! References:
//! - [NR3] W. H. Press, S. A. Teukolsky, W. T. Vetterling, B. P. Flannery, *Numerical Recipes*, 3rd
//!   ed., Cambridge University Press 2007: §6.1 `gammln` (Lanczos approximation, g = 607/128,
//!   14 terms), §6.4 `betai`/`betacf` (eq. 6.4.5 continued fraction), §5.2 (modified Lentz).
//! - [AS241] M. J. Wichura, "Algorithm AS 241: The Percentage Points of the Normal Distribution",
//!   *Applied Statistics* 37(3), 477–484, 1988 (`PPND16`, about 16 correct digits).

// The coefficients are written exactly as published (NR3, AS 241), digits beyond f64 included, so
// that they can be checked against the sources line by line.
#![allow(clippy::excessive_precision)]

use crate::{Error, Result};

/// Lanczos coefficients of [NR3] §6.1 `gammln` (g = 607/128, n = 14).
const LANCZOS_COF: [f64; 14] = [
    57.156_235_665_862_923_5,
    -59.597_960_355_475_491_2,
    14.136_097_974_741_747_1,
    -0.491_913_816_097_620_199,
    0.339_946_499_848_118_887e-4,
    0.465_236_289_270_485_756e-4,
    -0.983_744_753_048_795_646e-4,
    0.158_088_703_224_912_494e-3,
    -0.210_264_441_724_104_883e-3,
    0.217_439_618_115_212_643e-3,
    -0.164_318_106_536_763_890e-3,
    0.844_182_239_838_527_433e-4,
    -0.261_908_384_015_814_087e-4,
    0.368_991_826_595_316_234e-5,
];

/// ln Γ(x) for x > 0 ([NR3] §6.1, `gammln`; absolute error below about 1e-15 for moderate x,
/// relative error about 1e-16 of ln Γ for large x). Returns an internal error for x ≤ 0 or a
/// non-finite x: the binomial code only asks for positive arguments.
pub fn ln_gamma(x: f64) -> Result<f64> {
    if !(x > 0.0 && x.is_finite()) {
        return Err(Error::Internal(format!(
            "ln_gamma({x}): argument must be positive"
        )));
    }
    // [NR3] eq. 6.1.5: Γ(x) = (x + G)^(x + ½) e^−(x + G) √(2π) S(x)/x.
    let tmp = x + LANCZOS_G_HALF;
    let tmp = (x + 0.5) * tmp.ln() - tmp;
    Ok(tmp + (SQRT_2PI * lanczos_sum(x) / x).ln())
}

/// G = γ + ½ of [NR3] `gammln`, with γ = 607/128.
const LANCZOS_G_HALF: f64 = 5.242_187_5;
/// √(2π).
const SQRT_2PI: f64 = 2.506_628_274_631_000_5;

/// The Lanczos series S(x) = c₀ + Σⱼ cⱼ/(x + j) of [NR3] `gammln`.
fn lanczos_sum(x: f64) -> f64 {
    let mut y = x;
    let mut ser = 0.999_999_999_999_997_092;
    for c in LANCZOS_COF {
        y += 1.0;
        ser += c / y;
    }
    ser
}

/// ln of the front factor x^a y^b / B(a, b) of the incomplete beta (y = 1 − x).
///
/// Computing it as ln Γ(a+b) − ln Γ(a) − ln Γ(b) + a ln x + b ln y would lose about
/// ε·ln Γ(a+b) to cancellation (1e-11 at a+b = 10⁴). Instead the three Lanczos approximations
/// Γ(z) = (z+G)^(z+½) e^−(z+G) √(2π) S(z)/z are combined before taking logarithms, as Boost.Math
/// does (J. Maddock et al., Boost.Math "Incomplete Beta Functions", implementation notes,
/// `ibeta_power_terms`): with ah = a+G, bh = b+G, ch = a+b+G,
///   x^a y^b / B(a,b) = (x·ch/ah)^a (y·ch/bh)^b √(ch/(ah·bh)) e^G S(a+b)·a·b / ((a+b) S(a) S(b) √(2π)),
/// and each power is taken as a·ln(1 + u) with u = (x·ch − ah)/ah from
/// x·ch − ah = (x(a+b) − a) − y·G, where x(a+b) − a = b − y(a+b) is formed with a fused
/// multiply-add from whichever of x, y is the smaller (exactly given) one.
fn ln_power_terms(a: f64, b: f64, x: f64, y: f64) -> Result<f64> {
    let c = a + b;
    let (ah, bh, ch) = (a + LANCZOS_G_HALF, b + LANCZOS_G_HALF, c + LANCZOS_G_HALF);
    // d = x·c − a (= b − y·c).
    let d = if x <= y {
        x.mul_add(c, -a)
    } else {
        (-y).mul_add(c, b)
    };
    let ln_x = if x < 0.5 { x.ln() } else { (-y).ln_1p() };
    let ln_y = if y < 0.5 { y.ln() } else { (-x).ln_1p() };
    // a·ln(x·ch/ah): ln(1 + u) when u is small, the direct sum of logs otherwise.
    let power = |n: f64, u: f64, ln_base: f64, ratio_ln: f64| -> f64 {
        if u.abs() <= 0.5 {
            n * u.ln_1p()
        } else {
            n * (ln_base + ratio_ln)
        }
    };
    let u_a = (d - y * LANCZOS_G_HALF) / ah;
    let u_b = (-d - x * LANCZOS_G_HALF) / bh;
    let term_a = power(a, u_a, ln_x, (b / ah).ln_1p());
    let term_b = power(b, u_b, ln_y, (a / bh).ln_1p());
    let rest = 0.5 * (ch / (ah * bh)).ln()
        + LANCZOS_G_HALF
        + (lanczos_sum(c) * a * b / (c * lanczos_sum(a) * lanczos_sum(b) * SQRT_2PI)).ln();
    let v = term_a + term_b + rest;
    if v.is_nan() {
        return Err(Error::Internal(format!(
            "incomplete beta front factor is undefined for a = {a}, b = {b}, x = {x}"
        )));
    }
    Ok(v)
}

/// The regularized incomplete beta function I_x(a, b) and its complement 1 − I_x(a, b), as a pair
/// `(value, complement)`. The caller gives both `x` and `y = 1 − x` so that a tiny `y` (e.g. a
/// binomial p of 1e-7 with x = 1 − p) is not lost to rounding.
///
/// [NR3] §6.4 `betai`: I_x(a,b) = x^a (1−x)^b / (a B(a,b)) · CF(a,b,x) for x < (a+1)/(a+b+2)
/// (eq. 6.4.5, where the continued fraction converges fast), otherwise by the symmetry
/// I_x(a,b) = 1 − I_{1−x}(b,a) (eq. 6.4.4). The member of the pair computed directly carries full
/// relative accuracy, so a small tail probability is never the difference of two numbers near 1.
pub fn incomplete_beta_pair(a: f64, b: f64, x: f64, y: f64) -> Result<(f64, f64)> {
    if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite()) {
        return Err(Error::Internal(format!(
            "incomplete beta with a = {a}, b = {b}: both must be positive"
        )));
    }
    if !(0.0..=1.0).contains(&x) || !(0.0..=1.0).contains(&y) || ((x + y) - 1.0).abs() > 1e-12 {
        return Err(Error::Internal(format!(
            "incomplete beta at x = {x}, y = {y}: need 0 ≤ x ≤ 1 and y = 1 − x"
        )));
    }
    if x == 0.0 {
        return Ok((0.0, 1.0));
    }
    if y == 0.0 {
        return Ok((1.0, 0.0));
    }
    let ln_front = ln_power_terms(a, b, x, y)?;
    if x < (a + 1.0) / (a + b + 2.0) {
        let v = ln_front.exp() * beta_continued_fraction(a, b, x, y)? / a;
        Ok((v, 1.0 - v))
    } else {
        let w = ln_front.exp() * beta_continued_fraction(b, a, y, x)? / b;
        Ok((1.0 - w, w))
    }
}

/// The continued fraction of [NR3] eq. 6.4.5 evaluated by the modified Lentz method ([NR3] §5.2,
/// `betacf`). It needs O(√max(a, b)) terms; the iteration limit grows with that. `y` = 1 − x
/// serves the first term, 1 − (a+b)x/(a+1) = ((1 − b) + (a+b)y)/(a+1), which would otherwise
/// cancel catastrophically when x is near 1 (the binomial tail at a small p).
fn beta_continued_fraction(a: f64, b: f64, x: f64, y: f64) -> Result<f64> {
    const FPMIN: f64 = f64::MIN_POSITIVE / f64::EPSILON;
    let max_iterations = 1000 + (20.0 * a.max(b).sqrt()) as u64;
    let qab = a + b;
    let qap = a + 1.0;
    let qam = a - 1.0;
    let mut c = 1.0;
    let mut d = if x <= y {
        1.0 - qab * x / qap
    } else {
        ((1.0 - b) + qab * y) / qap
    };
    if d.abs() < FPMIN {
        d = FPMIN;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..=max_iterations {
        let m = m as f64;
        let m2 = 2.0 * m;
        // Even step d_{2m} = m (b − m) x / ((a + 2m − 1)(a + 2m)).
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = 1.0 + aa / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        h *= d * c;
        // Odd step d_{2m+1} = −(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)).
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = 1.0 + aa / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() <= f64::EPSILON {
            return Ok(h);
        }
    }
    Err(Error::Internal(format!(
        "incomplete beta continued fraction did not converge for a = {a}, b = {b}, x = {x}"
    )))
}

/// The standard normal quantile Φ⁻¹(p) for 0 < p < 1 ([AS241] `PPND16`: rational approximations
/// in three regions, relative accuracy about 1e-16).
pub fn normal_quantile(p: f64) -> Result<f64> {
    if !(p > 0.0 && p < 1.0) {
        return Err(Error::Internal(format!(
            "normal quantile of {p}: the probability must lie strictly between 0 and 1"
        )));
    }
    // [AS241] coefficients for |p − 0.5| ≤ 0.425.
    const A: [f64; 8] = [
        3.387_132_872_796_366_608,
        1.331_416_678_917_843_774_5e2,
        1.971_590_950_306_551_442_7e3,
        1.373_169_376_550_946_112_5e4,
        4.592_195_393_154_987_145_7e4,
        6.726_577_092_700_870_085_3e4,
        3.343_057_558_358_812_810_5e4,
        2.509_080_928_730_122_672_7e3,
    ];
    const B: [f64; 8] = [
        1.0,
        4.231_333_070_160_091_125_2e1,
        6.871_870_074_920_579_083e2,
        5.394_196_021_424_751_107_7e3,
        2.121_379_430_158_659_586_7e4,
        3.930_789_580_009_271_061e4,
        2.872_908_573_572_194_267_4e4,
        5.226_495_278_852_854_561e3,
    ];
    // Intermediate tail, r = √(−ln min(p, 1−p)) ≤ 5.
    const C: [f64; 8] = [
        1.423_437_110_749_683_577_34,
        4.630_337_846_156_545_295_9,
        5.769_497_221_460_691_405_5,
        3.647_848_324_763_204_605_04,
        1.270_458_252_452_368_382_58,
        2.417_807_251_774_506_117_7e-1,
        2.272_384_498_926_918_458_33e-2,
        7.745_450_142_783_414_076_4e-4,
    ];
    const D: [f64; 8] = [
        1.0,
        2.053_191_626_637_758_821_87,
        1.676_384_830_183_803_849_4,
        6.897_673_349_851_000_045_5e-1,
        1.481_039_764_274_800_745_9e-1,
        1.519_866_656_361_645_719_66e-2,
        5.475_938_084_995_344_946e-4,
        1.050_750_071_644_416_843_24e-9,
    ];
    // Far tail, r > 5.
    const E: [f64; 8] = [
        6.657_904_643_501_103_777_2,
        5.463_784_911_164_114_369_9,
        1.784_826_539_917_291_335_8,
        2.965_605_718_285_048_912_3e-1,
        2.653_218_952_657_612_309_3e-2,
        1.242_660_947_388_078_438_6e-3,
        2.711_555_568_743_487_578_15e-5,
        2.010_334_399_292_288_132_65e-7,
    ];
    const F: [f64; 8] = [
        1.0,
        5.998_322_065_558_879_376_9e-1,
        1.369_298_809_227_358_053_1e-1,
        1.487_536_129_085_061_485_25e-2,
        7.868_691_311_456_132_591e-4,
        1.846_318_317_510_054_681_8e-5,
        1.421_511_758_316_445_888_7e-7,
        2.044_263_103_389_939_785_64e-15,
    ];
    fn ratio(num: &[f64; 8], den: &[f64; 8], r: f64) -> f64 {
        let n = num.iter().rev().fold(0.0, |acc, &c| acc * r + c);
        let d = den.iter().rev().fold(0.0, |acc, &c| acc * r + c);
        n / d
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180_625 - q * q;
        return Ok(q * ratio(&A, &B, r));
    }
    let tail = if q < 0.0 { p } else { 1.0 - p };
    let r = (-tail.ln()).sqrt();
    let z = if r <= 5.0 {
        ratio(&C, &D, r - 1.6)
    } else {
        ratio(&E, &F, r - 5.0)
    };
    Ok(if q < 0.0 { -z } else { z })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_gamma_matches_factorials_and_sqrt_pi() {
        // Γ(1/2) = √π.
        let half = ln_gamma(0.5).unwrap();
        assert!((half - std::f64::consts::PI.sqrt().ln()).abs() < 1e-15);
        // Γ(n) = (n − 1)!.
        let mut ln_fact = 0.0_f64;
        for n in 1..=30_u32 {
            let got = ln_gamma(f64::from(n)).unwrap();
            assert!((got - ln_fact).abs() < 1e-13 * ln_fact.max(1.0), "n = {n}");
            ln_fact += f64::from(n).ln();
        }
        // ln Γ(100) = ln 99! = 359.13420536957540 (Abramowitz & Stegun Table 6.4 / mpmath).
        assert!((ln_gamma(100.0).unwrap() - 359.134_205_369_575_4).abs() < 1e-11);
        assert!(ln_gamma(0.0).is_err());
        assert!(ln_gamma(-1.0).is_err());
    }

    #[test]
    fn incomplete_beta_closed_forms() {
        for &x in &[1e-9, 0.01, 0.2, 0.5, 0.77, 0.999] {
            let y = 1.0 - x;
            // I_x(a, 1) = x^a.
            let (v, _) = incomplete_beta_pair(3.5, 1.0, x, y).unwrap();
            assert!(
                (v - x.powf(3.5)).abs() <= 1e-14 * x.powf(3.5).max(1e-300),
                "x = {x}"
            );
            // I_x(1, b) = 1 − (1 − x)^b: the complement is (1−x)^b.
            let (_, c) = incomplete_beta_pair(1.0, 7.0, x, y).unwrap();
            assert!((c - y.powi(7)).abs() <= 1e-13 * y.powi(7), "x = {x}");
        }
        // I_½(a, a) = ½.
        for a in [0.5, 1.0, 10.0, 1000.0, 1e6] {
            let (v, c) = incomplete_beta_pair(a, a, 0.5, 0.5).unwrap();
            assert!(
                (v - 0.5).abs() < 1e-9 && (c - 0.5).abs() < 1e-9,
                "a = {a}: {v}"
            );
        }
    }

    #[test]
    fn incomplete_beta_equals_binomial_sum() {
        // P(X ≥ k | n, p) = I_p(k, n − k + 1) ([NR3] eq. 6.4.12), against the direct sum.
        let n = 40_u32;
        for &p in &[0.01, 0.1, 0.37, 0.5, 0.9] {
            let pmf = |j: u32| -> f64 {
                let ln_c = ln_gamma(f64::from(n) + 1.0).unwrap()
                    - ln_gamma(f64::from(j) + 1.0).unwrap()
                    - ln_gamma(f64::from(n - j) + 1.0).unwrap();
                (ln_c + f64::from(j) * f64::ln(p) + f64::from(n - j) * f64::ln(1.0 - p)).exp()
            };
            for k in 1..=n {
                let direct: f64 = (k..=n).map(pmf).sum();
                let (v, _) =
                    incomplete_beta_pair(f64::from(k), f64::from(n - k + 1), p, 1.0 - p).unwrap();
                assert!((v - direct).abs() <= 1e-12 * direct + 1e-300, "p {p} k {k}");
            }
        }
    }

    #[test]
    fn incomplete_beta_converges_for_large_arguments() {
        // A binomial with n = 10^8 at its mean: the continued fraction must still converge.
        let (v, c) = incomplete_beta_pair(1e6, 1e8 - 1e6, 0.01, 0.99).unwrap();
        assert!(v > 0.4 && v < 0.6 && (v + c - 1.0).abs() < 1e-12, "{v}");
        assert!(incomplete_beta_pair(0.0, 1.0, 0.5, 0.5).is_err());
        assert!(incomplete_beta_pair(1.0, 1.0, 0.5, 0.6).is_err());
    }

    #[test]
    fn normal_quantile_known_values() {
        // Φ⁻¹ values to 16 digits (Abramowitz & Stegun Table 26.5; mpmath √2·erfinv(2p − 1)).
        let cases = [
            (0.5, 0.0),
            (0.975, 1.959_963_984_540_054),
            (0.95, 1.644_853_626_951_472_2),
            (0.995, 2.575_829_303_548_900_8),
            (0.999, 3.090_232_306_167_813_5),
            (0.8413447460685429, 1.0),
            (1e-10, -6.361_340_902_404_056),
        ];
        for (p, z) in cases {
            let got = normal_quantile(p).unwrap();
            assert!(
                (got - z).abs() <= 1e-14 * z.abs().max(1.0),
                "p {p}: {got} vs {z}"
            );
            if p >= 1e-3 {
                // 1 − p is exact enough only away from the far tail.
                let mirror = normal_quantile(1.0 - p).unwrap();
                assert!(
                    (mirror + z).abs() <= 1e-12 * z.abs().max(1.0),
                    "mirror p {p}"
                );
            }
        }
        assert!(normal_quantile(0.0).is_err());
        assert!(normal_quantile(1.0).is_err());
        assert!(normal_quantile(f64::NAN).is_err());
    }
}
