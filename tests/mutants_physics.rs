//! Tests written for mutants that the sampled `cargo-mutants` runs of `src/physics` found alive
//! (docs/testing.md, "Mutation testing"). Each states the mutant it catches and takes its
//! expected value from a hand calculation, not from the program.

use habrisk::physics::drag::{DragModel, LatexDragLaw, terminal_speed};
use std::f64::consts::PI;

/// `LatexDragLaw::solve` bisects its linear piece on 32 sub-intervals. With ASTRA's constants
/// C_d·Re² falls across the transition (0.425 · 3.296e5² = 4.62e10 > 0.225 · 3.659e5² =
/// 3.01e10), so the root is never on that piece and the sub-interval ends were not checked.
/// A law whose C_d·Re² rises there (C_d 0.5 → 0.45 over Re 1e5 → 2e5; d(C_d Re²)/dRe = 2 C_d Re
/// − 5e-7 Re² > 0 on the piece) puts it at Re = 1.5e5, in the 17th sub-interval, where C_d =
/// 0.475. For a sphere of radius 1 m (A = π m²) in air of ρ = 1 kg/m³, μ = 1.8e-5 Pa·s, that Re
/// is w = Re μ / (2 ρ r) = 1.35 m/s, and the net force that holds it is the drag
/// F = ½ ρ w² C_d A = ½ · 1.8225 · 0.475 · π = 1.359 82 N.
/// (Caught: `drag.rs:119` `(b − a) * k / n` → `(b − a) / k / n`, which never finds the
/// sub-interval and returns the upper piece's root, Re = 2e5.)
#[test]
fn a_latex_law_whose_drag_rises_through_the_transition_has_its_root_on_the_linear_piece() {
    let law = LatexDragLaw {
        cd_low: 0.5,
        cd_high: 0.45,
        re_transition: 1.0e5,
        re_width: 1.0e5,
    };
    let (rho, mu, r) = (1.0, 1.8e-5, 1.0);
    let area = PI * r * r;
    let (w, cd) = (1.35, 0.475);
    let force_n = 0.5 * rho * w * w * cd * area;
    assert!((force_n - 1.359_819).abs() < 1e-6, "hand value {force_n}");
    let t = terminal_speed(DragModel::Latex(law), 1.0, force_n, rho, r, area, mu);
    assert!((t.reynolds - 1.5e5).abs() < 1e-6, "Re {}", t.reynolds);
    assert!((t.speed_mps - w).abs() < 1e-10, "w {}", t.speed_mps);
    assert!((t.cd - cd).abs() < 1e-12, "C_d {}", t.cd);
}
