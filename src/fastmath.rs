//! Elementary functions for the per-evaluation physics, inlined and table-driven instead of
//! library calls: sine and cosine of the integrator's and the Sun's angles, `exp` (and `powf`
//! through it) of the pressure, the transmissivities, the conductivity, the drag fall and the
//! exponential integrator's weights, and a floor that is a conversion.
//!
//! Why: a libm `cos` had been 12 % of the standard profile's time; in a full-physics member the
//! Sun's hour angle and latitude (`cos`, `sin_cos`) and its two `floor`s (a software routine on
//! the baseline x86-64 target, which has no rounding instruction) were 8 % of the instructions,
//! and ≈ 5 800 calls of libm's `exp` (51 instructions each with its wrapper) and 1 200 of `pow`
//! (125 each) another 15 % (callgrind, issue 17).
//!
//! Sine and cosine: the nearest anchor φₖ of a table 1/1024 rad apart over [−π/2, π/2] and the
//! angle-addition formulas cos(φₖ + δ) = cos φₖ cos δ − sin φₖ sin δ,
//! sin(φₖ + δ) = sin φₖ cos δ + cos φₖ sin δ with |δ| ≤ 1/2048 rad and the Taylor series
//! (Abramowitz & Stegun 4.3.65–66) of cos δ − 1 to δ⁴ and of sin δ to δ⁵ (truncation errors
//! ≤ δ⁶/6! ≈ 2e-23 and ≤ δ⁷/7! ≈ 1e-27, far below the rounding of the result). The tests bound
//! the difference from `f64::cos` / `f64::sin` by 2e-16 (latitudes) and 5e-16 (any angle).
//!
//! `exp`: P. T. P. Tang, "Table-driven implementation of the exponential function in IEEE
//! floating-point arithmetic", ACM TOMS 15(2), 144–157 (1989): x = (64m + j)·ln2/64 + r with
//! |r| ≤ ln2/128, eˣ = 2ᵐ · 2^(j/64) · eʳ, 2^(j/64) from a table and eʳ − 1 by its Taylor series
//! to r⁵ (truncation ≤ r⁶/6! < 3.4e-17), ln2/64 split in two so that r is exact to the last
//! place. Within 2.5e-16 relative of libm's `exp` (tested), i.e. about an ulp; the landings of
//! the kernel test do not move at their printed precision.

use std::f64::consts::FRAC_PI_2;
use std::sync::OnceLock;

/// Spacing of the anchors, rad.
const ANCHOR_STEP_RAD: f64 = 1.0 / 1024.0;

/// (φₖ, cos φₖ, sin φₖ) at φₖ = k/1024 − π/2, k = 0..=3217: anchors over [−π/2, π/2].
fn anchors() -> &'static [(f64, f64, f64)] {
    static ANCHORS: OnceLock<Vec<(f64, f64, f64)>> = OnceLock::new();
    ANCHORS.get_or_init(|| {
        let n = (std::f64::consts::PI / ANCHOR_STEP_RAD).ceil() as usize + 1;
        (0..n)
            .map(|k| {
                let phi = k as f64 * ANCHOR_STEP_RAD - FRAC_PI_2;
                (phi, phi.cos(), phi.sin())
            })
            .collect()
    })
}

/// The anchor nearest to `phi` (rad, within [−π/2, π/2] give or take half a step), or `None`.
#[inline(always)]
fn anchor(phi: f64) -> Option<&'static (f64, f64, f64)> {
    // Nearest anchor: for a non-negative argument, truncation of x + 0.5 rounds to nearest.
    let x = (phi + FRAC_PI_2) * (1.0 / ANCHOR_STEP_RAD) + 0.5;
    let anchors = anchors();
    if x >= 0.0 && x < anchors.len() as f64 {
        anchors.get(x as i32 as usize)
    } else {
        None
    }
}

/// cos of a latitude in degrees, |lat| ≤ 90 (the module doc's method; `f64::cos` outside).
#[inline]
pub fn cos_deg(lat_deg: f64) -> f64 {
    let phi = lat_deg.to_radians();
    let Some(&(phi_k, cos_k, sin_k)) = anchor(phi) else {
        return phi.cos();
    };
    let d = phi - phi_k;
    let d2 = d * d;
    let cos_m1 = d2 * (-0.5 + d2 * (1.0 / 24.0));
    let sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0));
    cos_k + (cos_k * cos_m1 - sin_k * sin_d)
}

/// (sin, cos) of an angle in degrees, any finite value: reduced exactly to r = x − 180° n,
/// |r| ≤ 90° (x and 180 n are both multiples of x's last place, and so is r, which needs fewer
/// bits than x: the subtraction is exact), then the module doc's method on r, with both signs
/// flipped for odd n. Non-finite angles and |x| ≥ 2⁵² go to `f64::sin_cos`.
#[inline]
pub fn sin_cos_deg(x_deg: f64) -> (f64, f64) {
    if x_deg.is_nan() || x_deg.abs() >= 4.5e15 {
        return x_deg.to_radians().sin_cos();
    }
    // n = x/180 rounded to the nearest integer (see [`ROUND_SHIFT`]).
    let shifted = x_deg * (1.0 / 180.0) + ROUND_SHIFT;
    let n = shifted.to_bits().wrapping_sub(ROUND_SHIFT.to_bits());
    let r = x_deg - 180.0 * (shifted - ROUND_SHIFT);
    let phi = r.to_radians();
    // The nearest anchor, rounded as n was (an index past the table, or a wrapped negative
    // one, finds none).
    let index = ((phi + FRAC_PI_2) * (1.0 / ANCHOR_STEP_RAD) + ROUND_SHIFT)
        .to_bits()
        .wrapping_sub(ROUND_SHIFT.to_bits());
    let Some(&(phi_k, cos_k, sin_k)) = anchors().get(index as usize) else {
        return x_deg.to_radians().sin_cos();
    };
    let d = phi - phi_k;
    let d2 = d * d;
    let cos_m1 = d2 * (-0.5 + d2 * (1.0 / 24.0));
    let sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0));
    let c = cos_k + (cos_k * cos_m1 - sin_k * sin_d);
    let s = sin_k + (sin_k * cos_m1 + cos_k * sin_d);
    if n & 1 == 0 { (s, c) } else { (-s, -c) }
}

/// ⌊x⌋ for |x| < 2⁵² (the same value as `f64::floor`, ±0 aside) by a conversion to an integer;
/// `f64::floor` beyond, and for NaN.
#[inline]
pub fn floor(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 4.5e15 {
        return x.floor();
    }
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// 1.5·2⁵²: adding it to |q| < 2⁵¹ rounds q to the nearest integer (ties to even) and leaves
/// that integer in the low bits of the sum (the rounding of Tang's reduction without a
/// float-to-integer conversion, whose saturation checks cost more than the rest).
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;
/// 64/ln 2.
const EXP_INV_STEP: f64 = 92.332_482_616_893_66;
/// ln2/64 rounded to 32 significant bits (k·`EXP_STEP_HI` is exact for |k| < 2²¹) and the rest.
const EXP_STEP_HI: f64 = 0.010_830_424_696_905_538;
const EXP_STEP_LO: f64 = -6.563_929_801_064_195e-13;

/// 2^(j/64), j = 0..64, correctly rounded (computed with 50-digit decimal arithmetic; the test
/// `exp_table_is_exp2` checks them against `f64::exp2`).
#[rustfmt::skip]
#[allow(clippy::approx_constant)] // entry 32 is √2, as it should be
const EXP_TABLE: [f64; 64] = [
    1.0,
    1.0108892860517005,
    1.0218971486541166,
    1.0330248790212284,
    1.0442737824274138,
    1.0556451783605572,
    1.0671404006768237,
    1.0787607977571199,
    1.0905077326652577,
    1.102382583307841,
    1.1143867425958924,
    1.1265216186082418,
    1.1387886347566916,
    1.1511892299529827,
    1.1637248587775775,
    1.1763969916502812,
    1.189207115002721,
    1.202156731452703,
    1.215247359980469,
    1.22848053610687,
    1.241857812073484,
    1.255380757024691,
    1.2690509571917332,
    1.2828700160787783,
    1.2968395546510096,
    1.3109612115247644,
    1.3252366431597413,
    1.339667524053303,
    1.3542555469368927,
    1.3690024229745905,
    1.383909881963832,
    1.3989796725383112,
    1.4142135623730951,
    1.42961333839197,
    1.4451808069770467,
    1.460917794180647,
    1.4768261459394993,
    1.4929077282912648,
    1.5091644275934228,
    1.5255981507445384,
    1.5422108254079407,
    1.559004400237837,
    1.5759808451078865,
    1.593142151342267,
    1.6104903319492543,
    1.6280274218573478,
    1.645755478153965,
    1.6636765803267364,
    1.681792830507429,
    1.7001063537185235,
    1.718619298122478,
    1.7373338352737062,
    1.7562521603732995,
    1.7753764925265212,
    1.7947090750031072,
    1.8142521755003989,
    1.8340080864093424,
    1.8539791250833855,
    1.8741676341103,
    1.8945759815869656,
    1.9152065613971474,
    1.9360617934922943,
    1.9571441241754002,
    1.978456026387951,
];

/// eˣ (the module doc's method); |x| ≥ 708 and NaN go to `f64::exp`.
#[inline]
pub fn exp(x: f64) -> f64 {
    if x.is_nan() || x.abs() >= 708.0 {
        return x.exp();
    }
    // k = x·64/ln2 rounded to the nearest integer, as a float and as an integer.
    let shifted = x * EXP_INV_STEP + ROUND_SHIFT;
    let kf = shifted - ROUND_SHIFT;
    let k = shifted.to_bits().wrapping_sub(ROUND_SHIFT.to_bits()) as i64;
    let r = (x - kf * EXP_STEP_HI) - kf * EXP_STEP_LO;
    let p = r + r * r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0))));
    // 2^(j/64) · 2ᵐ with k = 64m + j: m added to the table entry's exponent (m ∈ [−1022, 1021]
    // for |x| < 708, and the entries are in [1, 2), so the sum stays a normal number).
    let t = EXP_TABLE[(k & 63) as usize];
    let s = f64::from_bits(t.to_bits().wrapping_add(((k >> 6) << 52) as u64));
    s + s * p
}

/// xʸ = e^(y ln x) for x > 0 with [`exp`] (relative error ≤ |y ln x|·2⁻⁵² from the rounding of
/// the logarithm and of the product, plus `exp`'s: ≈ 1e-15 for the viscosity and descent laws,
/// whose |y ln x| < 4; tested); other x go to `f64::powf`.
#[inline]
pub fn powf(x: f64, y: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        exp(y * x.ln())
    } else {
        x.powf(y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Within 2.5e-16 relative of libm over the range the physics uses and beyond (a dense
    /// sweep of [−60, 60], the integrator's and the cube's arguments, and both table ends).
    #[test]
    fn exp_matches_the_library() {
        let mut xs: Vec<f64> = (0..=1_200_000)
            .map(|i| -60.0 + 1e-4 * f64::from(i))
            .collect();
        xs.extend((0..=10_000).map(|i| -700.0 + 0.14 * f64::from(i)));
        for k in -200..=200 {
            let a = f64::from(k) * std::f64::consts::LN_2 / 64.0;
            xs.extend([
                a,
                a + 1e-12,
                a - 1e-12,
                a + 0.5 * EXP_STEP_HI,
                a - 0.5 * EXP_STEP_HI,
            ]);
        }
        xs.extend([
            0.0,
            -0.0,
            1e-300,
            -1e-300,
            707.9,
            -707.9,
            11.5,
            -0.65 * 1.01,
        ]);
        let mut worst = 0.0f64;
        for x in xs {
            let (a, b) = (exp(x), x.exp());
            worst = worst.max(((a - b) / b).abs());
        }
        assert!(worst < 2.5e-16, "{worst:e}");
        assert_eq!(exp(0.0), 1.0);
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(-1000.0), 0.0);
        assert_eq!(exp(1000.0), f64::INFINITY);
    }

    #[test]
    fn exp_table_is_exp2() {
        for (j, t) in EXP_TABLE.iter().enumerate() {
            let e = (j as f64 / 64.0).exp2();
            assert!((t - e).abs() <= f64::EPSILON * e, "{j}: {t} vs {e}");
        }
    }

    /// The documented bound: |y ln x|·2⁻⁵³ from the logarithm plus `exp`'s 2.5e-16 (and a
    /// rounding), across the viscosity's and the descent's exponents and beyond.
    #[test]
    fn powf_matches_the_library() {
        for i in 0..20_000 {
            let x = 0.01 + 0.01 * f64::from(i);
            for y in [0.66, 0.67, 0.5, 0.6, 0.55, 0.7, -1.3, 2.0] {
                let (a, b) = (powf(x, y), x.powf(y));
                let bound = (y * x.ln()).abs() * f64::EPSILON + 5e-16;
                assert!(((a - b) / b).abs() <= bound, "{x}^{y}: {a} vs {b}");
            }
        }
        assert!(powf(0.0, 0.5) == 0.0 && powf(-1.0, 0.5).is_nan());
    }

    #[test]
    fn cos_deg_matches_the_library_cosine() {
        let mut worst = 0.0f64;
        // Every 1e-4° over the whole range, plus the anchors' neighbourhoods and the poles.
        let mut lats: Vec<f64> = (0..=1_800_000).map(|i| -90.0 + 1e-4 * i as f64).collect();
        for k in 0..anchors().len() {
            let a = (k as f64 * ANCHOR_STEP_RAD - FRAC_PI_2).to_degrees();
            lats.extend([
                a - 1e-9,
                a,
                a + 1e-9,
                a + 0.5 * ANCHOR_STEP_RAD.to_degrees(),
            ]);
        }
        lats.extend([-90.0, 90.0, 0.0, 89.999_999, -89.999_999]);
        for lat in lats.into_iter().filter(|l| l.abs() <= 90.0) {
            let exact = lat.to_radians().cos();
            worst = worst.max((cos_deg(lat) - exact).abs());
        }
        assert!(worst < 2e-16, "{worst:e}");
        // Sign and value at known angles.
        assert!((cos_deg(60.0) - 0.5).abs() < 3e-16);
        assert!(cos_deg(90.0).abs() < 1e-16);
    }

    /// Every 1e-4° over [−720°, 720°] (the Sun's hour angles and latitudes), around every
    /// multiple of 90° and at large angles: within 5e-16 of the library's sine and cosine
    /// (which are within an ulp of the true values; the reference reduced exactly first).
    #[test]
    fn sin_cos_deg_matches_the_library() {
        let mut xs: Vec<f64> = (0..=14_400_000).map(|i| -720.0 + 1e-4 * i as f64).collect();
        for k in -8..=8 {
            let m = 90.0 * f64::from(k);
            xs.extend([m - 1e-9, m, m + 1e-9, m - 1e-13, m + 1e-13]);
        }
        let (mut worst_s, mut worst_c) = (0.0f64, 0.0f64);
        for x in xs {
            let (s, c) = sin_cos_deg(x);
            // The reference reduced to ±180° first (exactly, in degrees): the library's sine of
            // x·π/180 for |x| up to 720° carries that product's rounding (1e-15 near 720°).
            let (es, ec) = (x - 360.0 * (x / 360.0).round()).to_radians().sin_cos();
            worst_s = worst_s.max((s - es).abs());
            worst_c = worst_c.max((c - ec).abs());
        }
        assert!(
            worst_s < 5e-16 && worst_c < 5e-16,
            "{worst_s:e} {worst_c:e}"
        );
        // Large angles: the reduction in degrees is exact, so x and x − 360°k agree exactly
        // (the library's own reduction of x·π/180 would carry the rounding of that product).
        for (x, k) in [
            (12_345.678, 34.0),
            (-98_765.432_1, -274.0),
            (1e7 + 0.25, 27_777.0),
        ] {
            assert_eq!(sin_cos_deg(x), sin_cos_deg(x - 360.0 * k), "{x}");
            let (s, c) = sin_cos_deg(x);
            let (es, ec) = (x - 360.0 * k).to_radians().sin_cos();
            assert!((s - es).abs() < 5e-16 && (c - ec).abs() < 5e-16, "{x}");
        }
        assert!((sin_cos_deg(30.0).0 - 0.5).abs() < 2e-16);
        assert!((sin_cos_deg(-120.0).1 + 0.5).abs() < 2e-16);
        assert!(sin_cos_deg(f64::NAN).0.is_nan());
    }

    #[test]
    fn floor_is_the_library_floor() {
        for x in [
            0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999_999_999,
            -2.000_000_001,
            1.777e9 / 60.0,
            -1.777e9 / 86_400.0,
            4.4e15,
            -4.4e15,
            1e300,
            -1e300,
        ] {
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        for k in 0..100_000 {
            let x = 29_616_666.0 + f64::from(k) * 1e-3 - 50.0;
            assert_eq!(floor(x), x.floor(), "{x}");
        }
        assert!(floor(f64::NAN).is_nan());
        assert_eq!(floor(f64::INFINITY), f64::INFINITY);
    }
}
