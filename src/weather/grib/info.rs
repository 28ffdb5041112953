//! `habrisk weather info`: a human summary of GRIB2 files and what is missing for a flight.

use super::*;

/// A human summary of GRIB2 files for `habrisk weather info FILE...`: run, fields, levels, valid
/// times, grid, coverage box, and what is missing for a flight. Unreadable files are an error;
/// files that are readable but not enough for a flight are described, with the reason.
pub fn weather_info(paths: &[PathBuf]) -> Result<String> {
    use std::fmt::Write as _;
    let scans = scan_all(paths)?;
    let mut out = String::new();
    for s in &scans {
        let _ = writeln!(
            out,
            "{}: {} message{}, {} field{}",
            s.path.display(),
            s.messages,
            if s.messages == 1 { "" } else { "s" },
            s.fields.len(),
            if s.fields.len() == 1 { "" } else { "s" }
        );
    }
    for s in &scans {
        for note in &s.skipped {
            let _ = writeln!(out, "{}: warning: {note}", s.path.display());
        }
    }
    let fields: Vec<&FieldMeta> = scans.iter().flat_map(|s| &s.fields).collect();
    let mut runs: BTreeMap<DateTime<Utc>, usize> = BTreeMap::new();
    for f in &fields {
        *runs.entry(f.run).or_default() += 1;
    }
    let run_list: Vec<String> = runs
        .iter()
        .map(|(r, n)| format!("{} ({n} fields)", r.to_rfc3339()))
        .collect();
    let _ = writeln!(
        out,
        "run{}: {}",
        if runs.len() == 1 { "" } else { "s" },
        run_list.join(", ")
    );
    // Per variable: levels and valid times.
    for v in VARS {
        let mut levels: Vec<i64> = Vec::new();
        let mut times: Vec<i64> = Vec::new();
        for f in &fields {
            if let Kind::Isobaric(fv, p) = f.kind
                && fv == v
            {
                levels.push(pkey(p));
                times.push(f.valid_unix_s);
            }
        }
        levels.sort_unstable_by(|a, b| b.cmp(a));
        levels.dedup();
        times.sort_unstable();
        times.dedup();
        if levels.is_empty() {
            let _ = writeln!(out, "{:<5} isobaric: none", v.name());
        } else {
            let _ = writeln!(
                out,
                "{:<5} isobaric: {} level{} {}–{} hPa, {} valid time{}",
                v.name(),
                levels.len(),
                if levels.len() == 1 { "" } else { "s" },
                fmt_num(levels[0] as f64 / 100_000.0),
                fmt_num(levels[levels.len() - 1] as f64 / 100_000.0),
                times.len(),
                if times.len() == 1 { "" } else { "s" }
            );
        }
    }
    for (kind, label) in [
        (Kind::Terrain, "surface HGT (terrain)"),
        (Kind::Albedo, "surface albedo"),
        (Kind::GroundTemperature, "ground temperature"),
    ] {
        let n = fields.iter().filter(|f| f.kind == kind).count();
        let _ = writeln!(
            out,
            "{label}: {}",
            if n == 0 {
                "absent".to_string()
            } else {
                format!("{n} field{}", if n == 1 { "" } else { "s" })
            }
        );
    }
    let other = fields.iter().filter(|f| f.kind == Kind::Other).count();
    if other > 0 {
        let _ = writeln!(out, "other fields (not used): {other}");
    }
    let mut drts: Vec<u16> = fields.iter().map(|f| f.drt).collect();
    drts.sort_unstable();
    drts.dedup();
    let d: Vec<String> = drts.iter().map(|d| format!("5.{d}")).collect();
    let mut pdts: Vec<u16> = fields.iter().map(|f| f.pdt).collect();
    pdts.sort_unstable();
    pdts.dedup();
    let p: Vec<String> = pdts.iter().map(|d| format!("4.{d}")).collect();
    let _ = writeln!(
        out,
        "packing: {}; product templates: {}",
        d.join(", "),
        p.join(", ")
    );
    let members = members_of(&scans);
    if let Ok(ms) = &members
        && ms.iter().any(Option::is_some)
    {
        let _ = writeln!(
            out,
            "NWP ensemble members ({}): {}",
            ms.len(),
            list_members(ms)
        );
    }
    let assembled = members.and_then(|ms| match ms.as_slice() {
        [] | [_] => assemble(&scans, None, ms.first().copied().flatten()),
        many => {
            // Every member must assemble on its own; the first one's grid, levels and times are
            // shown (the load refuses members that differ from it).
            let _ = writeln!(
                out,
                "a flight flies Monte Carlo member i on NWP member i mod {} ([uncertainty] \
                 nwp_members chooses; docs/weather.md \"NWP ensembles\")",
                many.len()
            );
            let mut first: Option<(Option<super::EnsembleMember>, Assembly)> = None;
            for m in many {
                let a = assemble(&scans, None, *m)?;
                if let Some((m0, a0)) = &first {
                    let name = |m: &Option<super::EnsembleMember>| {
                        m.map_or_else(String::new, |m| m.describe())
                    };
                    let what = if a.grid.describe() != a0.grid.describe() {
                        Some("grid")
                    } else if a.levels != a0.levels {
                        Some("isobaric levels")
                    } else if a.times != a0.times {
                        Some("valid times")
                    } else {
                        None
                    };
                    if let Some(what) = what {
                        return Err(Error::input(
                            files_label(&scans),
                            format!("ensemble {}", name(m)),
                            format!("its {what} differ from those of {}", name(m0)),
                        ));
                    }
                } else {
                    first = Some((*m, a));
                }
            }
            first
                .map(|f| f.1)
                .ok_or_else(|| Error::Internal("no member".into()))
        }
    });
    match assembled {
        Err(e) => {
            let reason = match &e {
                Error::Input { place, reason, .. } => format!("{place}: {reason}"),
                other => other.to_string(),
            };
            let _ = writeln!(out, "NOT USABLE FOR A FLIGHT: {reason}");
        }
        Ok(asm) => {
            let g = asm.grid;
            let _ = writeln!(out, "grid: {}", g.describe());
            let lat_n = g.south() + (g.nj - 1) as f64 * g.dlat.abs();
            let (w, e) = if g.is_global_in_lon() {
                (-180.0, 180.0)
            } else {
                (
                    g.west(),
                    wrap_lon(g.west() + (g.ni - 1) as f64 * g.dlon.abs()),
                )
            };
            let _ = writeln!(
                out,
                "coverage: lat {} to {}, lon {} to {}",
                deg_text(g.south(), 'N', 'S'),
                deg_text(lat_n, 'N', 'S'),
                deg_text(w, 'E', 'W'),
                deg_text(e, 'E', 'W')
            );
            let vt: Vec<String> = asm.times.iter().map(|t| rfc3339(*t)).collect();
            let _ = writeln!(out, "valid times ({}): {}", vt.len(), vt.join(", "));
            let lv: Vec<String> = asm.levels.iter().map(|p| fmt_num(p / 100.0)).collect();
            let _ = writeln!(out, "complete levels ({}, hPa): {}", lv.len(), lv.join(" "));
            let top = asm.levels[asm.levels.len() - 1];
            let _ = writeln!(
                out,
                "top level {} hPa is about {:.1} km (standard atmosphere): a balloon above it leaves \
                 coverage",
                fmt_num(top / 100.0),
                geometric_from_geopotential(pressure_altitude_m(top)) / 1000.0
            );
            let mut warnings = Vec::new();
            for (p, lacking) in &asm.dropped {
                let names: Vec<&str> = lacking.iter().map(|v| v.name()).collect();
                warnings.push(format!(
                    "{} hPa lacks {}: not used",
                    fmt_num(p / 100.0),
                    names.join(", ")
                ));
            }
            // A single valid time cannot fly: every launch it covers is at its last valid
            // time, which `assess` refuses (crate::forecast_end).
            let cannot_fly = (asm.times.len() < 2).then_some(
                "only one valid time: a flight needs forecast hours spanning its whole duration \
                 (e.g. f000..f024 every 3 h), and assess refuses a launch at the forecast's last \
                 valid time",
            );
            if asm.terrain.is_none() {
                warnings.push("no surface HGT: terrain taken as 0 m (sea level)".into());
            }
            if asm.levels[0] < 90_000.0 {
                warnings.push(format!(
                    "lowest level is {} hPa: flights below about {:.0} m leave coverage",
                    fmt_num(asm.levels[0] / 100.0),
                    pressure_altitude_m(asm.levels[0])
                        - crate::weather::cube::BELOW_LOWEST_MARGIN_M
                ));
            }
            if asm.other_runs > 0 {
                warnings.push(format!("{} fields of other runs ignored", asm.other_runs));
            }
            if let Some(why) = cannot_fly {
                let _ = writeln!(out, "usable for a flight: no: {why}");
                for w in warnings {
                    let _ = writeln!(out, "  - {w}");
                }
            } else if warnings.is_empty() {
                let _ = writeln!(out, "usable for a flight: yes");
            } else {
                let _ = writeln!(out, "usable for a flight: yes, with warnings:");
                for w in warnings {
                    let _ = writeln!(out, "  - {w}");
                }
            }
        }
    }
    Ok(out)
}

/// `28°N`, `86°W`: degrees for people, the sign as a hemisphere letter (the number as
/// `fmt_num` prints it).
fn deg_text(deg: f64, positive: char, negative: char) -> String {
    format!(
        "{}°{}",
        fmt_num(deg.abs()),
        if deg < 0.0 { negative } else { positive }
    )
}
