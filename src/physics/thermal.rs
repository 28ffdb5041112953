//! The canopy (film) and lifting-gas thermal model of the paper, section II.C (eqs 4–13, after
//! D. R. Farley, "BalloonAscent: 3-D Simulation Tool for the Ascent and Float of High-Altitude
//! Balloons", AIAA 2005-7412). Film temperature T_f and gas temperature T_g are state variables;
//! this module gives the heat flows on the film (W) and the two temperature rates (K/s).
//!
//! Sign convention: every flow in [`HeatFlows`] is positive in the direction the paper's eq 4
//! adds it to the film, except `convection_to_gas_w` (film → gas, eq 13) and `emitted_ir_w`
//! (film → space, eq 11), which eq 4 subtracts.
//!
//! Beyond the paper's equations habrisk adds one of Farley's terms that the paper leaves out: the
//! infrared from the sky on the upper part of the canopy (`sky_ir_w`). Without it the film emits
//! from both faces (eq 11) but receives infrared only from the ground on A_down (eq 9), and a
//! balloon at rest at night near the ground would run roughly 20 K below the air (a hand estimate;
//! 7 K with the term, tested). With it the film in an isothermal black enclosure stays at the
//! enclosure's temperature (Kirchhoff; tested).

use std::f64::consts::PI;

use crate::atmosphere::{G0, P0, R_AIR, R_EARTH, STEFAN_BOLTZMANN, standard_at};
use crate::weather::{AirState, SurfaceState};

use super::gas::GasProperties;
use super::sun::SunPosition;

/// Optical and thermal properties of the canopy film.
///
/// α + ρ + τ = 1 in each band (absorbed, reflected, transmitted). Sources:
/// - specific heat 1900 J/(kg·K): natural rubber 1.83–2.0 kJ/(kg·K) near room temperature
///   (N. Bekkedahl and H. Matheson, J. Res. Natl. Bur. Stand. 15, 503, 1935; Engineering
///   ToolBox "Specific heat of solids": rubber 2.01); latex balloons are natural rubber;
/// - infrared absorptivity = emissivity 0.8, reflectivity 0.1, transmissivity 0.1: bulk rubber
///   has ε = 0.86–0.94 (Incropera & DeWitt, *Fundamentals of Heat and Mass Transfer*, Table
///   A.11: rubber, soft/hard); a stretched film some tens of µm thick is partly transparent, so
///   habrisk takes 0.8 with Farley's 0.1/0.1 film reflectivity/transmissivity defaults (as in
///   EarthSHAB's `radiation.py`);
/// - solar absorptivity 0.1, reflectivity 0.1, transmissivity 0.8: **assumed** for a thin
///   translucent latex film — no published measurement of stretched balloon latex was found;
///   this is the largest uncertainty of the thermal model (see docs/physics.md).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmProperties {
    /// c_c of eq 4, J/(kg·K).
    pub specific_heat_j_per_kg_k: f64,
    /// α of eqs 7 and 10.
    pub solar_absorptivity: f64,
    /// Reflectivity in the solar band (gives r_eff).
    pub solar_reflectivity: f64,
    /// τ of eqs 7 and 10.
    pub solar_transmissivity: f64,
    /// α_IR of eqs 9 and 11 (= emissivity, Kirchhoff).
    pub ir_absorptivity: f64,
    /// Reflectivity in the infrared band (gives r_eff,IR).
    pub ir_reflectivity: f64,
    /// τ_IR of eq 9.
    pub ir_transmissivity: f64,
    /// The Nusselt correlations of eqs 12 and 13 ([`ConvectionForms`]).
    pub convection: ConvectionForms,
}

/// Which Nusselt correlations the film's convection (eqs 12 and 13) uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ConvectionForms {
    /// DESIGN.md's forms: outside the larger of natural Nu = 2 + 0.6 Ra^¼ and forced
    /// Nu = 2 + 0.47 Re^½ Pr^⅓ (Ranz–Marshall), inside natural Nu = 2 + 0.6 Ra^¼. The default.
    #[default]
    RanzMarshall,
    /// Farley 2005 (*BalloonAscent*, AIAA 2005-7412) as EarthSHAB implements it: outside natural
    /// 2 + 0.6 Ra^¼ below Ra = 1.5e8 and 0.1 Ra^0.34 above, forced 2 + 0.47 Re^½ Pr^⅓ below
    /// Re = 5e4 and (0.0262 Re^0.8 − 615) Pr^⅓ above, the larger of the two; inside
    /// 2.5 (2 + 0.6 Ra^¼) below Ra = 1.35e8 and 0.325 Ra^0.333 above. The switches are not
    /// continuous (the turbulent forced form is negative for 5e4 < Re < 2.9e5, where natural
    /// convection alone is left), as in the source; offered to test the thermal model's
    /// sensitivity (docs/validation.md, "Thermal constants").
    Farley,
}

/// The latex film habrisk uses (see [`FilmProperties`] for the sources).
pub const LATEX_FILM: FilmProperties = FilmProperties {
    specific_heat_j_per_kg_k: 1900.0,
    solar_absorptivity: 0.1,
    solar_reflectivity: 0.1,
    solar_transmissivity: 0.8,
    ir_absorptivity: 0.8,
    ir_reflectivity: 0.1,
    ir_transmissivity: 0.1,
    convection: ConvectionForms::RanzMarshall,
};

impl FilmProperties {
    /// Effective absorptivity of the translucent sphere to a beam, α[1 + τ(1 + r_eff)] with
    /// r_eff = ρ/(1 − ρ) (eqs 7, 9, 10): the first wall absorbs α; what it transmits crosses the
    /// gas and is absorbed by the far wall after any number of internal reflections.
    fn absorbed_fraction(alpha: f64, rho: f64, tau: f64) -> f64 {
        let r_eff = rho / (1.0 - rho);
        alpha * (1.0 + tau * (1.0 + r_eff))
    }

    /// α[1 + τ(1 + r_eff)] in the solar band.
    pub fn solar_absorbed_fraction(&self) -> f64 {
        Self::absorbed_fraction(
            self.solar_absorptivity,
            self.solar_reflectivity,
            self.solar_transmissivity,
        )
    }

    /// α_IR[1 + τ_IR(1 + r_eff,IR)] in the infrared band.
    pub fn ir_absorbed_fraction(&self) -> f64 {
        Self::absorbed_fraction(
            self.ir_absorptivity,
            self.ir_reflectivity,
            self.ir_transmissivity,
        )
    }

    /// α_IR[2 − α_IR(1 + r_eff,IR)] of eq 11: both faces emit, the inner face's emission is
    /// partly re-absorbed.
    pub fn ir_emission_factor(&self) -> f64 {
        let r_eff = self.ir_reflectivity / (1.0 - self.ir_reflectivity);
        self.ir_absorptivity * (2.0 - self.ir_absorptivity * (1.0 + r_eff))
    }
}

/// Surface albedo when the weather has none: Earth's mean Bond albedo 0.306 (NASA Earth Fact
/// Sheet), rounded to 0.3.
pub const DEFAULT_ALBEDO: f64 = 0.3;
/// Infrared emissivity of the ground, 0.95 (Farley 2005; EarthSHAB `emissGround`).
pub const GROUND_EMISSIVITY: f64 = 0.95;
/// Specific heat of dry air at constant pressure, 7/2 R_air = 1004.7 J/(kg·K) (ideal diatomic).
pub const AIR_CP_J_PER_KG_K: f64 = 3.5 * R_AIR;

/// Ground temperature when the weather has none: the US Standard Atmosphere 1976 temperature at
/// the terrain height, K.
pub fn default_ground_temperature_k(terrain_m: f64) -> f64 {
    standard_at(terrain_m).temperature_k
}

/// Thermal conductivity of air, W/(m·K): USSA 1976 eq 53,
/// k = 2.64638e-3 T^1.5 / (T + 245.4·10^(−12/T)).
pub fn air_thermal_conductivity_w_per_m_k(temperature_k: f64) -> f64 {
    // T^1.5 as T·√T and 10^(−12/T) as e^(−12 ln 10 / T): the same formula, cheaper.
    2.646_38e-3 * temperature_k * temperature_k.sqrt()
        / (temperature_k
            + 245.4 * crate::fastmath::exp(-12.0 * std::f64::consts::LN_10 / temperature_k))
}

/// Dynamic viscosity of air, Pa·s: Sutherland's law as USSA 1976 eq 51 gives it,
/// μ = 1.458e-6 T^1.5 / (T + 110.4) — [`crate::atmosphere::air_viscosity_pa_s`] with T^1.5 as
/// T·√T (the same formula, a few ulp apart, without `powf`).
pub fn sutherland_air_viscosity_pa_s(temperature_k: f64) -> f64 {
    1.458e-6 * temperature_k * temperature_k.sqrt() / (temperature_k + 110.4)
}

/// Direct-beam atmospheric transmissivity from the air mass (Farley 2005):
/// m = (p/p₀)[√(1229 + (614 sin e)²) − 614 sin e] (m = 1 for the Sun overhead at sea level,
/// ≈ 35 at the horizon), τ_atm = ½(e^(−0.65 m) + e^(−0.095 m)).
pub fn direct_transmissivity(pressure_pa: f64, sin_elevation: f64) -> f64 {
    let s = 614.0 * sin_elevation.max(0.0);
    let air_mass = (pressure_pa / P0) * ((1229.0 + s * s).sqrt() - s);
    // (`fastmath::exp`: libm's `exp` to an ulp, inlined.)
    0.5 * (crate::fastmath::exp(-0.65 * air_mass) + crate::fastmath::exp(-0.095 * air_mass))
}

/// Infrared transmissivity of the air between the ground and the balloon (Farley 2005, as in
/// EarthSHAB `get_earth_IR`): τ_atm,IR = 1.716 − ½(e^(−0.65 p/p₀) + e^(−0.095 p/p₀)): 1.0 at sea
/// level, 0.716 at the top of the atmosphere.
pub fn ir_transmissivity(pressure_pa: f64) -> f64 {
    let x = pressure_pa / P0;
    1.716 - 0.5 * (crate::fastmath::exp(-0.65 * x) + crate::fastmath::exp(-0.095 * x))
}

/// Infrared flux from the sky, W/m² (Farley 2005, as in EarthSHAB `get_sky_IR`):
/// max(300 − 0.03 z, 50) with z in m.
pub fn sky_ir_w_m2(alt_m: f64) -> f64 {
    (300.0 - 0.03 * alt_m).max(50.0)
}

/// Fraction of the sphere's area that views the Earth, eq 8 divided by 4πr²:
/// A_down / 4πr² = ½[1 − √(1 − (R_e/(R_e + z))²)] (½ on the ground).
pub fn earth_view_fraction(height_above_ground_m: f64) -> f64 {
    let k = R_EARTH / (R_EARTH + height_above_ground_m.max(0.0));
    0.5 * (1.0 - (1.0 - k * k).max(0.0).sqrt())
}

/// The radiation environment at one point and time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radiation {
    /// I_s · τ_atm, the direct solar flux reaching the balloon, W/m² (0 at night).
    pub direct_solar_w_m2: f64,
    /// a · I_s · sin θ · τ_atm of eq 10, the ground-reflected flux, W/m² (0 at night).
    pub reflected_solar_w_m2: f64,
    /// I_gr τ_atm,IR of eq 9, W/m².
    pub ground_ir_w_m2: f64,
    /// Sky infrared, W/m².
    pub sky_ir_w_m2: f64,
    /// A_down / 4πr² (eq 8).
    pub earth_view_fraction: f64,
}

/// The ground temperature the infrared of eq 9 comes from: the weather's when present, else
/// [`default_ground_temperature_k`] at the terrain height, K.
pub fn ground_temperature_k(surface: &SurfaceState) -> f64 {
    surface
        .ground_temperature_k
        .filter(|t| t.is_finite() && *t > 0.0)
        .unwrap_or_else(|| default_ground_temperature_k(surface.terrain_m))
}

/// The radiation environment from the Sun's position, the air and the ground (eqs 7–10).
/// Albedo and ground temperature come from `surface` when present, else [`DEFAULT_ALBEDO`] and
/// [`default_ground_temperature_k`].
pub fn radiation_environment(
    sun: &SunPosition,
    alt_m: f64,
    air: &AirState,
    surface: &SurfaceState,
) -> Radiation {
    radiation_environment_with_ground(sun, alt_m, air, surface, ground_temperature_k(surface))
}

/// [`radiation_environment`] with the ground temperature (K, see [`ground_temperature_k`])
/// already known.
pub fn radiation_environment_with_ground(
    sun: &SunPosition,
    alt_m: f64,
    air: &AirState,
    surface: &SurfaceState,
    ground_t: f64,
) -> Radiation {
    let sin_el = sun.sin_elevation;
    let albedo = surface
        .albedo
        .filter(|a| a.is_finite())
        .map_or(DEFAULT_ALBEDO, |a| a.clamp(0.0, 1.0));
    let (direct, reflected) = if sin_el > 0.0 {
        let i_s = sun.solar_flux_w_m2();
        let tau = direct_transmissivity(air.pressure_pa, sin_el);
        (i_s * tau, albedo * i_s * sin_el * tau)
    } else {
        // Night: no solar terms.
        (0.0, 0.0)
    };
    let ground_ir = GROUND_EMISSIVITY
        * STEFAN_BOLTZMANN
        * ground_t.powi(4)
        * ir_transmissivity(air.pressure_pa);
    Radiation {
        direct_solar_w_m2: direct,
        reflected_solar_w_m2: reflected,
        ground_ir_w_m2: ground_ir,
        sky_ir_w_m2: sky_ir_w_m2(alt_m),
        earth_view_fraction: earth_view_fraction(alt_m - surface.terrain_m),
    }
}

/// What the heat flows depend on besides the radiation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanopyState {
    /// Balloon radius, m.
    pub radius_m: f64,
    /// Speed of the balloon relative to the air, m/s.
    pub airspeed_mps: f64,
    pub film_temperature_k: f64,
    pub gas_temperature_k: f64,
}

/// Heat flows on the film, W.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct HeatFlows {
    /// Q̇_s, eq 7.
    pub solar_w: f64,
    /// Q̇_a, eq 10.
    pub albedo_w: f64,
    /// Q̇_e, ground infrared, eq 9.
    pub ground_ir_w: f64,
    /// Sky infrared on the upper area (Farley 2005; not in the paper).
    pub sky_ir_w: f64,
    /// Q̇_IR, emitted, eq 11 (subtracted).
    pub emitted_ir_w: f64,
    /// Q̇_ca, air → film, eq 12.
    pub convection_from_air_w: f64,
    /// Q̇_cg, film → gas, eq 13 (subtracted).
    pub convection_to_gas_w: f64,
}

impl HeatFlows {
    /// The numerator of eq 4, W.
    pub fn net_to_film_w(&self) -> f64 {
        self.albedo_w + self.solar_w + self.ground_ir_w + self.sky_ir_w + self.convection_from_air_w
            - self.convection_to_gas_w
            - self.emitted_ir_w
    }
}

/// Forced-convection Nusselt number of a sphere, Nu = 2 + 0.47 Re^½ Pr^⅓ (Farley 2005).
pub fn forced_nusselt(reynolds: f64, prandtl: f64) -> f64 {
    2.0 + 0.47 * reynolds.max(0.0).sqrt() * super::balloon::cube_root(prandtl)
}

/// The forced-convection Nusselt number of a form: [`forced_nusselt`], or Farley's turbulent
/// (0.0262 Re^0.8 − 615) Pr^⅓ from Re = 5e4 ([`ConvectionForms::Farley`]).
pub fn forced_nusselt_of(forms: ConvectionForms, reynolds: f64, prandtl: f64) -> f64 {
    match forms {
        ConvectionForms::Farley if reynolds >= FARLEY_TURBULENT_RE => {
            (0.0262 * reynolds.powf(0.8) - 615.0) * super::balloon::cube_root(prandtl)
        }
        _ => forced_nusselt(reynolds, prandtl),
    }
}

/// Farley 2005: Re from which the forced Nusselt number is the turbulent form.
const FARLEY_TURBULENT_RE: f64 = 5e4;
/// Farley 2005: Ra from which the outside natural Nusselt number is 0.1 Ra^0.34.
const FARLEY_TURBULENT_RA_OUTSIDE: f64 = 1.5e8;
/// Farley 2005: Ra from which the inside natural Nusselt number is 0.325 Ra^0.333.
const FARLEY_TURBULENT_RA_INSIDE: f64 = 1.35e8;

/// Which natural-convection Nusselt number a [`Convection`] uses.
#[derive(Clone, Copy, Debug, PartialEq)]
enum NaturalForm {
    /// 2 + 0.6 Ra^¼ (both sides of the film, [`ConvectionForms::RanzMarshall`]).
    Sphere,
    /// Farley outside: 2 + 0.6 Ra^¼ below 1.5e8, 0.1 Ra^0.34 above.
    FarleyOutside,
    /// Farley inside: 2.5 (2 + 0.6 Ra^¼) below 1.35e8, 0.325 Ra^0.333 above.
    FarleyInside,
}

impl NaturalForm {
    /// Nu at Rayleigh number `ra` and d(Nu·ΔT)/dΔT: for Nu = a + b Ra^n with Ra = c|ΔT| the
    /// derivative is a + (1 + n) b Ra^n.
    fn nusselt_and_slope(self, ra: f64) -> (f64, f64) {
        let quarter = ra.sqrt().sqrt();
        match self {
            NaturalForm::FarleyOutside if ra >= FARLEY_TURBULENT_RA_OUTSIDE => {
                let nu = 0.1 * ra.powf(0.34);
                (nu, 1.34 * nu)
            }
            NaturalForm::FarleyInside if ra >= FARLEY_TURBULENT_RA_INSIDE => {
                let nu = 0.325 * ra.powf(0.333);
                (nu, 1.333 * nu)
            }
            NaturalForm::FarleyInside => {
                (2.5 * (2.0 + 0.6 * quarter), 2.5 * (2.0 + 0.75 * quarter))
            }
            _ => (2.0 + 0.6 * quarter, 2.0 + 0.75 * quarter),
        }
    }
}

/// g β D³ Pr / ν² with β = 1/T (ideal gas): the Rayleigh number per kelvin of temperature
/// difference, Ra = this · |ΔT|, 1/K.
fn rayleigh_per_kelvin(
    temperature_k: f64,
    diameter_m: f64,
    kinematic_viscosity: f64,
    prandtl: f64,
) -> f64 {
    G0 / temperature_k * diameter_m.powi(3) * prandtl / (kinematic_viscosity * kinematic_viscosity)
}

/// Convection between the film and one fluid (the air outside, eq 12, or the gas inside, eq 13)
/// with what does not depend on the film temperature evaluated once.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Convection {
    /// The fluid's temperature, K.
    fluid_temperature_k: f64,
    /// k/D of the fluid, W/(m²·K).
    k_over_d: f64,
    /// Ra/|T_f − T_fluid|, 1/K.
    rayleigh_per_k: f64,
    /// Forced-convection Nusselt number (0 for the gas: natural convection only).
    forced_nusselt: f64,
    /// The natural-convection form.
    natural: NaturalForm,
}

impl Convection {
    /// Outside (eq 12): the larger of natural and forced convection, properties of the air at
    /// its temperature, length scale the diameter.
    /// `mu` is the air's viscosity, [`sutherland_air_viscosity_pa_s`] at its temperature.
    fn air(
        forms: ConvectionForms,
        air: &AirState,
        mu: f64,
        radius_m: f64,
        airspeed_mps: f64,
    ) -> Convection {
        let t = air.temperature_k;
        let d = 2.0 * radius_m;
        let k = air_thermal_conductivity_w_per_m_k(t);
        let pr = AIR_CP_J_PER_KG_K * mu / k;
        // Re on the diameter, the same as eq 14's 2ρ r v/μ.
        let re = air.density_kg_m3 * airspeed_mps.abs() * d / mu;
        Convection {
            fluid_temperature_k: t,
            k_over_d: k / d,
            rayleigh_per_k: rayleigh_per_kelvin(t, d, mu / air.density_kg_m3, pr),
            forced_nusselt: forced_nusselt_of(forms, re, pr),
            natural: match forms {
                ConvectionForms::RanzMarshall => NaturalForm::Sphere,
                ConvectionForms::Farley => NaturalForm::FarleyOutside,
            },
        }
    }

    /// Inside (eq 13): natural convection of the gas, properties of the gas at its temperature
    /// and the outside pressure.
    fn gas(
        forms: ConvectionForms,
        gas: &GasProperties,
        pressure_pa: f64,
        gas_temperature_k: f64,
        radius_m: f64,
    ) -> Convection {
        let t = gas_temperature_k;
        let d = 2.0 * radius_m;
        let mu = gas.viscosity_pa_s(t);
        let k = gas.conductivity_from_viscosity_w_per_m_k(mu);
        let nu = mu / gas.density_kg_m3(pressure_pa, t);
        Convection {
            fluid_temperature_k: t,
            k_over_d: k / d,
            rayleigh_per_k: rayleigh_per_kelvin(t, d, nu, gas.prandtl()),
            forced_nusselt: 0.0,
            natural: match forms {
                ConvectionForms::RanzMarshall => NaturalForm::Sphere,
                ConvectionForms::Farley => NaturalForm::FarleyInside,
            },
        }
    }

    /// The Nusselt number at a film temperature and d(Nu·ΔT)/dΔT: the larger of the forced one
    /// and the natural-convection one ([`NaturalForm`]; by default that of a sphere,
    /// Nu = 2 + 0.6 Ra^¼, DESIGN.md, the Ranz–Marshall form used by Farley 2005) with
    /// Ra = c|ΔT|, whose derivative is 2 + 0.75 (c|ΔT|)^¼; in the forced regime Nu does not
    /// depend on ΔT.
    fn nusselt_and_slope(&self, film_temperature_k: f64) -> (f64, f64) {
        let ra = self.rayleigh_per_k * (film_temperature_k - self.fluid_temperature_k).abs();
        let (natural, slope) = self.natural.nusselt_and_slope(ra);
        if natural >= self.forced_nusselt {
            (natural, slope)
        } else {
            (self.forced_nusselt, self.forced_nusselt)
        }
    }

    /// h at a film temperature, W/(m²·K).
    fn coefficient(&self, film_temperature_k: f64) -> f64 {
        self.nusselt_and_slope(film_temperature_k).0 * self.k_over_d
    }
}

/// External heat-transfer coefficient h_ca of eq 12, W/(m²·K): the larger of natural and forced
/// convection, properties of the air at its temperature, length scale the diameter.
pub fn air_convection_coefficient(air: &AirState, state: &CanopyState) -> f64 {
    let mu = sutherland_air_viscosity_pa_s(air.temperature_k);
    Convection::air(
        ConvectionForms::RanzMarshall,
        air,
        mu,
        state.radius_m,
        state.airspeed_mps,
    )
    .coefficient(state.film_temperature_k)
}

/// Internal heat-transfer coefficient h_cg of eq 13, W/(m²·K): natural convection of the gas
/// (Nu = 2 + 0.6 Ra^¼), properties of the gas at its temperature and the outside pressure.
pub fn gas_convection_coefficient(
    gas: &GasProperties,
    pressure_pa: f64,
    state: &CanopyState,
) -> f64 {
    Convection::gas(
        ConvectionForms::RanzMarshall,
        gas,
        pressure_pa,
        state.gas_temperature_k,
        state.radius_m,
    )
    .coefficient(state.film_temperature_k)
}

/// The film's heat balance at one point with everything that does not depend on the film
/// temperature T_f evaluated once: the absorbed radiation, the emission factor and both
/// convections. [`FilmBalance::flows`] gives the flows of eq 4 at any T_f ([`heat_flows`] is
/// `FilmBalance::new(..).flows(T_f)`), [`FilmBalance::flows_and_slopes`] also their derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilmBalance {
    /// 4πr², m².
    area_m2: f64,
    /// Q̇_s + Q̇_a + Q̇_e + sky infrared: absorbed whatever T_f is, W.
    solar_w: f64,
    albedo_w: f64,
    ground_ir_w: f64,
    sky_ir_w: f64,
    /// 4πr² σ α_IR[2 − α_IR(1 + r_eff)] of eq 11, W/K⁴.
    emission_w_per_k4: f64,
    air: Convection,
    gas: Convection,
}

impl FilmBalance {
    /// The balance of a canopy of radius `state.radius_m` moving at `state.airspeed_mps`
    /// through `air`, with gas at `state.gas_temperature_k` (`state.film_temperature_k` is not
    /// used).
    pub fn new(
        film: &FilmProperties,
        gas: &GasProperties,
        air: &AirState,
        rad: &Radiation,
        state: &CanopyState,
    ) -> FilmBalance {
        let mu = sutherland_air_viscosity_pa_s(air.temperature_k);
        Self::with_air_viscosity(film, gas, air, mu, rad, state)
    }

    /// [`Self::new`] with the air's viscosity (Pa·s, [`sutherland_air_viscosity_pa_s`] at
    /// `air.temperature_k`) already known: the ascent computes it once for eq 14 and eq 12.
    pub fn with_air_viscosity(
        film: &FilmProperties,
        gas: &GasProperties,
        air: &AirState,
        air_viscosity_pa_s: f64,
        rad: &Radiation,
        state: &CanopyState,
    ) -> FilmBalance {
        let r = state.radius_m;
        let area = 4.0 * PI * r * r; // whole canopy, m²
        let a_down = area * rad.earth_view_fraction; // eq 8, m²
        let a_up = area - a_down;
        let solar_fraction = film.solar_absorbed_fraction(); // α[1 + τ(1 + r_eff)]
        let ir_fraction = film.ir_absorbed_fraction(); // α_IR[1 + τ_IR(1 + r_eff)]
        FilmBalance {
            area_m2: area,
            // eq 7: α π r² τ_atm I_s [1 + τ(1 + r_eff)]
            solar_w: PI * r * r * rad.direct_solar_w_m2 * solar_fraction,
            // eq 10: a α A_down I_s sin θ τ_atm [1 + τ(1 + r_eff)]
            albedo_w: a_down * rad.reflected_solar_w_m2 * solar_fraction,
            // eq 9: α_IR A_down I_gr τ_atm,IR [1 + τ_IR(1 + r_eff)]
            ground_ir_w: a_down * rad.ground_ir_w_m2 * ir_fraction,
            // Farley's sky term on the rest of the sphere.
            sky_ir_w: a_up * rad.sky_ir_w_m2 * ir_fraction,
            // eq 11: 4π r² σ α_IR [2 − α_IR(1 + r_eff)], times T_f⁴ in `flows`
            emission_w_per_k4: area * STEFAN_BOLTZMANN * film.ir_emission_factor(),
            air: Convection::air(
                film.convection,
                air,
                air_viscosity_pa_s,
                r,
                state.airspeed_mps,
            ),
            gas: Convection::gas(
                film.convection,
                gas,
                air.pressure_pa,
                state.gas_temperature_k,
                r,
            ),
        }
    }

    /// The heat flows on the film at a film temperature (eqs 7–13), W.
    pub fn flows(&self, film_temperature_k: f64) -> HeatFlows {
        self.flows_and_slopes(film_temperature_k).0
    }

    /// The heat flows at a film temperature (W) and their derivatives (see [`ThermalSlopes`]).
    /// With Nu = 2 + 0.6 (c|ΔT|)^¼, d(Nu·ΔT)/dΔT = 2 + 0.75 (c|ΔT|)^¼; a forced Nu does not
    /// depend on ΔT.
    pub fn flows_and_slopes(&self, film_temperature_k: f64) -> (HeatFlows, ThermalSlopes) {
        let t_f = film_temperature_k;
        let (nu_air, slope_air) = self.air.nusselt_and_slope(t_f);
        let (nu_gas, slope_gas) = self.gas.nusselt_and_slope(t_f);
        let t3 = t_f * t_f * t_f;
        let flows = HeatFlows {
            solar_w: self.solar_w,
            albedo_w: self.albedo_w,
            ground_ir_w: self.ground_ir_w,
            sky_ir_w: self.sky_ir_w,
            // eq 11: 4π r² σ α_IR T_f⁴ [2 − α_IR(1 + r_eff)]
            emitted_ir_w: self.emission_w_per_k4 * t3 * t_f,
            // eq 12: 4π r² h_ca (T∞ − T_f)
            convection_from_air_w: self.area_m2
                * nu_air
                * self.air.k_over_d
                * (self.air.fluid_temperature_k - t_f),
            // eq 13: 4π r² h_cg (T_f − T_g)
            convection_to_gas_w: self.area_m2
                * nu_gas
                * self.gas.k_over_d
                * (t_f - self.gas.fluid_temperature_k),
        };
        let gas_conductance = self.area_m2 * self.gas.k_over_d * slope_gas;
        let slopes = ThermalSlopes {
            net_to_film_per_film_w_per_k: -4.0 * self.emission_w_per_k4 * t3
                - self.area_m2 * self.air.k_over_d * slope_air
                - gas_conductance,
            to_gas_per_gas_w_per_k: -gas_conductance,
        };
        (flows, slopes)
    }
}

/// Derivatives of the heat flows, for the integrator's exact treatment of the stiff thermal modes
/// (the gas properties are held at their values: only the temperature differences and the
/// Rayleigh numbers move).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalSlopes {
    /// ∂(numerator of eq 4)/∂T_f, W/K (< 0).
    pub net_to_film_per_film_w_per_k: f64,
    /// ∂Q̇_cg/∂T_g (eq 13), W/K (< 0).
    pub to_gas_per_gas_w_per_k: f64,
}

/// Heat flows on the film (eqs 7–13) at the state's film temperature, W.
pub fn heat_flows(
    film: &FilmProperties,
    gas: &GasProperties,
    air: &AirState,
    rad: &Radiation,
    state: &CanopyState,
) -> HeatFlows {
    FilmBalance::new(film, gas, air, rad, state).flows(state.film_temperature_k)
}

/// λ = −∂(dT_f/dt)/∂T_f, 1/s: the rate at which the film relaxes towards its heat balance (eq 4
/// differentiated; 1/λ is the film's thermal time constant, ≈ 2.7 s high up for a k1500). Always
/// > 0: emission and both convections grow with T_f.
pub fn film_relaxation_rate_per_s(
    slopes: &ThermalSlopes,
    film: &FilmProperties,
    film_mass_kg: f64,
) -> f64 {
    positive_or_zero(
        -slopes.net_to_film_per_film_w_per_k / (film.specific_heat_j_per_kg_k * film_mass_kg),
    )
}

/// λ_g ≈ −∂(dT_g/dt)/∂T_g, 1/s, from [`gas_temperature_rate_k_per_s`]:
/// −(∂Q̇_cg/∂T_g)/(c_p m_g) − ((γ − 1)/γ)(dp/dt)/p, with the gas properties and the ascent rate
/// held (the integrator only needs the stiff part; whatever λ leaves out it integrates as the
/// rest of the rate). Largest for small balloons: 0.09/s for a k50 (tests/physics.rs).
pub fn gas_relaxation_rate_per_s(
    slopes: &ThermalSlopes,
    gas: &GasProperties,
    gas_mass_kg: f64,
    air: &AirState,
    vertical_speed_mps: f64,
) -> f64 {
    let dp_dt = -air.density_kg_m3 * G0 * vertical_speed_mps; // Pa/s
    positive_or_zero(
        -slopes.to_gas_per_gas_w_per_k / (gas.cp_j_per_kg_k() * gas_mass_kg)
            - (gas.gamma - 1.0) / gas.gamma * dp_dt / air.pressure_pa,
    )
}

fn positive_or_zero(x: f64) -> f64 {
    if x.is_finite() && x > 0.0 { x } else { 0.0 }
}

/// dT_f/dt, K/s (eq 4): the net heat on the film over c_c m_c.
pub fn film_temperature_rate_k_per_s(
    flows: &HeatFlows,
    film: &FilmProperties,
    film_mass_kg: f64,
) -> f64 {
    flows.net_to_film_w() / (film.specific_heat_j_per_kg_k * film_mass_kg)
}

/// dT_g/dt, K/s (eq 6) with the volume's own dependence on T_g solved algebraically.
///
/// Eq 6: dT_g/dt = Q̇_cg/(c_v m_g) + (1 − γ)(T_g/V) dV/dt. With V = m_g R_g T_g/p (inside
/// pressure = outside), (1/V) dV/dt = (1/T_g) dT_g/dt − (1/p) dp/dt, so
/// dT_g/dt · γ = Q̇_cg/(c_v m_g) + (γ − 1) T_g (1/p) dp/dt, i.e.
/// dT_g/dt = Q̇_cg/(c_p m_g) + ((γ − 1)/γ) T_g (dp/dt)/p, with the hydrostatic
/// dp/dt = −ρ∞ g w for a balloon rising at w. Helium rising at ambient temperature alone cools
/// at (γ−1)/γ · g/R_air = 13.7 K/km.
pub fn gas_temperature_rate_k_per_s(
    convection_to_gas_w: f64,
    gas: &GasProperties,
    gas_mass_kg: f64,
    gas_temperature_k: f64,
    air: &AirState,
    vertical_speed_mps: f64,
) -> f64 {
    let dp_dt = -air.density_kg_m3 * G0 * vertical_speed_mps; // Pa/s
    convection_to_gas_w / (gas.cp_j_per_kg_k() * gas_mass_kg)
        + (gas.gamma - 1.0) / gas.gamma * gas_temperature_k * dp_dt / air.pressure_pa
}

#[cfg(test)]
mod tests;
