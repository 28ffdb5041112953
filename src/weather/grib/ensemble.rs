//! Flying on the members of an NWP ensemble (GEFS): the members chosen by the plan's
//! `[uncertainty] nwp_members`, one cube each on one shared grid description, behind the
//! [`Weather`] trait. Monte Carlo member `i` flies NWP member `i mod M` (M members chosen), so
//! the assignment depends on the member index alone and shards and their merge stay
//! byte-identical. The nominal flight (and every query that is not a member's) flies the
//! control (perturbation number 0) when it is chosen, else the first member chosen.

use std::path::PathBuf;

use chrono::{DateTime, Utc};

use super::{EnsembleMember, GfsWeather, build_members, members_of, scan_all};
use crate::error::{Error, Result};
use crate::plan::NwpMembers;
use crate::weather::cube::CropRegion;
use crate::weather::{
    AirState, Bracket, ColumnGrid, Needs, OutOfCoverage, SurfaceState, Weather, WeatherInfo,
};

/// The members of an NWP ensemble flown by one assessment (at least two).
#[derive(Debug)]
pub struct NwpEnsemble {
    /// In assignment order (the plan's list, or by perturbation number).
    members: Vec<(EnsembleMember, GfsWeather)>,
    /// Index into `members` of the nominal (control, else first) member.
    nominal: usize,
    info: WeatherInfo,
}

impl NwpEnsemble {
    /// The members, in assignment order.
    pub fn members(&self) -> impl Iterator<Item = (&EnsembleMember, &GfsWeather)> {
        self.members.iter().map(|(m, w)| (m, w))
    }

    /// Bytes of the members' fields, together (the grid description is held once).
    pub fn field_bytes(&self) -> usize {
        self.members
            .iter()
            .map(|(_, w)| w.cube().field_bytes())
            .sum()
    }

    fn nominal(&self) -> &GfsWeather {
        &self.members[self.nominal].1
    }
}

/// Load GFS / GEFS GRIB2 files for a flight: deterministic files (or one member, or the
/// members `nwp_members` narrows to one) give a [`GfsWeather`]; two or more members chosen give
/// an [`NwpEnsemble`]. `plan_file` names the plan in the errors about `nwp_members`: a number
/// not in the files, members chosen from deterministic files, `"none"` without a control.
pub fn load_gfs_ensemble(
    paths: &[PathBuf],
    crop: Option<&CropRegion>,
    run: Option<DateTime<Utc>>,
    choice: &NwpMembers,
    plan_file: &str,
) -> Result<Box<dyn Weather>> {
    const KEY: &str = "uncertainty.nwp_members";
    let scans = scan_all(paths)?;
    let found = members_of(&scans)?;
    let ens: Vec<EnsembleMember> = found.iter().flatten().copied().collect();
    let numbers = || {
        ens.iter()
            .map(|m| m.perturbation.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let chosen: Vec<Option<EnsembleMember>> = match choice {
        NwpMembers::All => found.clone(),
        _ if ens.is_empty() => {
            if let NwpMembers::List(_) = choice {
                return Err(Error::input(
                    plan_file,
                    KEY,
                    "the weather files hold no NWP ensemble members (deterministic fields): \
                     leave nwp_members out or set it to \"all\"",
                ));
            }
            found.clone()
        }
        NwpMembers::None => match ens.iter().find(|m| m.perturbation == 0) {
            Some(c) => vec![Some(*c)],
            None => {
                return Err(Error::input(
                    plan_file,
                    KEY,
                    format!(
                        "\"none\" flies the control (perturbation number 0), and the weather \
                         files hold no control, only members {}: list the member to fly",
                        numbers()
                    ),
                ));
            }
        },
        NwpMembers::List(list) => {
            let mut out = Vec::with_capacity(list.len());
            for n in list {
                match ens.iter().find(|m| u32::from(m.perturbation) == *n) {
                    Some(m) => out.push(Some(*m)),
                    None => {
                        return Err(Error::input(
                            plan_file,
                            KEY,
                            format!(
                                "member {n} is not in the weather files, which hold members {}",
                                numbers()
                            ),
                        ));
                    }
                }
            }
            out
        }
    };
    // Two or more members: each held in 16-bit fixed point (Cube::compact; issue 14's memory).
    let compact = chosen.len() >= 2;
    let mut built = build_members(&scans, chosen, crop, run, compact)?;
    if built.len() < 2 {
        // One member (or deterministic files): a deterministic run on that field.
        return match built.pop() {
            Some((_, w)) => Ok(Box::new(w)),
            None => Err(Error::input(
                super::files_label(&scans),
                "isobaric fields",
                "no usable isobaric fields",
            )),
        };
    }
    let members: Vec<(EnsembleMember, GfsWeather)> = built
        .into_iter()
        .map(|(m, w)| m.map(|m| (m, w)))
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| Error::Internal("a deterministic field among the members".into()))?;
    let nominal = members
        .iter()
        .position(|(m, _)| m.perturbation == 0)
        .unwrap_or(0);
    let (m0, w0) = &members[nominal];
    let mut info = w0.info();
    info.files = members
        .iter()
        .flat_map(|(_, w)| w.info.files.iter().cloned())
        .fold(Vec::new(), |mut acc, f| {
            if !acc.contains(&f) {
                acc.push(f);
            }
            acc
        });
    let rounding = members
        .iter()
        .filter_map(|(_, w)| w.cube().compact_max_rounding())
        .reduce(|a, b| std::array::from_fn(|f| a[f].max(b[f])));
    let compact = members
        .iter()
        .filter(|(_, w)| w.cube().is_compact())
        .count();
    // Three significant digits (0 when a field is held exactly, e.g. uniform).
    let sig = |x: f64| {
        if x > 0.0 {
            format!("{x:.*}", (2 - x.log10().floor() as i64).max(0) as usize)
        } else {
            "0".to_string()
        }
    };
    let held = match rounding {
        Some([z, u, v, t]) => format!(
            "fields {}held in 16-bit fixed point (largest rounding {} m, {} m/s, {} K)",
            if compact < members.len() {
                format!("of {compact} of the members ")
            } else {
                String::new()
            },
            sig(z),
            sig(u.max(v)),
            sig(t)
        ),
        None => "fields held as f32".to_string(),
    };
    info.description = format!(
        "NWP ensemble of {} members (perturbation numbers {}), Monte Carlo member i flies member \
         i mod {}, {held}; nominal flight on {}: {}",
        members.len(),
        members
            .iter()
            .map(|(m, _)| m.perturbation.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        members.len(),
        m0.describe(),
        info.description
    );
    Ok(Box::new(NwpEnsemble {
        members,
        nominal,
        info,
    }))
}

impl Weather for NwpEnsemble {
    fn air(
        &self,
        time_unix_s: f64,
        lat_deg: f64,
        lon_deg: f64,
        alt_m: f64,
    ) -> std::result::Result<AirState, OutOfCoverage> {
        self.nominal().air(time_unix_s, lat_deg, lon_deg, alt_m)
    }

    fn surface(
        &self,
        time_unix_s: f64,
        lat_deg: f64,
        lon_deg: f64,
    ) -> std::result::Result<SurfaceState, OutOfCoverage> {
        self.nominal().surface(time_unix_s, lat_deg, lon_deg)
    }

    fn sample(
        &self,
        bracket: &mut Bracket,
        time_unix_s: f64,
        lat_deg: f64,
        lon_deg: f64,
        alt_m: f64,
        needs: Needs,
    ) -> std::result::Result<(AirState, Option<SurfaceState>), OutOfCoverage> {
        self.nominal()
            .sample(bracket, time_unix_s, lat_deg, lon_deg, alt_m, needs)
    }

    fn columns(&self) -> ColumnGrid {
        self.nominal().columns()
    }

    fn info(&self) -> WeatherInfo {
        self.info.clone()
    }

    fn nwp_members(&self) -> Vec<u32> {
        self.members
            .iter()
            .map(|(m, _)| u32::from(m.perturbation))
            .collect()
    }

    fn member_weather(&self, member: u64) -> Option<&dyn Weather> {
        let m = self.members.len() as u64;
        self.members
            .get((member % m) as usize)
            .map(|(_, w)| w as &dyn Weather)
    }
}
