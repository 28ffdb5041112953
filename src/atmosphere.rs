//! The US Standard Atmosphere 1976 (NOAA/NASA/USAF, NOAA-S/T 76-1562), Sutherland's viscosity law
//! and the physical constants the rest of the crate shares. SI units throughout: metres, kelvin,
//! pascal, kg/m³.
//!
//! The 1976 standard defines seven layers in geopotential height up to 84 852 m′ (86 km
//! geometric), each with a constant lapse rate (Table 4 of the standard). Above that habrisk keeps
//! the last temperature (isothermal), which is far above any latex balloon's burst; below sea level
//! the first layer is extended.

/// Standard gravity g₀, m/s² (USSA 1976, and the CUSF burst calculator).
pub const G0: f64 = 9.80665;
/// Universal gas constant R*, J/(kmol·K), as the 1976 standard states it.
pub const R_STAR: f64 = 8314.32;
/// Mean molar mass of sea-level air M₀, kg/kmol (USSA 1976).
pub const M0_AIR: f64 = 28.9644;
/// Specific gas constant of dry air R = R*/M₀ ≈ 287.053 J/(kg·K).
pub const R_AIR: f64 = R_STAR / M0_AIR;
/// Effective Earth radius r₀ for geopotential height, m (USSA 1976).
pub const R0_GEOPOTENTIAL: f64 = 6_356_766.0;
/// Mean Earth radius used for the horizontal equations of motion, m (IUGG mean radius R₁, as in
/// DESIGN.md and Tawhiri).
pub const R_EARTH: f64 = 6_371_009.0;
/// Sea-level standard pressure, Pa.
pub const P0: f64 = 101_325.0;
/// Sea-level standard temperature, K.
pub const T0: f64 = 288.15;
/// Sea-level standard density ρ₀ = P₀/(R T₀) ≈ 1.2250 kg/m³.
pub const RHO0: f64 = P0 / (R_AIR * T0);
/// Stefan–Boltzmann constant, W/(m²·K⁴) (CODATA 2018).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// Layer base geopotential heights (m′) and lapse rates (K/m′), USSA 1976 Table 4.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
/// Top of the 1976 standard's lower atmosphere, m′.
const H_TOP: f64 = 84_852.0;

/// Temperature, pressure and density of the standard atmosphere at one height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandardAir {
    pub temperature_k: f64,
    pub pressure_pa: f64,
    pub density_kg_m3: f64,
}

/// Geopotential height H (m′) of a geometric height z (m): H = r₀ z / (r₀ + z) (USSA 1976 eq 18).
pub fn geopotential_from_geometric(z_m: f64) -> f64 {
    R0_GEOPOTENTIAL * z_m / (R0_GEOPOTENTIAL + z_m)
}

/// Geometric height z (m) of a geopotential height H (m′): z = r₀ H / (r₀ − H). GFS `HGT` is
/// geopotential height in gpm, which habrisk converts with this before any comparison with the
/// balloon's geometric altitude.
pub fn geometric_from_geopotential(h_m: f64) -> f64 {
    R0_GEOPOTENTIAL * h_m / (R0_GEOPOTENTIAL - h_m)
}

/// Base temperature and pressure of every layer, computed once from the lapse rates.
fn layer_bases() -> &'static [(f64, f64, f64, f64); 7] {
    use std::sync::OnceLock;
    static BASES: OnceLock<[(f64, f64, f64, f64); 7]> = OnceLock::new();
    BASES.get_or_init(|| {
        let mut out = [(0.0, 0.0, 0.0, 0.0); 7];
        let (mut t, mut p) = (T0, P0);
        for (i, &(h_base, lapse)) in LAYERS.iter().enumerate() {
            out[i] = (h_base, lapse, t, p);
            let h_next = LAYERS.get(i + 1).map_or(H_TOP, |l| l.0);
            p = layer_pressure(p, t, lapse, h_next - h_base);
            t += lapse * (h_next - h_base);
        }
        out
    })
}

/// Hydrostatic pressure at height dh above a layer base (USSA 1976 eqs 33a/33b).
fn layer_pressure(p_base: f64, t_base: f64, lapse: f64, dh: f64) -> f64 {
    let gmr = G0 / R_AIR;
    if lapse == 0.0 {
        p_base * (-gmr * dh / t_base).exp()
    } else {
        p_base * (t_base / (t_base + lapse * dh)).powf(gmr / lapse)
    }
}

/// The standard atmosphere at geopotential height `h_m` (m′).
pub fn standard_at_geopotential(h_m: f64) -> StandardAir {
    let bases = layer_bases();
    let (h_base, lapse, t_base, p_base) = if h_m >= H_TOP {
        // Isothermal above 84 852 m′ from the top of the last layer.
        let (hb, l, tb, pb) = bases[6];
        let dh = H_TOP - hb;
        (H_TOP, 0.0, tb + l * dh, layer_pressure(pb, tb, l, dh))
    } else {
        *bases.iter().rev().find(|b| h_m >= b.0).unwrap_or(&bases[0])
    };
    let dh = h_m - h_base;
    let temperature_k = t_base + lapse * dh;
    let pressure_pa = layer_pressure(p_base, t_base, lapse, dh);
    StandardAir {
        temperature_k,
        pressure_pa,
        density_kg_m3: pressure_pa / (R_AIR * temperature_k),
    }
}

/// The standard atmosphere at geometric height `z_m` (m above mean sea level).
pub fn standard_at(z_m: f64) -> StandardAir {
    standard_at_geopotential(geopotential_from_geometric(z_m))
}

/// ISA pressure altitude (geopotential m′) of a pressure: the inverse of
/// [`standard_at_geopotential`]'s pressure. Flight levels are pressure altitudes: FL180 is the
/// pressure whose ISA altitude is 18 000 ft.
pub fn pressure_altitude_m(pressure_pa: f64) -> f64 {
    let bases = layer_bases();
    let gmr = G0 / R_AIR;
    let &(h_base, lapse, t_base, p_base) = bases
        .iter()
        .rev()
        .find(|b| pressure_pa <= b.3)
        .unwrap_or(&bases[0]);
    if lapse == 0.0 {
        h_base - t_base / gmr * (pressure_pa / p_base).ln()
    } else {
        h_base + t_base / lapse * ((pressure_pa / p_base).powf(-lapse / gmr) - 1.0)
    }
}

/// Dynamic viscosity of air, Pa·s, by Sutherland's law with the USSA 1976 constants
/// β = 1.458e-6 kg/(s·m·K^½) and S = 110.4 K (eq 51 of the standard).
pub fn air_viscosity_pa_s(temperature_k: f64) -> f64 {
    1.458e-6 * temperature_k.powf(1.5) / (temperature_k + 110.4)
}

/// Density of air from the ideal gas law, kg/m³.
pub fn air_density_kg_m3(pressure_pa: f64, temperature_k: f64) -> f64 {
    pressure_pa / (R_AIR * temperature_k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        ((a - b) / b).abs() < rel
    }

    #[test]
    fn sea_level_is_the_standard_state() {
        let s = standard_at(0.0);
        assert_eq!(s.temperature_k, T0);
        assert_eq!(s.pressure_pa, P0);
        assert!(close(s.density_kg_m3, 1.2250, 1e-4));
    }

    /// Values from the USSA 1976 tables (geometric altitude): 11 km 216.77 K 22 700 Pa (table
    /// value 2.2700e4 at 11 km geometric is 22 632 Pa at 11 km geopotential), 20 km 216.65 K
    /// 5 474.9 Pa, 32 km 228.49 K 868.02 Pa, 47 km 270.65 K 110.91 Pa (geopotential bases).
    #[test]
    fn layer_bases_match_the_1976_tables() {
        let cases = [
            (11_000.0, 216.65, 22_632.06),
            (20_000.0, 216.65, 5_474.89),
            (32_000.0, 228.65, 868.02),
            (47_000.0, 270.65, 110.91),
            (51_000.0, 270.65, 66.94),
            (71_000.0, 214.65, 3.956),
        ];
        for (h, t, p) in cases {
            let s = standard_at_geopotential(h);
            assert!((s.temperature_k - t).abs() < 1e-9, "T at {h}");
            assert!(close(s.pressure_pa, p, 2e-4), "p at {h}: {}", s.pressure_pa);
        }
        // Geometric 30 km: table 226.51 K, 1 197.0 Pa, 1.8410e-2 kg/m³.
        let s = standard_at(30_000.0);
        assert!((s.temperature_k - 226.51).abs() < 0.01);
        assert!(close(s.pressure_pa, 1197.0, 1e-3));
        assert!(close(s.density_kg_m3, 1.8410e-2, 1e-3));
    }

    #[test]
    fn pressure_altitude_inverts_the_standard() {
        for h in [
            -400.0, 0.0, 5486.4, 11_000.0, 15_000.0, 25_000.0, 40_000.0, 60_000.0,
        ] {
            let p = standard_at_geopotential(h).pressure_pa;
            assert!(
                (pressure_altitude_m(p) - h).abs() < 1e-6 * h.abs().max(1.0),
                "{h}"
            );
        }
        // FL180 = 18 000 ft = 5 486.4 m pressure altitude ≈ 506.0 hPa.
        let p180 = standard_at_geopotential(5486.4).pressure_pa;
        assert!((p180 - 50_600.0).abs() < 60.0, "{p180}");
    }

    #[test]
    fn geopotential_round_trip() {
        let z = 30_000.0;
        let h = geopotential_from_geometric(z);
        assert!((h - 29_859.0).abs() < 1.0);
        assert!((geometric_from_geopotential(h) - z).abs() < 1e-6);
    }

    #[test]
    fn sutherland_viscosity_at_sea_level() {
        // USSA 1976 table: μ(288.15 K) = 1.7894e-5 Pa·s.
        assert!(close(air_viscosity_pa_s(288.15), 1.7894e-5, 1e-4));
    }
}
