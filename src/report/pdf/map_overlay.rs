//! What the map draws over its layers: the NWP members' landing clusters (issue 14) and the
//! legend's entries.

use super::map_page::MapFrame;
use super::*;
use crate::ensemble::nwp::NwpBreakdown;

/// Colours of the NWP members' clusters, in turn (a qualitative palette, Okabe & Ito 2008,
/// "Color universal design": told apart with every common colour-vision deficiency).
const CLUSTER: [Rgb3; 7] = [
    (0.0, 0.45, 0.70),
    (0.84, 0.37, 0.0),
    (0.0, 0.62, 0.45),
    (0.80, 0.47, 0.65),
    (0.34, 0.71, 0.91),
    (0.90, 0.62, 0.0),
    (0.35, 0.35, 0.35),
];

/// Draws every NWP member's landing cluster: a dot at its landing centroid, a circle whose
/// radius is its rms landing distance from that centroid (the square root of its within-member
/// variance, [`crate::ensemble::nwp`]), and its perturbation number beside the dot, so the map
/// shows which forecast lands where. Returns whether it drew any (members without landings
/// have no centroid).
pub(super) fn nwp_clusters(c: &mut Canvas, frame: &MapFrame, b: &NwpBreakdown) -> bool {
    let pt_per_m = f64::from(super::map_page::MAP_W) / frame.view.extent.width();
    let mut any = false;
    for (n, m) in b.members.iter().enumerate() {
        let (Some(lat), Some(lon)) = (m.landing_center_lat_deg, m.landing_center_lon_deg) else {
            continue;
        };
        any = true;
        let colour = CLUSTER[n % CLUSTER.len()];
        let (x, y) = frame.xy(lat, lon);
        if let Some(v) = m.within_variance_km2 {
            let r = (v.max(0.0).sqrt() * 1000.0 * pt_per_m) as f32;
            c.stroke(colour, 0.9);
            c.circle(x, y, r.max(1.5), PaintMode::Stroke);
        }
        c.fill(colour);
        c.circle(x, y, 1.6, PaintMode::Fill);
        c.text(
            x + 2.5,
            y + 1.5,
            BuiltinFont::HelveticaBold,
            6.0,
            colour,
            &m.nwp_member.to_string(),
        );
    }
    any
}

/// One entry of the map's legend.
pub(super) enum LegendEntry {
    Swatch(Rgb3, String),
    Line(Rgb3, f32, String),
    Launch,
    Cross(String),
    Arrow(String),
    Ring(String),
}

impl LegendEntry {
    pub(super) fn label(&self) -> &str {
        match self {
            LegendEntry::Swatch(_, l)
            | LegendEntry::Line(_, _, l)
            | LegendEntry::Cross(l)
            | LegendEntry::Arrow(l)
            | LegendEntry::Ring(l) => l,
            LegendEntry::Launch => "launch",
        }
    }
    pub(super) fn draw(&self, c: &mut Canvas, x: f32, y: f32) {
        match self {
            LegendEntry::Swatch(fill, _) => {
                c.fill(*fill);
                c.rect(x, y - 1.0, 12.0, 8.0, PaintMode::Fill);
            }
            LegendEntry::Line(colour, width, _) => {
                c.stroke(*colour, *width);
                c.polyline(&[(x, y + 3.0), (x + 12.0, y + 3.0)]);
            }
            LegendEntry::Launch => {
                c.fill(BLACK);
                c.polygon(
                    &[vec![
                        (x + 1.0, y - 1.0),
                        (x + 11.0, y - 1.0),
                        (x + 6.0, y + 8.0),
                    ]],
                    PaintMode::Fill,
                );
            }
            LegendEntry::Cross(_) => {
                c.stroke((0.95, 0.45, 0.0), 0.8);
                c.polyline(&[(x + 3.0, y), (x + 9.0, y + 6.0)]);
                c.polyline(&[(x + 3.0, y + 6.0), (x + 9.0, y)]);
            }
            LegendEntry::Ring(_) => {
                c.stroke(CLUSTER[0], 0.9);
                c.circle(x + 6.0, y + 3.0, 4.5, PaintMode::Stroke);
                c.fill(CLUSTER[0]);
                c.circle(x + 6.0, y + 3.0, 1.2, PaintMode::Fill);
            }
            LegendEntry::Arrow(_) => {
                c.stroke(RESTRICTED, 1.2);
                c.fill(RESTRICTED);
                c.polyline(&[(x, y + 3.0), (x + 8.0, y + 3.0)]);
                c.polygon(
                    &[vec![(x + 12.0, y + 3.0), (x + 7.0, y + 6.0), (x + 7.0, y)]],
                    PaintMode::Fill,
                );
            }
        }
        c.text(
            x + 16.0,
            y,
            BuiltinFont::Helvetica,
            7.5,
            BLACK,
            self.label(),
        );
    }
}
