//! Descent under parachute (paper II.E, eqs 15–16): the ballistic coefficient BC = C_d A / m
//! (m²/kg) is constant through the descent, so the terminal speed is v(h) = sqrt(2 g / (ρ(h) BC)).
//! From a sea-level descent rate v₀ (what Tawhiri/SondeHub users give) BC = 2 g / (ρ₀ v₀²), which
//! makes v(h) = v₀ sqrt(ρ₀ / ρ(h)): the standard profile's descent is the same model.
//!
//! Real descents fall off faster than ρ^−½ (the canopy breathes, the train's drag coefficient
//! changes with Re): the physical profile generalises eq 16 to v(h) = v₀ (ρ₀/ρ(h))^k, with v₀
//! from the BC at sea level and k fitted to flights ([`crate::physics::calibration`]); k = ½ is
//! the paper's law, which the standard profile keeps (Tawhiri's).

use crate::atmosphere::{G0, RHO0};
use crate::flight::{Conditions, FlightState, VerticalModel, VerticalRates};
use crate::weather::Needs;

/// Ballistic coefficient from a descent rate measured at air density ρ (eq 16), m²/kg.
pub fn ballistic_coefficient_from_rate(descent_rate_mps: f64, density_kg_m3: f64) -> f64 {
    2.0 * G0 / (density_kg_m3 * descent_rate_mps * descent_rate_mps)
}

/// Ballistic coefficient from a descent rate at sea level in the standard atmosphere, m²/kg.
pub fn ballistic_coefficient_from_sea_level_rate(descent_rate_mps: f64) -> f64 {
    ballistic_coefficient_from_rate(descent_rate_mps, RHO0)
}

/// Terminal descent speed (positive, m/s) at density ρ for a ballistic coefficient (eq 16
/// inverted).
pub fn descent_speed_mps(ballistic_coefficient_m2_per_kg: f64, density_kg_m3: f64) -> f64 {
    (2.0 * G0 / (density_kg_m3 * ballistic_coefficient_m2_per_kg)).sqrt()
}

/// Descent speed (positive, m/s) at density ρ for a ballistic coefficient and a density exponent
/// k: v₀ (ρ₀/ρ)^k with v₀ the eq 16 speed at sea-level density ρ₀. k = ½ is eq 16 itself. (The
/// power by [`crate::fastmath::powf`], within 1e-15 of `f64::powf`.)
pub fn descent_speed_with_exponent_mps(
    ballistic_coefficient_m2_per_kg: f64,
    density_kg_m3: f64,
    density_exponent: f64,
) -> f64 {
    if density_exponent == 0.5 {
        return descent_speed_mps(ballistic_coefficient_m2_per_kg, density_kg_m3);
    }
    descent_speed_mps(ballistic_coefficient_m2_per_kg, RHO0)
        * crate::fastmath::powf(RHO0 / density_kg_m3, density_exponent)
}

/// The descent stage: terminal speed at the local density, ends on the ground.
#[derive(Clone, Copy, Debug)]
pub struct ParachuteDescent {
    pub ballistic_coefficient_m2_per_kg: f64,
    /// k of v ∝ ρ^−k (½: eq 16).
    pub density_exponent: f64,
}

impl VerticalModel for ParachuteDescent {
    fn rates(&self, _state: &FlightState, at: &Conditions) -> VerticalRates {
        VerticalRates {
            vertical_speed_mps: -descent_speed_with_exponent_mps(
                self.ballistic_coefficient_m2_per_kg,
                at.air.density_kg_m3,
                self.density_exponent,
            ),
            ..VerticalRates::default()
        }
    }

    fn terminator(&self, _state: &FlightState, _at: &Conditions) -> Option<f64> {
        None
    }

    fn radius_m(&self, _state: &FlightState, _at: &Conditions) -> f64 {
        0.0
    }

    /// The density (so the pressure), not the ground: the ground is the integrator's event.
    fn needs(&self) -> Needs {
        Needs {
            pressure: true,
            surface: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::standard_at;

    #[test]
    fn a_sea_level_rate_round_trips_through_the_ballistic_coefficient() {
        let bc = ballistic_coefficient_from_sea_level_rate(5.0);
        // 2·9.80665 / (1.225·25) = 0.64044 m²/kg.
        assert!((bc - 0.640_44).abs() < 1e-4, "{bc}");
        assert!((descent_speed_mps(bc, RHO0) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn descent_is_faster_in_thin_air_as_sqrt_of_density() {
        let bc = ballistic_coefficient_from_sea_level_rate(5.0);
        let rho = standard_at(30_000.0).density_kg_m3;
        let v = descent_speed_mps(bc, rho);
        assert!((v - 5.0 * (RHO0 / rho).sqrt()).abs() < 1e-9);
        // USSA 1976 Table I at 30 km geometric: ρ = 1.8410e-2 kg/m³ (sea level 1.2250), so
        // v = 5 · √(1.2250/0.018410) = 5 · 8.157 20 = 40.786 m/s.
        assert!((v - 40.786).abs() < 0.005, "{v}");
    }

    #[test]
    fn the_exponent_law_keeps_the_sea_level_rate_and_steepens_aloft() {
        let bc = ballistic_coefficient_from_sea_level_rate(5.0);
        assert!((descent_speed_with_exponent_mps(bc, RHO0, 0.6) - 5.0).abs() < 1e-12);
        let rho = standard_at(30_000.0).density_kg_m3;
        let v = descent_speed_with_exponent_mps(bc, rho, 0.6);
        assert!((v - 5.0 * (RHO0 / rho).powf(0.6)).abs() < 1e-9);
        assert_eq!(
            descent_speed_with_exponent_mps(bc, rho, 0.5),
            descent_speed_mps(bc, rho)
        );
    }
}
