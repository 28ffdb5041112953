//! The wind error field (paper V.B): for each latitude–longitude column of the weather grid a
//! direction offset θ ~ Normal(0, σ_θ) and a speed factor s ~ Normal(1, σ_s), the same at all
//! altitudes. The wind vector is rotated by θ (positive: clockwise seen from above, i.e. the
//! direction the wind blows towards veers) and scaled by s: (u, v) ↦ (a u + b v, a v − b u) with
//! a = s cos θ, b = s sin θ. Between columns habrisk interpolates a and b bilinearly (the
//! rotation–scaling itself, rather than θ and s separately): exact at every column, continuous,
//! equal to first order in θ, and it needs no trigonometry per evaluation (in a profile of the
//! standard profile, the per-evaluation `sin_cos` had been 11 % of the samples).
//!
//! The values of a column are a pure function of (seed, member, column) through a counter-based
//! hash (SplitMix64 finalisers, Steele, Lea & Flood 2014), so the field needs no storage, no
//! draw order, and gives the same numbers on any thread or shard.

use std::cell::Cell;

use crate::flight::integrator::WindPerturbation;
use crate::weather::ColumnGrid;

/// SplitMix64's output function (the finaliser of Steele, Lea & Flood 2014).
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit hash of a tuple of counters, one SplitMix64 round per word.
pub fn hash_counters(words: &[u64]) -> u64 {
    let mut h = 0x6a09_e667_f3bc_c908u64; // √2 fractional bits: an arbitrary non-zero start
    for &w in words {
        h = mix64(h.wrapping_add(0x9e37_79b9_7f4a_7c15).wrapping_add(w) ^ (h << 7));
    }
    h
}

/// A uniform number in (0, 1) from the top 53 bits of a hash (never 0, so ln is finite).
fn unit_open(h: u64) -> f64 {
    ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64
}

/// Two independent standard normals of one column by the Box–Muller transform.
pub fn column_normals(seed: u64, member: u64, i: i64, j: i64) -> (f64, f64) {
    let a = hash_counters(&[seed, member, i as u64, j as u64, 0]);
    let b = hash_counters(&[seed, member, i as u64, j as u64, 1]);
    let r = (-2.0 * unit_open(a).ln()).sqrt();
    let phi = std::f64::consts::TAU * unit_open(b);
    (r * phi.cos(), r * phi.sin())
}

/// A cell's south-west column index and its four corners' (a, b) = (s cos θ, s sin θ).
type CellCorners = (i64, i64, [(f64, f64); 4]);

/// The wind error field of one member.
pub struct WindErrorField {
    seed: u64,
    member: u64,
    grid: ColumnGrid,
    /// Number of columns around a parallel, to wrap column indices at the antimeridian.
    columns_around: i64,
    sd_direction_rad: f64,
    sd_speed: f64,
    /// The last cell's corner values (i₀, j₀, [(a, b); 4]): a balloon stays in one cell for many
    /// steps, so the hashes and the trigonometry are computed once per cell.
    cache: Cell<Option<CellCorners>>,
}

impl WindErrorField {
    pub fn new(
        seed: u64,
        member: u64,
        grid: ColumnGrid,
        sd_direction_deg: f64,
        sd_speed: f64,
    ) -> Self {
        let around = (360.0 / grid.dlon_deg).round();
        WindErrorField {
            seed,
            member,
            grid,
            columns_around: if around >= 1.0 { around as i64 } else { 1 },
            sd_direction_rad: sd_direction_deg.to_radians(),
            sd_speed,
            cache: Cell::new(None),
        }
    }

    /// Direction offset θ (rad) and speed factor s of column (i, j).
    pub fn column(&self, i: i64, j: i64) -> (f64, f64) {
        let (z0, z1) = column_normals(self.seed, self.member, i, j.rem_euclid(self.columns_around));
        (self.sd_direction_rad * z0, 1.0 + self.sd_speed * z1)
    }

    /// The rotation–scaling (a, b) = (s cos θ, s sin θ) of column (i, j).
    fn column_factor(&self, i: i64, j: i64) -> (f64, f64) {
        let (theta, s) = self.column(i, j);
        let (sin, cos) = theta.sin_cos();
        (s * cos, s * sin)
    }

    /// Direction offset (rad) and speed factor at a point (θ = atan2(b, a), s = |(a, b)|).
    pub fn at(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let (a, b) = self.factor(lat_deg, lon_deg);
        (b.atan2(a), a.hypot(b))
    }

    /// The interpolated rotation–scaling (a, b) at a point.
    fn factor(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let x = (lon_deg - self.grid.lon0_deg) / self.grid.dlon_deg;
        let y = (lat_deg - self.grid.lat0_deg) / self.grid.dlat_deg;
        let (i0, j0) = (y.floor() as i64, x.floor() as i64);
        let (fy, fx) = (y - i0 as f64, x - j0 as f64);
        let corners = match self.cache.get() {
            Some((ci, cj, c)) if ci == i0 && cj == j0 => c,
            _ => {
                let c = [
                    self.column_factor(i0, j0),
                    self.column_factor(i0, j0 + 1),
                    self.column_factor(i0 + 1, j0),
                    self.column_factor(i0 + 1, j0 + 1),
                ];
                self.cache.set(Some((i0, j0, c)));
                c
            }
        };
        let bilinear = |f: fn(&(f64, f64)) -> f64| {
            let south = f(&corners[0]) * (1.0 - fx) + f(&corners[1]) * fx;
            let north = f(&corners[2]) * (1.0 - fx) + f(&corners[3]) * fx;
            south * (1.0 - fy) + north * fy
        };
        (bilinear(|c| c.0), bilinear(|c| c.1))
    }
}

impl WindPerturbation for WindErrorField {
    fn perturb(&self, lat_deg: f64, lon_deg: f64, east: f64, north: f64) -> (f64, f64) {
        let (theta, s) = self.at(lat_deg, lon_deg);
        let (sin, cos) = theta.sin_cos();
        // Clockwise rotation by θ of the vector (east, north).
        (
            s * (east * cos + north * sin),
            s * (north * cos - east * sin),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_standard_normal() {
        let n = 20_000;
        let (mut s, mut s2, mut c) = (0.0, 0.0, 0.0);
        for k in 0..n {
            let (a, b) = column_normals(7, 3, k / 100, k % 100);
            s += a + b;
            s2 += a * a + b * b;
            c += a * b;
        }
        let m = s / (2 * n) as f64;
        let var = s2 / (2 * n) as f64 - m * m;
        assert!(m.abs() < 0.02, "mean {m}");
        assert!((var - 1.0).abs() < 0.03, "var {var}");
        assert!((c / n as f64).abs() < 0.03, "correlation");
    }

    #[test]
    fn the_field_is_a_pure_function_of_seed_member_and_column() {
        let f = WindErrorField::new(1, 5, ColumnGrid::HALF_DEGREE, 5.0, 0.05);
        let g = WindErrorField::new(1, 5, ColumnGrid::HALF_DEGREE, 5.0, 0.05);
        // Visit in different orders: same values.
        let a1 = f.at(39.1, -76.9);
        let _ = f.at(10.0, 10.0);
        let b = g.at(10.0, 10.0);
        assert_eq!(g.at(39.1, -76.9), a1);
        assert_eq!(f.at(10.0, 10.0), b);
        assert_ne!(
            WindErrorField::new(1, 6, ColumnGrid::HALF_DEGREE, 5.0, 0.05).at(39.1, -76.9),
            a1
        );
    }

    #[test]
    fn at_a_column_the_field_takes_the_columns_values_and_is_continuous_between() {
        let f = WindErrorField::new(2, 0, ColumnGrid::HALF_DEGREE, 5.0, 0.05);
        let (z0, z1) = column_normals(2, 0, 78, (-154i64).rem_euclid(720));
        let (t, s) = f.at(39.0, -77.0);
        assert!((t - 5f64.to_radians() * z0).abs() < 1e-12);
        assert!((s - (1.0 + 0.05 * z1)).abs() < 1e-12);
        let (t1, _) = f.at(39.0, -77.0 + 1e-9);
        assert!((t1 - t).abs() < 1e-6);
    }

    #[test]
    fn rotation_keeps_the_speed_times_the_factor() {
        let f = WindErrorField::new(3, 1, ColumnGrid::HALF_DEGREE, 5.0, 0.05);
        let (theta, s) = f.at(39.2, -77.3);
        let (u, v) = f.perturb(39.2, -77.3, 10.0, 0.0);
        assert!(((u * u + v * v).sqrt() - 10.0 * s).abs() < 1e-9);
        // A west wind (blowing east) veered clockwise by θ > 0 gains a southward component.
        assert!((v.atan2(u) + theta).abs() < 1e-12);
        // Zero spread: identity.
        let id = WindErrorField::new(3, 1, ColumnGrid::HALF_DEGREE, 0.0, 0.0);
        assert_eq!(id.perturb(39.2, -77.3, 10.0, -3.0), (10.0, -3.0));
    }

    #[test]
    fn column_indices_wrap_at_the_antimeridian() {
        let f = WindErrorField::new(4, 2, ColumnGrid::HALF_DEGREE, 5.0, 0.05);
        let a = f.at(10.0, 180.0);
        let b = f.at(10.0, -180.0);
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12);
    }
}
