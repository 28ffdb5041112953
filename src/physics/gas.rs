//! Lifting gases: helium and hydrogen as ideal gases — molar mass, specific gas constant, heat
//! capacities, γ — and the transport properties (viscosity, conductivity, Prandtl number) that the
//! gas-side convection of the thermal model (paper eq 13) needs. SI units.

use crate::atmosphere::{R_AIR, R_STAR};
use crate::plan::Gas;

/// Properties of one lifting gas.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasProperties {
    pub name: &'static str,
    /// Molar mass, kg/kmol.
    pub molar_mass_kg_per_kmol: f64,
    /// Specific gas constant R = R*/M, J/(kg·K).
    pub gas_constant_j_per_kg_k: f64,
    /// Specific heat at constant volume, J/(kg·K).
    pub cv_j_per_kg_k: f64,
    /// Ratio of specific heats c_p/c_v.
    pub gamma: f64,
    /// Dynamic viscosity at the reference temperature, Pa·s.
    pub viscosity_ref_pa_s: f64,
    /// Reference temperature of the viscosity, K.
    pub viscosity_ref_temperature_k: f64,
    /// Exponent ω of the power law μ = μ_ref (T/T_ref)^ω.
    pub viscosity_exponent: f64,
}

/// Helium-4.
/// - M = 4.002602 kg/kmol: CIAAW standard atomic weight of helium (IUPAC 2021).
/// - R = R*/M with the USSA 1976 R* = 8314.32 J/(kmol·K) (the value [`crate::atmosphere`] uses
///   for air, so R_gas/R_air is the exact molar-mass ratio): 2077.2 J/(kg·K).
/// - c_v = (3/2) R = 3115.8 J/(kg·K), γ = 5/3: monatomic ideal gas (kinetic theory; helium is
///   ideal to 0.1 % at balloon conditions).
/// - μ = 1.865e-5 Pa·s at 273 K, ω = 0.66: G. A. Bird, *Molecular Gas Dynamics and the Direct
///   Simulation of Gas Flows*, Oxford 1994, Table A.1 (VHS model).
pub const HELIUM: GasProperties = GasProperties {
    name: "helium",
    molar_mass_kg_per_kmol: 4.002_602,
    gas_constant_j_per_kg_k: R_STAR / 4.002_602,
    cv_j_per_kg_k: 1.5 * R_STAR / 4.002_602,
    gamma: 5.0 / 3.0,
    viscosity_ref_pa_s: 1.865e-5,
    viscosity_ref_temperature_k: 273.0,
    viscosity_exponent: 0.66,
};

/// Molecular hydrogen (normal H₂).
/// - M = 2.01588 kg/kmol: 2 × 1.00794 (IUPAC standard atomic weight of hydrogen, 2007 value).
/// - R = R*/M = 4124.5 J/(kg·K) (same R* as air, see [`HELIUM`]).
/// - c_p = 28.836 J/(mol·K) at 298.15 K (NIST Chemistry WebBook, hydrogen gas phase
///   thermochemistry), i.e. 14 304 J/(kg·K); c_v = c_p − R = 10 180 J/(kg·K), γ = 1.405. Normal
///   H₂'s c_p falls by about 4 % towards 200 K; habrisk keeps the 298 K value.
/// - μ = 8.45e-6 Pa·s at 273 K, ω = 0.67: Bird 1994, Table A.1.
pub const HYDROGEN: GasProperties = GasProperties {
    name: "hydrogen",
    molar_mass_kg_per_kmol: 2.015_88,
    gas_constant_j_per_kg_k: R_STAR / 2.015_88,
    cv_j_per_kg_k: 28.836 / 2.015_88e-3 - R_STAR / 2.015_88,
    gamma: (28.836 / 2.015_88e-3) / (28.836 / 2.015_88e-3 - R_STAR / 2.015_88),
    viscosity_ref_pa_s: 8.45e-6,
    viscosity_ref_temperature_k: 273.0,
    viscosity_exponent: 0.67,
};

impl GasProperties {
    /// The properties of a plan's gas.
    pub fn of(gas: Gas) -> &'static GasProperties {
        match gas {
            Gas::Helium => &HELIUM,
            Gas::Hydrogen => &HYDROGEN,
        }
    }

    /// c_p = c_v + R, J/(kg·K).
    pub fn cp_j_per_kg_k(&self) -> f64 {
        self.cv_j_per_kg_k + self.gas_constant_j_per_kg_k
    }

    /// Density from the ideal gas law, kg/m³.
    pub fn density_kg_m3(&self, pressure_pa: f64, temperature_k: f64) -> f64 {
        pressure_pa / (self.gas_constant_j_per_kg_k * temperature_k)
    }

    /// ρ_air/ρ_gas at the same temperature and pressure = R_gas/R_air (≈ 7.24 for helium).
    pub fn air_to_gas_density_ratio(&self) -> f64 {
        self.gas_constant_j_per_kg_k / R_AIR
    }

    /// Dynamic viscosity, Pa·s, by the power law μ_ref (T/T_ref)^ω (Bird 1994; the power by
    /// [`crate::fastmath::powf`], within 1e-15 of `f64::powf`).
    pub fn viscosity_pa_s(&self, temperature_k: f64) -> f64 {
        self.viscosity_ref_pa_s
            * crate::fastmath::powf(
                temperature_k / self.viscosity_ref_temperature_k,
                self.viscosity_exponent,
            )
    }

    /// Thermal conductivity, W/(m·K), by the modified Eucken relation for a dilute gas,
    /// k = μ c_v (9γ − 5)/4 (R. B. Bird, W. E. Stewart, E. N. Lightfoot, *Transport Phenomena*,
    /// 2nd ed., eq 9.3-15). Helium at 273 K: 0.145 (measured 0.142); hydrogen: 0.163 (0.168).
    pub fn thermal_conductivity_w_per_m_k(&self, temperature_k: f64) -> f64 {
        self.conductivity_from_viscosity_w_per_m_k(self.viscosity_pa_s(temperature_k))
    }

    /// [`Self::thermal_conductivity_w_per_m_k`] from the viscosity μ (Pa·s) already known.
    pub fn conductivity_from_viscosity_w_per_m_k(&self, viscosity_pa_s: f64) -> f64 {
        viscosity_pa_s * self.cv_j_per_kg_k * (9.0 * self.gamma - 5.0) / 4.0
    }

    /// Prandtl number μ c_p / k = 4γ/(9γ − 5) by the same relation (helium 2/3, hydrogen 0.74).
    pub fn prandtl(&self) -> f64 {
        4.0 * self.gamma / (9.0 * self.gamma - 5.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helium_constants() {
        assert!((HELIUM.gas_constant_j_per_kg_k - 2077.2).abs() < 0.1);
        assert!((HELIUM.cv_j_per_kg_k - 3115.9).abs() < 0.1);
        assert!((HELIUM.cp_j_per_kg_k() - 5193.1).abs() < 0.2); // NIST: 5.193 kJ/(kg K)
        assert!((HELIUM.prandtl() - 2.0 / 3.0).abs() < 1e-12);
        // Sea-level density 0.1693 kg/m³ at 288.15 K (CUSF uses 0.1786 at 0 °C: 0.1786·273.15/288.15 = 0.1693).
        assert!((HELIUM.density_kg_m3(101_325.0, 288.15) - 0.1693).abs() < 2e-4);
        assert!((HELIUM.air_to_gas_density_ratio() - 7.2364).abs() < 1e-3);
    }

    #[test]
    fn hydrogen_constants() {
        assert!((HYDROGEN.gas_constant_j_per_kg_k - 4124.5).abs() < 0.5);
        assert!((HYDROGEN.gamma - 1.405).abs() < 1e-3);
        // CUSF: ρ_H2 = 0.0899 kg/m³ at 0 °C, 1 atm.
        assert!((HYDROGEN.density_kg_m3(101_325.0, 273.15) - 0.0899).abs() < 2e-4);
    }

    #[test]
    fn transport_properties_near_handbook_values() {
        // Incropera & DeWitt Table A.4, 300 K: helium μ 199e-7 Pa s, k 0.152 W/(m K); hydrogen
        // μ 89.6e-7, k 0.183.
        assert!((HELIUM.viscosity_pa_s(300.0) - 199e-7).abs() < 0.03 * 199e-7);
        assert!((HELIUM.thermal_conductivity_w_per_m_k(300.0) - 0.152).abs() < 0.05 * 0.152);
        assert!((HYDROGEN.viscosity_pa_s(300.0) - 89.6e-7).abs() < 0.03 * 89.6e-7);
        assert!((HYDROGEN.thermal_conductivity_w_per_m_k(300.0) - 0.183).abs() < 0.08 * 0.183);
    }
}
