//! The built-in balloon table: Kaymont, Hwoyee and Pawan latex balloons (envelope mass, nominal
//! burst diameter, drag coefficient) under short codes (`k1500`, `h1200`, `p800`), and the text of
//! `habrisk balloons`.
//!
//! Source: the balloon data of the CUSF burst calculator (Cambridge University Spaceflight,
//! `cuspaceflight/habhub` burst calculator, which takes them from the manufacturers' data sheets:
//! Kaymont, Hwoyee 2024 values, Pawan), re-typed from `shared/data/balloons/balloons.csv`; the
//! test `tests/physics_real_data.rs` checks every row against that file. The drag coefficient is
//! the constant C_d the calculator uses for its ascent rate; habrisk's default drag is the Conner
//! & Arena C_d(Re) (plan key `balloon.drag`), so the column is shown for comparison and used only
//! by [`BalloonType::cusf_drag`].

use crate::plan::DragChoice;

/// Who makes a balloon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Manufacturer {
    Kaymont,
    Hwoyee,
    Pawan,
}

impl Manufacturer {
    pub fn name(&self) -> &'static str {
        match self {
            Manufacturer::Kaymont => "Kaymont",
            Manufacturer::Hwoyee => "Hwoyee",
            Manufacturer::Pawan => "Pawan",
        }
    }
}

/// One row of the table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BalloonType {
    pub manufacturer: Manufacturer,
    /// The code a plan names (`balloon.type`).
    pub code: &'static str,
    /// Envelope mass, kg.
    pub mass_kg: f64,
    /// Nominal (manufacturer) burst diameter, m.
    pub burst_diameter_m: f64,
    /// The CUSF burst calculator's constant drag coefficient.
    pub drag_coefficient: f64,
}

impl BalloonType {
    /// The calculator's constant C_d as a plan drag choice.
    pub fn cusf_drag(&self) -> DragChoice {
        DragChoice::Constant(self.drag_coefficient)
    }
}

const fn bt(
    manufacturer: Manufacturer,
    code: &'static str,
    mass_g: f64,
    burst_diameter_m: f64,
    drag_coefficient: f64,
) -> BalloonType {
    BalloonType {
        manufacturer,
        code,
        mass_kg: mass_g / 1000.0,
        burst_diameter_m,
        drag_coefficient,
    }
}

/// manufacturer, code, mass g, burst diameter m, C_d (CUSF burst calculator data).
static TABLE: [BalloonType; 37] = [
    bt(Manufacturer::Kaymont, "k50", 50.0, 0.88, 0.25),
    bt(Manufacturer::Kaymont, "k100", 100.0, 1.96, 0.25),
    bt(Manufacturer::Kaymont, "k150", 150.0, 2.52, 0.25),
    bt(Manufacturer::Kaymont, "k200", 200.0, 3.0, 0.25),
    bt(Manufacturer::Kaymont, "k300", 300.0, 3.78, 0.25),
    bt(Manufacturer::Kaymont, "k350", 350.0, 4.12, 0.25),
    bt(Manufacturer::Kaymont, "k600", 600.0, 6.02, 0.3),
    bt(Manufacturer::Kaymont, "k800", 800.0, 7.0, 0.3),
    bt(Manufacturer::Kaymont, "k1000", 1000.0, 7.86, 0.3),
    bt(Manufacturer::Kaymont, "k1200", 1200.0, 8.63, 0.25),
    bt(Manufacturer::Kaymont, "k1500", 1500.0, 9.44, 0.25),
    bt(Manufacturer::Kaymont, "k1600", 1600.0, 9.71, 0.25),
    bt(Manufacturer::Kaymont, "k1800", 1800.0, 9.98, 0.25),
    bt(Manufacturer::Kaymont, "k2000", 2000.0, 10.54, 0.25),
    bt(Manufacturer::Kaymont, "k3000", 3000.0, 13.0, 0.25),
    bt(Manufacturer::Kaymont, "k4000", 4000.0, 15.06, 0.25),
    bt(Manufacturer::Hwoyee, "h100", 100.0, 2.0, 0.25),
    bt(Manufacturer::Hwoyee, "h200", 200.0, 2.97, 0.25),
    bt(Manufacturer::Hwoyee, "h300", 300.0, 4.3, 0.25),
    bt(Manufacturer::Hwoyee, "h350", 350.0, 4.8, 0.25),
    bt(Manufacturer::Hwoyee, "h500", 500.0, 5.8, 0.25),
    bt(Manufacturer::Hwoyee, "h600", 600.0, 6.5, 0.3),
    bt(Manufacturer::Hwoyee, "h750", 750.0, 6.9, 0.3),
    bt(Manufacturer::Hwoyee, "h800", 800.0, 7.0, 0.3),
    bt(Manufacturer::Hwoyee, "h1000", 1000.0, 8.0, 0.3),
    bt(Manufacturer::Hwoyee, "h1200", 1200.0, 9.1, 0.25),
    bt(Manufacturer::Hwoyee, "h1600", 1600.0, 10.0, 0.25),
    bt(Manufacturer::Hwoyee, "h2000", 2000.0, 11.0, 0.25),
    bt(Manufacturer::Hwoyee, "h3000", 3000.0, 12.0, 0.25),
    bt(Manufacturer::Pawan, "p100", 100.0, 1.6, 0.25),
    bt(Manufacturer::Pawan, "p350", 350.0, 4.0, 0.25),
    bt(Manufacturer::Pawan, "p600", 600.0, 5.8, 0.3),
    bt(Manufacturer::Pawan, "p800", 800.0, 6.6, 0.3),
    bt(Manufacturer::Pawan, "p900", 900.0, 7.0, 0.3),
    bt(Manufacturer::Pawan, "p1200", 1200.0, 8.0, 0.25),
    bt(Manufacturer::Pawan, "p1600", 1600.0, 9.5, 0.25),
    bt(Manufacturer::Pawan, "p2000", 2000.0, 10.2, 0.25),
];

/// Every built-in balloon, in table order (manufacturer, then mass).
pub fn table() -> &'static [BalloonType] {
    &TABLE
}

/// The balloon with a code (exact, case-insensitive), if any.
pub fn lookup(code: &str) -> Option<&'static BalloonType> {
    TABLE
        .iter()
        .find(|b| b.code.eq_ignore_ascii_case(code.trim()))
}

/// The table as `habrisk balloons` prints it.
pub fn balloons_table_text() -> String {
    let mut out = String::from("code    manufacturer  mass (g)  burst diameter (m)  Cd (CUSF)\n");
    for b in &TABLE {
        out.push_str(&format!(
            "{:<7} {:<13} {:>8.0}  {:>18.2}  {:>9.2}\n",
            b.code,
            b.manufacturer.name(),
            b.mass_kg * 1000.0,
            b.burst_diameter_m,
            b.drag_coefficient
        ));
    }
    out.push_str(
        "Source: CUSF burst calculator balloon data (manufacturers' figures). Use the code as \
         `type` in [balloon]; `mass` and `burst_diameter` override it.\n",
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_finds_codes_of_each_maker() {
        let k = lookup("k1500").map(|b| (b.mass_kg, b.burst_diameter_m));
        assert_eq!(k, Some((1.5, 9.44)));
        assert_eq!(lookup("H1200").map(|b| b.burst_diameter_m), Some(9.1));
        assert_eq!(
            lookup("p800").map(|b| b.manufacturer),
            Some(Manufacturer::Pawan)
        );
        assert!(lookup("k1501").is_none());
    }

    #[test]
    fn codes_are_unique_and_values_physical() {
        for (i, a) in TABLE.iter().enumerate() {
            assert!(a.mass_kg > 0.0 && a.burst_diameter_m > 0.0 && a.drag_coefficient > 0.0);
            for b in &TABLE[i + 1..] {
                assert_ne!(a.code, b.code);
            }
        }
    }

    #[test]
    fn table_text_lists_every_row() {
        let text = balloons_table_text();
        assert_eq!(text.lines().count(), TABLE.len() + 2);
        assert!(text.contains("k1500   Kaymont           1500                9.44       0.25\n"));
    }
}
