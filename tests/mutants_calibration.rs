//! Tests written for mutants that the sampled `cargo-mutants` runs of `src/physics/calibration*`
//! found alive (docs/testing.md, "Mutation testing"). Each states the mutant it catches and
//! takes its expected value from outside the program (a hand calculation, the documented
//! provenance), not from the program's own output.

use habrisk::physics::calibration::Calibration;
use habrisk::plan::FlightPlan;

const PLAN: &str = "[launch]\ntime = \"2026-05-02T14:00:00Z\"\nlatitude = 39.6\nlongitude = -104.0\n\
    altitude = 1600.0\n[balloon]\ntype = \"k1500\"\ngas = \"hydrogen\"\nneck_lift = 3.4\n\
    [payload]\nmass = 2.6\n[parachute]\ntype = \"rocketman-12ft\"\n";

/// A plan that names no calibration flies the shipped EOSS fit, and the report's assumptions
/// line says where its numbers come from: docs/validation.md fits it on 78 EOSS flights
/// (EOSS-291 … 369, EOSS-300 left out). (Caught: the "delete field `source`" mutant of
/// `Calibration::shipped`, physics/calibration.rs:69 — was :65 — which left the provenance
/// empty, so the report named no source.)
#[test]
fn a_plan_without_a_calibration_reports_the_eoss_provenance() {
    let plan = FlightPlan::parse(PLAN, "p.toml".as_ref()).unwrap();
    let c = &plan.calibration;
    assert!(c.source.contains("78 EOSS flights"), "{:?}", c.source);
    assert!(c.source.contains("EOSS-291…369"), "{:?}", c.source);
    let line = c.describe();
    assert!(line.ends_with(&format!("; {}", c.source)), "{line}");
    assert_eq!(*c, Calibration::shipped());
}
