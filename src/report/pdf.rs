//! `report.pdf` with printpdf 0.12: decision page, map, distributions, assumptions and
//! provenance with the prelaunch notice. Built-in fonts only (Helvetica, Courier), tables in
//! fixed columns. Deterministic: fixed resource names, fixed dates, and a document /ID derived
//! from the content, so the same [`ReportData`] always gives the same bytes.
//!
//! printpdf's `Rect`, `Point`, `Polygon`, `Line` clash with geo's, so all PDF drawing is here.

use printpdf::{
    BuiltinFont, Color, ExtendedGraphicsState, ExtendedGraphicsStateId, Line, LinePoint, Mm, Op,
    PaintMode, PdfDocument, PdfFontHandle, PdfPage, PdfSaveOptions, Point, Polygon, PolygonRing,
    Pt, RawImage, RawImageData, RawImageFormat, Rect, Rgb, TextItem, WindingOrder, XObject,
    XObjectId, XObjectTransform,
};

use crate::outcome::{Decision, EventEstimate, FlightStatus, ZoneKind};
use crate::report::map::{
    HeatMap, LocalProjection, MapView, bbox_meets, graticule_step_deg, nice_step, runs_near,
    scale_bar_m,
};
use crate::report::model::{PrelaunchNotice, ReportData};

/// A4 portrait, pt (1 mm = 72 / 25.4 pt).
const PAGE_W: f32 = 595.276;
const PAGE_H: f32 = 841.89;
const MARGIN: f32 = 40.0;
const CONTENT_W: f32 = PAGE_W - 2.0 * MARGIN;
/// Lowest baseline of flowing text (above the footer).
const BOTTOM: f32 = 60.0;

const GS_ZONE_FILL: &str = "GSzonefill";
const GS_SAMPLE: &str = "GSsample";
const IMG_HEAT: &str = "IMheatmap";

type Rgb3 = (f32, f32, f32);
const BLACK: Rgb3 = (0.0, 0.0, 0.0);
const WHITE: Rgb3 = (1.0, 1.0, 1.0);
const GREY: Rgb3 = (0.45, 0.45, 0.45);
const LIGHT_GREY: Rgb3 = (0.8, 0.8, 0.8);
const GO_GREEN: Rgb3 = (0.08, 0.55, 0.2);
const NOGO_RED: Rgb3 = (0.8, 0.07, 0.07);
const AMBER: Rgb3 = (0.96, 0.66, 0.0);
const RESTRICTED: Rgb3 = (0.86, 0.16, 0.16);
const NO_LANDING: Rgb3 = (0.15, 0.4, 0.85);
const SAMPLE: Rgb3 = (0.25, 0.35, 0.6);

/// Adobe Core 14 AFM advance widths of Helvetica for ASCII 32..=126, in 1/1000 em
/// (Helvetica.afm, Adobe Font Metrics 4.1). Used to centre and wrap text; other characters
/// count as 556.
const HELVETICA_WIDTHS: [u16; 95] = [
    278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278, 556, 556, 556,
    556, 556, 556, 556, 556, 556, 556, 278, 278, 584, 584, 584, 556, 1015, 667, 667, 722, 722, 667,
    611, 778, 722, 278, 500, 667, 556, 833, 722, 778, 667, 778, 722, 667, 611, 722, 667, 944, 667,
    667, 611, 278, 278, 278, 469, 556, 333, 556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500,
    222, 833, 556, 556, 556, 556, 333, 500, 278, 556, 500, 722, 500, 500, 500, 334, 260, 334, 584,
];

/// Approximate width of `s` in pt at `size` (Helvetica metrics; bold is about 6 % wider;
/// Courier is exactly 600/1000 em per character).
fn text_width(s: &str, font: BuiltinFont, size: f32) -> f32 {
    if matches!(
        font,
        BuiltinFont::Courier
            | BuiltinFont::CourierBold
            | BuiltinFont::CourierOblique
            | BuiltinFont::CourierBoldOblique
    ) {
        return s.chars().count() as f32 * 0.6 * size;
    }
    let em: u32 = s
        .chars()
        .map(|c| {
            let i = c as u32;
            if (32..=126).contains(&i) {
                u32::from(HELVETICA_WIDTHS[(i - 32) as usize])
            } else {
                556
            }
        })
        .sum();
    let bold = if matches!(
        font,
        BuiltinFont::HelveticaBold | BuiltinFont::HelveticaBoldOblique
    ) {
        1.06
    } else {
        1.0
    };
    em as f32 / 1000.0 * size * bold
}

/// Greedy word wrap to `width` pt.
fn wrap(s: &str, font: BuiltinFont, size: f32, width: f32) -> Vec<String> {
    let mut lines = Vec::new();
    for para in s.split('\n') {
        let mut line = String::new();
        for word in para.split_whitespace() {
            let candidate = if line.is_empty() {
                word.to_string()
            } else {
                format!("{line} {word}")
            };
            if text_width(&candidate, font, size) <= width || line.is_empty() {
                line = candidate;
            } else {
                lines.push(std::mem::take(&mut line));
                line = word.to_string();
            }
            // A single word wider than the line (a long path or hash): cut it.
            while text_width(&line, font, size) > width && line.chars().count() > 1 {
                let mut cut = String::new();
                let mut rest = String::new();
                for c in line.chars() {
                    if rest.is_empty() && text_width(&format!("{cut}{c}"), font, size) <= width {
                        cut.push(c);
                    } else {
                        rest.push(c);
                    }
                }
                if cut.is_empty() {
                    break;
                }
                lines.push(cut);
                line = rest;
            }
        }
        lines.push(line);
    }
    lines
}

/// Drawing operations of one page.
#[derive(Default)]
struct Canvas {
    ops: Vec<Op>,
}

fn rgb(c: Rgb3) -> Color {
    Color::Rgb(Rgb::new(c.0, c.1, c.2, None))
}

fn pt(x: f32, y: f32) -> LinePoint {
    LinePoint {
        p: Point { x: Pt(x), y: Pt(y) },
        bezier: false,
    }
}

impl Canvas {
    fn fill(&mut self, c: Rgb3) {
        self.ops.push(Op::SetFillColor { col: rgb(c) });
    }
    fn stroke(&mut self, c: Rgb3, width: f32) {
        self.ops.push(Op::SetOutlineColor { col: rgb(c) });
        self.ops.push(Op::SetOutlineThickness { pt: Pt(width) });
    }
    fn text(&mut self, x: f32, y: f32, font: BuiltinFont, size: f32, colour: Rgb3, s: &str) {
        self.fill(colour);
        self.ops.push(Op::StartTextSection);
        self.ops.push(Op::SetFont {
            font: PdfFontHandle::Builtin(font),
            size: Pt(size),
        });
        self.ops.push(Op::SetTextCursor {
            pos: Point { x: Pt(x), y: Pt(y) },
        });
        self.ops.push(Op::ShowText {
            items: vec![TextItem::Text(s.to_string())],
        });
        self.ops.push(Op::EndTextSection);
    }
    fn text_centred(&mut self, cx: f32, y: f32, font: BuiltinFont, size: f32, c: Rgb3, s: &str) {
        let w = text_width(s, font, size);
        self.text(cx - 0.5 * w, y, font, size, c, s);
    }
    fn text_right(&mut self, rx: f32, y: f32, font: BuiltinFont, size: f32, c: Rgb3, s: &str) {
        let w = text_width(s, font, size);
        self.text(rx - w, y, font, size, c, s);
    }
    fn rect(&mut self, x: f32, y: f32, w: f32, h: f32, mode: PaintMode) {
        self.ops.push(Op::DrawRectangle {
            rectangle: Rect {
                x: Pt(x),
                y: Pt(y),
                width: Pt(w),
                height: Pt(h),
                mode: Some(mode),
                winding_order: Some(WindingOrder::NonZero),
            },
        });
    }
    fn polyline(&mut self, pts: &[(f32, f32)]) {
        if pts.len() < 2 {
            return;
        }
        self.ops.push(Op::DrawLine {
            line: Line {
                points: pts.iter().map(|&(x, y)| pt(x, y)).collect(),
                is_closed: false,
            },
        });
    }
    fn polygon(&mut self, rings: &[Vec<(f32, f32)>], mode: PaintMode) {
        let rings: Vec<PolygonRing> = rings
            .iter()
            .filter(|r| r.len() >= 3)
            .map(|r| PolygonRing {
                points: r.iter().map(|&(x, y)| pt(x, y)).collect(),
            })
            .collect();
        if rings.is_empty() {
            return;
        }
        self.ops.push(Op::DrawPolygon {
            polygon: Polygon {
                rings,
                mode,
                winding_order: WindingOrder::EvenOdd,
            },
        });
    }
    fn circle(&mut self, cx: f32, cy: f32, r: f32, mode: PaintMode) {
        let ring: Vec<(f32, f32)> = (0..20)
            .map(|i| {
                let a = i as f32 / 20.0 * std::f32::consts::TAU;
                (cx + r * a.cos(), cy + r * a.sin())
            })
            .collect();
        self.polygon(&[ring], mode);
    }
    fn save(&mut self) {
        self.ops.push(Op::SaveGraphicsState);
    }
    fn restore(&mut self) {
        self.ops.push(Op::RestoreGraphicsState);
    }
    fn clip_rect(&mut self, x: f32, y: f32, w: f32, h: f32) {
        self.rect(x, y, w, h, PaintMode::Clip);
    }
    fn graphics_state(&mut self, name: &str) {
        self.ops.push(Op::LoadGraphicsState {
            gs: ExtendedGraphicsStateId(name.to_string()),
        });
    }
}

/// Pages that flow text downwards with automatic page breaks.
struct Flow {
    pages: Vec<Canvas>,
    y: f32,
    heading: String,
}

impl Flow {
    fn new(heading: &str) -> Flow {
        let mut f = Flow {
            pages: Vec::new(),
            y: 0.0,
            heading: heading.to_string(),
        };
        f.new_page();
        f
    }
    fn new_page(&mut self) {
        let mut c = Canvas::default();
        let title = if self.pages.is_empty() {
            self.heading.clone()
        } else {
            format!("{} (continued)", self.heading)
        };
        c.text(
            MARGIN,
            PAGE_H - MARGIN - 14.0,
            BuiltinFont::HelveticaBold,
            14.0,
            BLACK,
            &title,
        );
        self.pages.push(c);
        self.y = PAGE_H - MARGIN - 36.0;
    }
    fn page(&mut self) -> &mut Canvas {
        if self.pages.is_empty() {
            self.new_page();
        }
        let n = self.pages.len();
        &mut self.pages[n - 1]
    }
    /// Make room for `h` pt, breaking the page if needed; returns the top y.
    fn need(&mut self, h: f32) -> f32 {
        if self.y - h < BOTTOM {
            self.new_page();
        }
        self.y
    }
    fn gap(&mut self, h: f32) {
        self.y -= h;
    }
    fn line(&mut self, x: f32, font: BuiltinFont, size: f32, colour: Rgb3, s: &str) {
        let lead = size * 1.3;
        let y = self.need(lead) - size;
        self.page().text(x, y, font, size, colour, s);
        self.y -= lead;
    }
    fn para(&mut self, x: f32, width: f32, font: BuiltinFont, size: f32, colour: Rgb3, s: &str) {
        for l in wrap(s, font, size, width) {
            self.line(x, font, size, colour, &l);
        }
    }
    fn section(&mut self, s: &str) {
        self.need(40.0);
        self.gap(6.0);
        self.line(MARGIN, BuiltinFont::HelveticaBold, 11.0, BLACK, s);
        self.gap(2.0);
    }
    /// A "label: value" line with the value wrapped in its column.
    fn field(&mut self, label: &str, value: &str, label_w: f32, size: f32) {
        let lead = size * 1.3;
        let mut first = true;
        if text_width(label, BuiltinFont::HelveticaBold, size) > label_w - 4.0 {
            // A label too long for its column gets a line of its own.
            for l in wrap(label, BuiltinFont::HelveticaBold, size, CONTENT_W) {
                self.line(MARGIN, BuiltinFont::HelveticaBold, size, BLACK, &l);
            }
            first = false;
        }
        let lines = wrap(value, BuiltinFont::Helvetica, size, CONTENT_W - label_w);
        for l in lines {
            let y = self.need(lead) - size;
            if first {
                self.page()
                    .text(MARGIN, y, BuiltinFont::HelveticaBold, size, BLACK, label);
                first = false;
            }
            self.page()
                .text(MARGIN + label_w, y, BuiltinFont::Helvetica, size, BLACK, &l);
            self.y -= lead;
        }
    }
}

fn decision_colour(d: Decision) -> Rgb3 {
    match d {
        Decision::Go => GO_GREEN,
        Decision::NoGo => NOGO_RED,
        Decision::Inconclusive => AMBER,
    }
}

fn fmt_est(e: &EventEstimate) -> String {
    format!("{:.4} [{:.4}, {:.4}]", e.p, e.lo, e.hi)
}

fn fmt_latlon(lat: f64, lon: f64) -> String {
    format!(
        "{:.4}°{} {:.4}°{}",
        lat.abs(),
        if lat >= 0.0 { "N" } else { "S" },
        lon.abs(),
        if lon >= 0.0 { "E" } else { "W" }
    )
}

fn fmt_duration(s: f64) -> String {
    if !s.is_finite() {
        return "unknown".to_string();
    }
    let total = s.round().max(0.0) as u64;
    format!(
        "{}:{:02}:{:02}",
        total / 3600,
        (total / 60) % 60,
        total % 60
    )
}

/// Pad or cut `s` to exactly `n` characters (Courier columns).
fn col(s: &str, n: usize) -> String {
    let mut out: String = s.chars().take(n).collect();
    while out.chars().count() < n {
        out.push(' ');
    }
    out
}

/// Page 1 (and continuation pages of a long zone table).
fn decision_pages(data: &ReportData) -> Vec<Canvas> {
    let mut f = Flow::new(&data.title);
    let dc = decision_colour(data.decision);
    // The banner.
    let top = f.need(90.0);
    {
        let c = f.page();
        c.fill(dc);
        c.rect(MARGIN, top - 80.0, CONTENT_W, 80.0, PaintMode::Fill);
        let fg = if data.decision == Decision::Inconclusive {
            BLACK
        } else {
            WHITE
        };
        c.text_centred(
            PAGE_W / 2.0,
            top - 58.0,
            BuiltinFont::HelveticaBold,
            48.0,
            fg,
            data.decision.as_str(),
        );
    }
    f.gap(88.0);
    let meaning = match data.decision {
        Decision::Go => {
            "GO: for every zone, the upper confidence bound of its event (counting every member of unknown fate as a hit) is at or below the zone's threshold."
        }
        Decision::NoGo => {
            "NO-GO: for at least one zone, the lower confidence bound of its event is above the zone's threshold."
        }
        Decision::Inconclusive => {
            "INCONCLUSIVE: neither GO nor NO-GO is shown at this confidence; more members (or fewer unknown ones) may decide."
        }
    };
    f.para(
        MARGIN,
        CONTENT_W,
        BuiltinFont::Helvetica,
        9.0,
        BLACK,
        meaning,
    );
    if data.synthetic_weather {
        f.gap(4.0);
        let top = f.need(34.0);
        let c = f.page();
        c.stroke(NOGO_RED, 2.5);
        c.rect(MARGIN, top - 30.0, CONTENT_W, 30.0, PaintMode::Stroke);
        c.text_centred(
            PAGE_W / 2.0,
            top - 20.0,
            BuiltinFont::HelveticaBold,
            14.0,
            NOGO_RED,
            "SYNTHETIC WEATHER — NOT VALID FOR A FLIGHT DECISION",
        );
        f.gap(36.0);
    }
    let unfilled = data.texts.unfilled();
    if !unfilled.is_empty() {
        f.para(
            MARGIN,
            CONTENT_W,
            BuiltinFont::HelveticaBold,
            9.0,
            (0.7, 0.4, 0.0),
            &format!(
                "Report template not filled in ({}): pass your own with --template FILE.",
                unfilled.join(", ")
            ),
        );
    }
    f.gap(6.0);
    let lw = 80.0;
    f.field(
        "Launch",
        &format!(
            "{}   {}   {:.0} m MSL",
            data.launch.time,
            fmt_latlon(data.launch.lat, data.launch.lon),
            data.launch.alt
        ),
        lw,
        9.0,
    );
    f.field("Balloon", &data.balloon, lw, 9.0);
    f.field("Payload", &data.payload, lw, 9.0);
    f.field("Weather", &data.weather, lw, 9.0);
    f.field(
        "Ensemble",
        &format!(
            "{} members, {} of unknown fate (counted against GO), seed {}",
            data.members, data.unknown, data.seed
        ),
        lw,
        9.0,
    );
    f.field(
        "Statistics",
        &format!(
            "p = k/N with a two-sided Wilson interval at {:.0} % confidence (display); decision bounds: one-sided Clopper-Pearson at level {:.2e} per zone (Bonferroni over the zones with a threshold).",
            data.confidence * 100.0,
            data.alpha_per_zone
        ),
        lw,
        9.0,
    );
    f.field("Operator", &data.texts.operator, lw, 9.0);
    f.field("Organization", &data.texts.organization, lw, 9.0);

    // The zone table, Courier 7.2 pt: 4.32 pt per character, 118 characters across.
    f.section("Zones");
    let size = 7.2;
    const W: [usize; 7] = [20, 11, 10, 25, 25, 15, 12];
    let header = [
        "zone id",
        "kind",
        "threshold",
        "entry p [lo, hi]",
        "landing p [lo, hi]",
        "bounds lo/hi",
        "decision",
    ];
    let row_text = |cells: [&str; 7]| -> String {
        cells
            .iter()
            .zip(W)
            .map(|(c, w)| col(c, w))
            .collect::<String>()
    };
    let table_row = |f: &mut Flow, cells: [&str; 7], bold: bool, decision: Option<Decision>| {
        let lead = size * 1.45;
        if f.y - lead < BOTTOM {
            // Continue the table on a new page under a repeated header.
            f.new_page();
            let y = f.y - size;
            f.page().text(
                MARGIN,
                y,
                BuiltinFont::CourierBold,
                size,
                BLACK,
                &row_text(header),
            );
            f.y -= lead;
        }
        let y = f.need(lead) - size;
        let font = if bold {
            BuiltinFont::CourierBold
        } else {
            BuiltinFont::Courier
        };
        let mut cells_wo = cells;
        cells_wo[6] = "";
        f.page()
            .text(MARGIN, y, font, size, BLACK, &row_text(cells_wo));
        if let Some(d) = decision {
            let x = MARGIN + 0.6 * size * W[..6].iter().sum::<usize>() as f32;
            f.page().text(
                x,
                y,
                BuiltinFont::CourierBold,
                size,
                decision_colour(d),
                cells[6],
            );
        } else {
            let x = MARGIN + 0.6 * size * W[..6].iter().sum::<usize>() as f32;
            f.page().text(x, y, font, size, BLACK, cells[6]);
        }
        f.y -= lead;
    };
    table_row(&mut f, header, true, None);
    for z in &data.zones {
        let kind = match z.kind {
            ZoneKind::RestrictedAirspace => "restricted",
            ZoneKind::NoLanding => "no-landing",
        };
        let (mut entry, mut landing) = (fmt_est(&z.entry), fmt_est(&z.landing));
        // The event the decision tests.
        match z.kind {
            ZoneKind::RestrictedAirspace => entry.push('*'),
            ZoneKind::NoLanding => landing.push('*'),
        }
        let id_fits = z.id.chars().count() < W[0];
        if !id_fits {
            // The full id on its own line, the numbers on the next.
            f.line(MARGIN, BuiltinFont::Courier, size, BLACK, &z.id);
        }
        let thr = format!("{:.4}", z.threshold);
        let bound = format!("{:.4}/{:.4}", z.lower_bound, z.bound);
        table_row(
            &mut f,
            [
                if id_fits { &z.id } else { "" },
                kind,
                &thr,
                &entry,
                &landing,
                &bound,
                z.decision.as_str(),
            ],
            false,
            Some(z.decision),
        );
    }
    let any = fmt_est(&data.any_restricted);
    table_row(
        &mut f,
        ["any restricted", "union", "-", &any, "-", "-", ""],
        true,
        None,
    );
    f.gap(4.0);
    f.para(
        MARGIN,
        CONTENT_W,
        BuiltinFont::Helvetica,
        8.0,
        BLACK,
        "* the zone's event: entry for a restricted airspace, landing for a no-landing zone. \"bounds lo/hi\" are one-sided confidence bounds of that event at the per-zone level: the lower bound on the hits alone and the upper bound counting every member of unknown fate as a hit. A zone is GO when hi <= threshold, NO-GO when lo > threshold, INCONCLUSIVE otherwise.",
    );
    f.gap(3.0);
    f.para(
        MARGIN,
        CONTENT_W,
        BuiltinFont::HelveticaBold,
        8.0,
        BLACK,
        "The intervals and bounds cover Monte Carlo sampling error only. They do not cover errors of the weather forecast beyond the modelled wind uncertainty, of the flight model, or of the zone data.",
    );
    f.pages
}

/// Page frame of the map, pt.
const MAP_X: f32 = MARGIN;
const MAP_W: f32 = CONTENT_W;
const MAP_H: f32 = 560.0;
const MAP_TOP: f32 = PAGE_H - MARGIN - 30.0;

struct MapFrame {
    view: MapView,
}

impl MapFrame {
    fn xy(&self, lat: f64, lon: f64) -> (f32, f32) {
        let (x, y) = self.view.projection.forward(lat, lon);
        self.xy_m(x, y)
    }
    fn xy_m(&self, x: f64, y: f64) -> (f32, f32) {
        let e = &self.view.extent;
        let sx = f64::from(MAP_W) / e.width();
        (
            MAP_X + ((x - e.x_min) * sx) as f32,
            (MAP_TOP - MAP_H) + ((y - e.y_min) * sx) as f32,
        )
    }
}

fn fmt_deg(v: f64, step: f64, pos: char, neg: char) -> String {
    let dec = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil().max(0.0) as usize + usize::from(step == 0.25)
    };
    format!("{:.*}°{}", dec, v.abs(), if v >= 0.0 { pos } else { neg })
}

/// Most point marks drawn in one plot: beyond this the marks merge anyway and the PDF grows.
const MAX_MARKS: usize = 5_000;

/// Every k-th item, k chosen so at most about `max` remain (deterministic thinning).
fn evenly<T>(items: &[T], max: usize) -> impl Iterator<Item = &T> {
    let step = items.len().div_ceil(max.max(1)).max(1);
    items.iter().step_by(step)
}

/// At most about `max` evenly spaced samples of a path for drawing, always with its last one
/// (a line of a few hundred points is smooth at map scale; the KML keeps every point).
fn thinned(
    path: &[crate::report::model::PathSample],
    max: usize,
) -> impl Iterator<Item = &crate::report::model::PathSample> {
    let step = path.len().div_ceil(max.max(1)).max(1);
    let last = path.len().saturating_sub(1);
    path.iter()
        .enumerate()
        .filter(move |(i, _)| i % step == 0 || *i == last)
        .map(|(_, p)| p)
}

/// The map page and the heat-map image it uses.
fn map_page(data: &ReportData) -> (Canvas, RawImage) {
    let view = MapView::fit(data, f64::from(MAP_W / MAP_H));
    let frame = MapFrame { view };
    let mut c = Canvas::default();
    c.text(
        MARGIN,
        PAGE_H - MARGIN - 14.0,
        BuiltinFont::HelveticaBold,
        14.0,
        BLACK,
        "Map",
    );
    let bottom = MAP_TOP - MAP_H;

    // Heat map of the landed members' end points.
    let proj: &LocalProjection = &view.projection;
    let pts: Vec<(f64, f64)> = data
        .landings
        .iter()
        .filter(|l| l.status == FlightStatus::Landed)
        .map(|l| proj.forward(l.lat, l.lon))
        .collect();
    let heat = HeatMap::build(&view.extent, &pts, 200);
    let img = RawImage {
        pixels: RawImageData::U8(heat.rgb.clone()),
        width: heat.width,
        height: heat.height,
        data_format: RawImageFormat::RGB8,
        tag: Vec::new(),
    };
    let img_h_pt = MAP_W * heat.height as f32 / heat.width as f32;
    c.save();
    c.clip_rect(MAP_X, bottom, MAP_W, MAP_H);
    c.ops.push(Op::UseXobject {
        id: XObjectId(IMG_HEAT.to_string()),
        transform: XObjectTransform {
            translate_x: Some(Pt(MAP_X)),
            translate_y: Some(Pt(MAP_TOP - img_h_pt)),
            rotate: None,
            scale_x: Some(MAP_W / heat.width as f32),
            scale_y: Some(img_h_pt / heat.height as f32),
            dpi: Some(72.0),
            no_auto_scale: false,
        },
    });

    // Graticule.
    let e = view.extent;
    let (lat_s, lon_w) = proj.inverse(e.x_min, e.y_min);
    let (lat_n, lon_e) = proj.inverse(e.x_max, e.y_max);
    let step = graticule_step_deg((lat_n - lat_s).max(lon_e - lon_w));
    let mut lat_lines = Vec::new();
    let mut v = (lat_s / step).ceil() * step;
    while v <= lat_n && lat_lines.len() < 40 {
        lat_lines.push(v);
        v += step;
    }
    let mut lon_lines = Vec::new();
    let mut v = (lon_w / step).ceil() * step;
    while v <= lon_e && lon_lines.len() < 40 {
        lon_lines.push(v);
        v += step;
    }
    c.stroke(LIGHT_GREY, 0.4);
    for &lat in &lat_lines {
        let (_, y) = frame.xy(lat, lon_w);
        c.polyline(&[(MAP_X, y), (MAP_X + MAP_W, y)]);
    }
    for &lon in &lon_lines {
        let (x, _) = frame.xy(lat_s, lon);
        c.polyline(&[(x, bottom), (x, MAP_TOP)]);
    }

    // Basemap.
    c.stroke(GREY, 0.6);
    let near = e.grown_by_fraction(0.02);
    for l in &data.basemap {
        let m: Vec<(f64, f64)> = l.coords().map(|p| proj.forward(p.y, p.x)).collect();
        for run in runs_near(&m, &near) {
            let pts: Vec<(f32, f32)> = run.iter().map(|&(x, y)| frame.xy_m(x, y)).collect();
            c.polyline(&pts);
        }
    }
    // Zones far outside the map are not drawn at all.
    let shown: Vec<&crate::report::model::ZoneOutline> = data
        .zone_outlines
        .iter()
        .filter(|z| {
            bbox_meets(
                z.footprint
                    .0
                    .iter()
                    .flat_map(|p| p.exterior().coords())
                    .map(|c| proj.forward(c.y, c.x)),
                &near,
            )
        })
        .collect();

    // Zones: translucent fill, solid outline.
    let rings_of = |z: &crate::report::model::ZoneOutline| -> Vec<Vec<(f32, f32)>> {
        let mut rings = Vec::new();
        for poly in &z.footprint.0 {
            rings.push(
                poly.exterior()
                    .coords()
                    .map(|p| frame.xy(p.y, p.x))
                    .collect(),
            );
            for h in poly.interiors() {
                rings.push(h.coords().map(|p| frame.xy(p.y, p.x)).collect());
            }
        }
        rings
    };
    c.save();
    c.graphics_state(GS_ZONE_FILL);
    for z in &shown {
        c.fill(match z.kind {
            ZoneKind::RestrictedAirspace => RESTRICTED,
            ZoneKind::NoLanding => NO_LANDING,
        });
        c.polygon(&rings_of(z), PaintMode::Fill);
    }
    c.restore();
    for z in &shown {
        c.stroke(
            match z.kind {
                ZoneKind::RestrictedAirspace => RESTRICTED,
                ZoneKind::NoLanding => NO_LANDING,
            },
            1.0,
        );
        c.polygon(&rings_of(z), PaintMode::Stroke);
    }

    // Sample paths, translucent, then the nominal path.
    c.save();
    c.graphics_state(GS_SAMPLE);
    c.stroke(SAMPLE, 0.5);
    for p in &data.sample_paths {
        let pts: Vec<(f32, f32)> = thinned(p, 400).map(|s| frame.xy(s.lat, s.lon)).collect();
        c.polyline(&pts);
    }
    c.restore();
    c.stroke(WHITE, 2.6);
    let nominal: Vec<(f32, f32)> = thinned(&data.nominal_path, 2000)
        .map(|s| frame.xy(s.lat, s.lon))
        .collect();
    c.polyline(&nominal);
    c.stroke(BLACK, 1.4);
    c.polyline(&nominal);

    // Members of unknown fate: their last known position as small orange crosses.
    c.stroke((0.95, 0.45, 0.0), 0.8);
    let unknown: Vec<_> = data
        .landings
        .iter()
        .filter(|l| l.status != FlightStatus::Landed)
        .collect();
    for l in evenly(&unknown, MAX_MARKS) {
        let (x, y) = frame.xy(l.lat, l.lon);
        c.polyline(&[(x - 2.0, y - 2.0), (x + 2.0, y + 2.0)]);
        c.polyline(&[(x - 2.0, y + 2.0), (x + 2.0, y - 2.0)]);
    }
    // Nominal landing and burst.
    if let Some(last) = data.nominal_path.last() {
        let (x, y) = frame.xy(last.lat, last.lon);
        c.fill(WHITE);
        c.stroke(BLACK, 1.2);
        c.circle(x, y, 3.5, PaintMode::FillStroke);
    }
    // Launch: a black triangle.
    let (lx, ly) = frame.xy(data.launch.lat, data.launch.lon);
    c.fill(BLACK);
    c.stroke(WHITE, 0.8);
    c.polygon(
        &[vec![
            (lx - 5.0, ly - 4.0),
            (lx + 5.0, ly - 4.0),
            (lx, ly + 6.0),
        ]],
        PaintMode::FillStroke,
    );

    // Zone labels just inside the top of each zone's bounding box (clear of the landing core,
    // which the centre often is), kept inside the map.
    for z in &shown {
        use geo::BoundingRect;
        if let Some(r) = z.footprint.bounding_rect() {
            let (x0, y0) = frame.xy(r.min().y, r.min().x);
            let (x1, y1) = frame.xy(r.max().y, r.max().x);
            let x = (0.5 * (x0 + x1)).clamp(MAP_X + 30.0, MAP_X + MAP_W - 30.0);
            let y = (y1 - 9.0).min(MAP_TOP - 12.0);
            if y > bottom + 4.0 && y >= y0 - 9.0 && x1 > MAP_X && x0 < MAP_X + MAP_W {
                let colour = match z.kind {
                    ZoneKind::RestrictedAirspace => (0.55, 0.05, 0.05),
                    ZoneKind::NoLanding => (0.05, 0.15, 0.5),
                };
                c.text_centred(x, y, BuiltinFont::HelveticaBold, 7.0, colour, &z.id);
            }
        }
    }
    c.restore(); // end clip

    // Frame, graticule labels.
    c.stroke(BLACK, 0.8);
    c.rect(MAP_X, bottom, MAP_W, MAP_H, PaintMode::Stroke);
    for &lat in &lat_lines {
        let (_, y) = frame.xy(lat, lon_w);
        let s = fmt_deg(lat, step, 'N', 'S');
        c.save();
        c.text_right(MAP_X - 2.0, y - 2.5, BuiltinFont::Helvetica, 6.5, BLACK, &s);
        c.restore();
    }
    for &lon in &lon_lines {
        let (x, _) = frame.xy(lat_s, lon);
        let lon180 = (lon + 540.0).rem_euclid(360.0) - 180.0;
        let s = fmt_deg(lon180, step, 'E', 'W');
        c.text_centred(x, bottom - 9.0, BuiltinFont::Helvetica, 6.5, BLACK, &s);
    }

    // Scale bar, bottom left inside the frame.
    let bar_m = scale_bar_m(e.width());
    let bar_pt = (bar_m * f64::from(MAP_W) / e.width()) as f32;
    let (sx, sy) = (MAP_X + 10.0, bottom + 10.0);
    c.fill(WHITE);
    c.rect(sx - 4.0, sy - 4.0, bar_pt + 8.0, 20.0, PaintMode::Fill);
    c.fill(BLACK);
    c.rect(sx, sy, bar_pt / 2.0, 4.0, PaintMode::Fill);
    c.stroke(BLACK, 0.6);
    c.rect(sx, sy, bar_pt, 4.0, PaintMode::Stroke);
    let label = if bar_m >= 1000.0 {
        format!("{} km", bar_m / 1000.0)
    } else {
        format!("{bar_m} m")
    };
    c.text_centred(
        sx + bar_pt / 2.0,
        sy + 7.0,
        BuiltinFont::Helvetica,
        7.0,
        BLACK,
        &label,
    );

    // North arrow, top right inside the frame (north is up: the projection keeps meridians
    // vertical).
    let (nx, ny) = (MAP_X + MAP_W - 18.0, MAP_TOP - 34.0);
    c.fill(WHITE);
    c.rect(nx - 10.0, ny - 6.0, 20.0, 32.0, PaintMode::Fill);
    c.fill(BLACK);
    c.polygon(
        &[vec![
            (nx - 5.0, ny),
            (nx, ny + 16.0),
            (nx + 5.0, ny),
            (nx, ny + 4.0),
        ]],
        PaintMode::Fill,
    );
    c.text_centred(nx, ny + 18.0, BuiltinFont::HelveticaBold, 7.0, BLACK, "N");

    // Legend.
    let mut y = bottom - 26.0;
    let swatch = |c: &mut Canvas, x: f32, y: f32, fill: Rgb3, label: &str| {
        c.fill(fill);
        c.rect(x, y - 1.0, 12.0, 8.0, PaintMode::Fill);
        c.text(x + 16.0, y, BuiltinFont::Helvetica, 7.5, BLACK, label);
    };
    swatch(&mut c, MARGIN, y, (0.94, 0.7, 0.7), "restricted airspace");
    swatch(
        &mut c,
        MARGIN + 120.0,
        y,
        (0.7, 0.8, 0.96),
        "no-landing zone",
    );
    c.stroke(BLACK, 1.4);
    c.polyline(&[(MARGIN + 240.0, y + 3.0), (MARGIN + 252.0, y + 3.0)]);
    c.text(
        MARGIN + 256.0,
        y,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        "nominal path (o: nominal landing)",
    );
    c.stroke(SAMPLE, 0.5);
    c.polyline(&[(MARGIN + 390.0, y + 3.0), (MARGIN + 402.0, y + 3.0)]);
    c.text(
        MARGIN + 406.0,
        y,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        &format!("{} sample paths", data.sample_paths.len()),
    );
    y -= 14.0;
    c.fill(BLACK);
    c.polygon(
        &[vec![
            (MARGIN + 1.0, y - 1.0),
            (MARGIN + 11.0, y - 1.0),
            (MARGIN + 6.0, y + 8.0),
        ]],
        PaintMode::Fill,
    );
    c.text(
        MARGIN + 16.0,
        y,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        "launch",
    );
    c.stroke((0.95, 0.45, 0.0), 0.8);
    c.polyline(&[(MARGIN + 122.0, y), (MARGIN + 128.0, y + 6.0)]);
    c.polyline(&[(MARGIN + 122.0, y + 6.0), (MARGIN + 128.0, y)]);
    c.text(
        MARGIN + 136.0,
        y,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        "last position of a member of unknown fate",
    );
    y -= 14.0;
    // Colour bar of the heat map.
    let bar_x = MARGIN + 16.0;
    for i in 0..60 {
        let t = f64::from(i) / 59.0;
        let col = crate::report::map::heat_colour(if i == 0 { 0.0 } else { 0.08 + 0.92 * t });
        c.fill((
            f32::from(col[0]) / 255.0,
            f32::from(col[1]) / 255.0,
            f32::from(col[2]) / 255.0,
        ));
        c.rect(bar_x + i as f32 * 2.0, y - 1.0, 2.05, 8.0, PaintMode::Fill);
    }
    c.stroke(GREY, 0.4);
    c.rect(bar_x, y - 1.0, 120.0, 8.0, PaintMode::Stroke);
    let cell_km = heat.cell_m / 1000.0;
    c.text(
        bar_x + 126.0,
        y,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        &format!(
            "landing density of the {} landed members: 0 to {:.2} per {:.2} km cell (kernel estimate, square-root scale)",
            pts.len(),
            heat.max_per_cell,
            cell_km
        ),
    );
    y -= 14.0;
    c.text(
        MARGIN,
        y,
        BuiltinFont::Helvetica,
        7.0,
        GREY,
        &format!(
            "Local equirectangular projection about the launch point ({}); graticule every {step}°.",
            fmt_latlon(data.launch.lat, data.launch.lon)
        ),
    );
    (c, img)
}

struct Axes {
    x: f32,
    y: f32,
    w: f32,
    h: f32,
}

/// A histogram of `values` (already in display units) in `ax`.
fn histogram(c: &mut Canvas, ax: &Axes, values: &[f64], title: &str, unit: &str) {
    c.text(
        ax.x,
        ax.y + ax.h + 18.0,
        BuiltinFont::HelveticaBold,
        9.0,
        BLACK,
        title,
    );
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    c.stroke(BLACK, 0.6);
    c.polyline(&[(ax.x, ax.y + ax.h), (ax.x, ax.y), (ax.x + ax.w, ax.y)]);
    if finite.is_empty() {
        c.text(
            ax.x + 10.0,
            ax.y + ax.h / 2.0,
            BuiltinFont::Helvetica,
            8.0,
            GREY,
            "no members",
        );
        return;
    }
    let n = finite.len() as f64;
    let mean = finite.iter().sum::<f64>() / n;
    let sd = (finite.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0)).sqrt();
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let step = nice_step((hi - lo).max(1e-9), 20.0);
    let start = (lo / step).floor() * step;
    let nbins = (((hi - start) / step).floor() as usize + 1).clamp(1, 200);
    let mut counts = vec![0usize; nbins];
    for v in &finite {
        let i = (((v - start) / step).floor() as usize).min(nbins - 1);
        counts[i] += 1;
    }
    let max = counts.iter().copied().max().unwrap_or(1).max(1);
    let span = step * nbins as f64;
    let bw = ax.w / nbins as f32;
    c.fill((0.55, 0.65, 0.85));
    c.stroke((0.25, 0.35, 0.6), 0.4);
    for (i, &k) in counts.iter().enumerate() {
        if k == 0 {
            continue;
        }
        let h = ax.h * k as f32 / max as f32;
        c.rect(ax.x + i as f32 * bw, ax.y, bw, h, PaintMode::FillStroke);
    }
    // x ticks
    let tick = nice_step(span, 5.0);
    let mut t = (start / tick).ceil() * tick;
    c.stroke(BLACK, 0.5);
    while t <= start + span + 1e-9 {
        let x = ax.x + ((t - start) / span) as f32 * ax.w;
        c.polyline(&[(x, ax.y), (x, ax.y - 3.0)]);
        let dec = if tick >= 1.0 {
            0
        } else {
            (-tick.log10()).ceil() as usize
        };
        c.text_centred(
            x,
            ax.y - 11.0,
            BuiltinFont::Helvetica,
            7.0,
            BLACK,
            &format!("{t:.dec$}"),
        );
        t += tick;
    }
    c.text_centred(
        ax.x + ax.w / 2.0,
        ax.y - 22.0,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        unit,
    );
    // y ticks
    let ytick = nice_step(max as f64, 4.0).max(1.0);
    let mut k = 0.0;
    while k <= max as f64 + 1e-9 {
        let y = ax.y + (k / max as f64) as f32 * ax.h;
        c.polyline(&[(ax.x, y), (ax.x - 3.0, y)]);
        c.text_right(
            ax.x - 5.0,
            y - 2.5,
            BuiltinFont::Helvetica,
            7.0,
            BLACK,
            &format!("{k:.0}"),
        );
        k += ytick;
    }
    let mut sorted = finite.clone();
    sorted.sort_by(f64::total_cmp);
    let q = |p: f64| sorted[((p * (n - 1.0)).round() as usize).min(sorted.len() - 1)];
    c.text(
        ax.x,
        ax.y + ax.h + 7.0,
        BuiltinFont::Helvetica,
        7.0,
        GREY,
        &format!(
            "n = {}, mean {:.2}, sd {:.2}, 5-95 % {:.2} to {:.2}, range {:.2} to {:.2}",
            finite.len(),
            mean,
            sd,
            q(0.05),
            q(0.95),
            lo,
            hi
        ),
    );
}

fn distributions_page(data: &ReportData) -> Canvas {
    let mut c = Canvas::default();
    c.text(
        MARGIN,
        PAGE_H - MARGIN - 14.0,
        BuiltinFont::HelveticaBold,
        14.0,
        BLACK,
        "Distributions",
    );
    let burst_km: Vec<f64> = data.burst_altitudes_m.iter().map(|m| m / 1000.0).collect();
    let time_min: Vec<f64> = data.flight_times_s.iter().map(|s| s / 60.0).collect();
    let hw = (CONTENT_W - 50.0) / 2.0;
    let top = PAGE_H - MARGIN - 60.0;
    histogram(
        &mut c,
        &Axes {
            x: MARGIN + 20.0,
            y: top - 170.0,
            w: hw - 10.0,
            h: 170.0,
        },
        &burst_km,
        "Burst altitude",
        "km MSL",
    );
    histogram(
        &mut c,
        &Axes {
            x: MARGIN + 50.0 + hw,
            y: top - 170.0,
            w: hw - 10.0,
            h: 170.0,
        },
        &time_min,
        "Flight time (landed members)",
        "minutes",
    );

    // Landing dispersion scatter with the 50 % and 95 % ellipses, east/north km about the mean.
    let side = 380.0;
    let ax = Axes {
        x: MARGIN + (CONTENT_W - side) / 2.0 + 10.0,
        y: top - 250.0 - side,
        w: side,
        h: side,
    };
    c.text(
        MARGIN,
        ax.y + ax.h + 22.0,
        BuiltinFont::HelveticaBold,
        9.0,
        BLACK,
        "Landing dispersion (landed members), km east and north of the mean landing point",
    );
    let Some(d) = &data.dispersion else {
        c.text(
            ax.x,
            ax.y + ax.h / 2.0,
            BuiltinFont::Helvetica,
            9.0,
            GREY,
            "no dispersion: fewer than two members landed",
        );
        return c;
    };
    let proj = LocalProjection::new(d.mean.lat, d.mean.lon);
    let pts: Vec<(f64, f64)> = data
        .landings
        .iter()
        .filter(|l| l.status == FlightStatus::Landed)
        .map(|l| {
            let (x, y) = proj.forward(l.lat, l.lon);
            (x / 1000.0, y / 1000.0)
        })
        .collect();
    // Half-span: the farthest point or the 95 % ellipse, whichever is larger.
    let mut half = pts
        .iter()
        .map(|(x, y)| x.abs().max(y.abs()))
        .fold(0.0, f64::max);
    for e in &d.ellipses {
        half = half.max(e.semi_major_m / 1000.0);
    }
    let tick = nice_step(2.0 * half.max(0.05), 6.0);
    let half = ((half * 1.05) / tick).ceil().max(1.0) * tick;
    let to = |x: f64, y: f64| -> (f32, f32) {
        (
            ax.x + ((x + half) / (2.0 * half)) as f32 * ax.w,
            ax.y + ((y + half) / (2.0 * half)) as f32 * ax.h,
        )
    };
    c.stroke(LIGHT_GREY, 0.4);
    let mut t = -half;
    while t <= half + 1e-9 {
        let (x0, y0) = to(t, -half);
        let (x1, y1) = to(t, half);
        c.polyline(&[(x0, y0), (x1, y1)]);
        let (x0, y0) = to(-half, t);
        let (x1, y1) = to(half, t);
        c.polyline(&[(x0, y0), (x1, y1)]);
        let dec = if tick >= 1.0 {
            0
        } else {
            (-tick.log10()).ceil() as usize
        };
        let (lx, _) = to(t, -half);
        c.text_centred(
            lx,
            ax.y - 11.0,
            BuiltinFont::Helvetica,
            7.0,
            BLACK,
            &format!("{t:.dec$}"),
        );
        let (_, ly) = to(-half, t);
        c.text_right(
            ax.x - 4.0,
            ly - 2.5,
            BuiltinFont::Helvetica,
            7.0,
            BLACK,
            &format!("{t:.dec$}"),
        );
        t += tick;
    }
    c.stroke(BLACK, 0.6);
    c.rect(ax.x, ax.y, ax.w, ax.h, PaintMode::Stroke);
    c.text_centred(
        ax.x + ax.w / 2.0,
        ax.y - 22.0,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        "km east",
    );
    c.text_right(
        ax.x - 20.0,
        ax.y + ax.h + 4.0,
        BuiltinFont::Helvetica,
        7.5,
        BLACK,
        "km north",
    );
    c.save();
    c.clip_rect(ax.x, ax.y, ax.w, ax.h);
    c.fill((0.25, 0.35, 0.6));
    for &(x, y) in evenly(&pts, MAX_MARKS) {
        let (px, py) = to(x, y);
        c.rect(px - 0.9, py - 0.9, 1.8, 1.8, PaintMode::Fill);
    }
    for e in &d.ellipses {
        let colour = if e.level < 0.75 {
            (0.9, 0.5, 0.0)
        } else {
            NOGO_RED
        };
        // Major axis along azimuth az (clockwise from north): unit vector (sin az, cos az) in
        // (east, north); the minor axis is perpendicular, (cos az, −sin az).
        let az = e.azimuth_deg.to_radians();
        let (a, b) = (e.semi_major_m / 1000.0, e.semi_minor_m / 1000.0);
        let ring: Vec<(f32, f32)> = (0..73)
            .map(|i| {
                let th = f64::from(i) / 72.0 * std::f64::consts::TAU;
                let (u, v) = (a * th.cos(), b * th.sin());
                to(u * az.sin() + v * az.cos(), u * az.cos() - v * az.sin())
            })
            .collect();
        c.stroke(colour, 1.3);
        c.polyline(&ring);
    }
    c.fill(BLACK);
    let (mx, my) = to(0.0, 0.0);
    c.polygon(
        &[vec![
            (mx - 3.0, my),
            (mx, my + 3.0),
            (mx + 3.0, my),
            (mx, my - 3.0),
        ]],
        PaintMode::Fill,
    );
    c.restore();
    let mut ly = ax.y - 40.0;
    c.text(
        MARGIN,
        ly,
        BuiltinFont::Helvetica,
        8.0,
        BLACK,
        &format!(
            "Mean landing point {} (diamond), {} members landed{}.",
            fmt_latlon(d.mean.lat, d.mean.lon),
            d.n,
            if pts.len() > MAX_MARKS {
                format!("; every {}th shown", pts.len().div_ceil(MAX_MARKS))
            } else {
                String::new()
            }
        ),
    );
    for e in &d.ellipses {
        ly -= 11.0;
        c.text(
            MARGIN,
            ly,
            BuiltinFont::Helvetica,
            8.0,
            if e.level < 0.75 { (0.8, 0.4, 0.0) } else { NOGO_RED },
            &format!(
                "{:.0} % ellipse: semi-major {:.2} km, semi-minor {:.2} km, major axis {:.0}° from north",
                e.level * 100.0,
                e.semi_major_m / 1000.0,
                e.semi_minor_m / 1000.0,
                e.azimuth_deg
            ),
        );
    }
    c
}

fn provenance_pages(data: &ReportData) -> Vec<Canvas> {
    let mut f = Flow::new("Assumptions and provenance");
    f.section("Assumptions (profile, physics options, uncertainty settings)");
    for (k, v) in &data.assumptions {
        f.field(k, v, 170.0, 8.0);
    }
    f.section("Provenance");
    let p = &data.provenance;
    f.field("habrisk version", &p.version, 110.0, 8.0);
    f.field("seed", &p.seed.to_string(), 110.0, 8.0);
    f.field("command line", "", 110.0, 8.0);
    f.para(
        MARGIN + 10.0,
        CONTENT_W - 10.0,
        BuiltinFont::Courier,
        7.0,
        BLACK,
        &p.command_line.join(" "),
    );
    for (title, files) in [
        ("Inputs (SHA-256)", &p.inputs),
        ("Outputs (SHA-256)", &p.outputs),
    ] {
        f.gap(3.0);
        f.line(MARGIN, BuiltinFont::HelveticaBold, 8.0, BLACK, title);
        if files.is_empty() {
            f.line(MARGIN + 10.0, BuiltinFont::Helvetica, 7.5, GREY, "none");
        }
        for h in files.iter() {
            // role (9) + hash (64) + path, Courier 6.5 pt = 3.9 pt a character.
            let head = format!("{} {} ", col(&h.role, 9), h.sha256);
            let room = ((CONTENT_W / (0.6 * 6.5)) as usize).saturating_sub(head.chars().count());
            let path: Vec<char> = h.path.chars().collect();
            let mut chunks = path.chunks(room.max(10));
            let first: String = chunks
                .next()
                .map(|c| c.iter().collect())
                .unwrap_or_default();
            f.line(
                MARGIN,
                BuiltinFont::Courier,
                6.5,
                BLACK,
                &format!("{head}{first}"),
            );
            for rest in chunks {
                let s: String = rest.iter().collect();
                f.line(
                    MARGIN,
                    BuiltinFont::Courier,
                    6.5,
                    BLACK,
                    &format!("{}{s}", col("", head.chars().count())),
                );
            }
        }
    }
    f.para(
        MARGIN,
        CONTENT_W,
        BuiltinFont::Helvetica,
        7.5,
        GREY,
        "This PDF cannot hold its own hash: manifest.json records it with every other output. `habrisk verify DIR` re-checks them.",
    );

    f.section("Prelaunch notice (14 CFR 101.37(a)) - forecast of the nominal flight");
    match PrelaunchNotice::from_data(data) {
        None => f.line(MARGIN, BuiltinFont::Helvetica, 8.0, GREY, "no nominal path"),
        Some(n) => {
            let lw = 190.0;
            f.field(
                "(1) Balloon identification",
                &data.texts.balloon_identification,
                lw,
                8.0,
            );
            f.field("(2) Launch date and time", &n.launch_time, lw, 8.0);
            f.field(
                "(3) Launch site",
                &format!(
                    "{}, {:.0} m MSL",
                    fmt_latlon(n.launch_lat, n.launch_lon),
                    n.launch_alt_m
                ),
                lw,
                8.0,
            );
            f.field(
                "(4) Highest altitude (no float)",
                &format!(
                    "{:.0} m MSL ({:.0} ft)",
                    n.max_altitude_m,
                    n.max_altitude_m / 0.3048
                ),
                lw,
                8.0,
            );
            let t60 = match n.time_to_60000ft_s {
                Some(t) => format!(
                    "{} after launch ({}), {}",
                    fmt_duration(t),
                    crate::report::model::time_after(&n.launch_time, t),
                    if n.pressure_altitude_used {
                        "standard pressure altitude"
                    } else {
                        "geometric altitude MSL (no pressure on the path)"
                    }
                ),
                None => "not reached".to_string(),
            };
            f.field("Time to 60,000 ft", &t60, lw, 8.0);
            f.field(
                "(7) Duration of flight",
                &fmt_duration(n.duration_s),
                lw,
                8.0,
            );
            f.field(
                "(8) Forecast impact",
                &format!(
                    "{} at {}",
                    n.impact_time,
                    fmt_latlon(n.impact_lat, n.impact_lon)
                ),
                lw,
                8.0,
            );
            if let Some(d) = &data.dispersion
                && let Some(e95) = d.ellipses.iter().find(|e| e.level > 0.9)
            {
                f.field(
                    "Impact area (ensemble)",
                    &format!(
                        "mean {}, {:.0} % ellipse {:.1} x {:.1} km, major axis {:.0}° from north",
                        fmt_latlon(d.mean.lat, d.mean.lon),
                        e95.level * 100.0,
                        2.0 * e95.semi_major_m / 1000.0,
                        2.0 * e95.semi_minor_m / 1000.0,
                        e95.azimuth_deg
                    ),
                    lw,
                    8.0,
                );
            }
            f.field("(5) Forecast trajectory", "", lw, 8.0);
            f.line(
                MARGIN + 10.0,
                BuiltinFont::CourierBold,
                7.0,
                BLACK,
                &format!(
                    "{}{}{}{}",
                    col("time (UTC)", 23),
                    col("after launch", 14),
                    col("position", 28),
                    "altitude m MSL"
                ),
            );
            for w in &n.waypoints {
                f.line(
                    MARGIN + 10.0,
                    BuiltinFont::Courier,
                    7.0,
                    BLACK,
                    &format!(
                        "{}{}{}{:.0}",
                        col(&w.time, 23),
                        col(&fmt_duration(w.t_s), 14),
                        col(&fmt_latlon(w.lat, w.lon), 28),
                        w.alt_m
                    ),
                );
            }
            f.para(
                MARGIN,
                CONTENT_W,
                BuiltinFont::Helvetica,
                7.0,
                GREY,
                "Items (6) (balloon size, suspension length, payload weight, trailing antenna) come from the operator. The time through 60,000 ft is also what 101.39(b)(3) asks for before descent.",
            );
        }
    }

    f.section("Compliance statement");
    f.para(
        MARGIN,
        CONTENT_W,
        BuiltinFont::Helvetica,
        9.0,
        BLACK,
        &data.texts.compliance_statement,
    );
    f.gap(4.0);
    f.field("Operator", &data.texts.operator, 80.0, 9.0);
    f.field("Organization", &data.texts.organization, 80.0, 9.0);
    f.gap(18.0);
    f.line(
        MARGIN,
        BuiltinFont::Helvetica,
        9.0,
        BLACK,
        "Signature: ________________________________        Date: ____________________",
    );
    f.pages
}

/// Render the report.
pub fn render_pdf(data: &ReportData) -> crate::Result<Vec<u8>> {
    let mut canvases = decision_pages(data);
    let (map, heat) = map_page(data);
    canvases.push(map);
    canvases.push(distributions_page(data));
    canvases.extend(provenance_pages(data));

    let total = canvases.len();
    let mut pages = Vec::with_capacity(total);
    let footer = format!(
        "habrisk {}  |  {}  |  seed {}  |  {}",
        data.provenance.version,
        data.decision.as_str(),
        data.seed,
        if data.synthetic_weather {
            "synthetic weather — not valid for a flight decision".to_string()
        } else {
            format!("launch {}", data.launch.time)
        }
    );
    for (i, mut c) in canvases.into_iter().enumerate() {
        c.text(MARGIN, 24.0, BuiltinFont::Helvetica, 7.0, GREY, &footer);
        c.text_right(
            PAGE_W - MARGIN,
            24.0,
            BuiltinFont::Helvetica,
            7.0,
            GREY,
            &format!("page {} of {}", i + 1, total),
        );
        pages.push(PdfPage::new(Mm(210.0), Mm(297.0), c.ops));
    }

    let mut doc = PdfDocument::new(&data.title);
    doc.metadata.info.producer = format!("habrisk {}", data.provenance.version);
    doc.metadata.info.creator = format!("habrisk {}", data.provenance.version);
    // Fixed resource names instead of printpdf's process-global counter ids.
    doc.resources
        .xobjects
        .map
        .insert(XObjectId(IMG_HEAT.to_string()), XObject::Image(heat));
    doc.resources.extgstates.map.insert(
        ExtendedGraphicsStateId(GS_ZONE_FILL.to_string()),
        ExtendedGraphicsState::default().with_current_fill_alpha(0.33),
    );
    doc.resources.extgstates.map.insert(
        ExtendedGraphicsStateId(GS_SAMPLE.to_string()),
        ExtendedGraphicsState::default().with_current_stroke_alpha(0.35),
    );
    doc.with_pages(pages);
    let opts = PdfSaveOptions {
        image_optimization: None,
        ..PdfSaveOptions::default()
    };
    let mut warnings = Vec::new();
    let bytes = doc.save(&opts, &mut warnings);
    fix_document_id(bytes)
}

/// printpdf writes the trailer's /ID from a process-global counter. Replace both strings (same
/// length, so the cross-reference offsets stay valid) by the SHA-256 of the file with the ids
/// blanked: the id then identifies the content, and equal data give equal bytes.
fn fix_document_id(mut bytes: Vec<u8>) -> crate::Result<Vec<u8>> {
    let key = b"/ID";
    let Some(pos) = bytes.windows(key.len()).rposition(|w| w == key) else {
        return Err(crate::Error::Internal(
            "printpdf wrote no /ID in the trailer".into(),
        ));
    };
    // Find the two literal strings "( ... )" after /ID.
    let mut spans = Vec::new();
    let mut i = pos + key.len();
    while i < bytes.len() && spans.len() < 2 {
        if bytes[i] == b'(' {
            let start = i + 1;
            let mut j = start;
            while j < bytes.len() && bytes[j] != b')' {
                j += 1;
            }
            spans.push((start, j));
            i = j;
        }
        i += 1;
    }
    if spans.len() != 2 {
        return Err(crate::Error::Internal(
            "unexpected /ID form in printpdf output".into(),
        ));
    }
    for &(s, e) in &spans {
        for b in &mut bytes[s..e] {
            *b = b'0';
        }
    }
    let digest = crate::report::manifest::sha256_hex(&bytes);
    for &(s, e) in &spans {
        for (k, b) in bytes[s..e].iter_mut().enumerate() {
            *b = digest.as_bytes()[k % digest.len()];
        }
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helvetica_width_of_known_strings() {
        // "Hi": H 722 + i 222 = 944/1000 em; at 10 pt 9.44 pt.
        assert!((text_width("Hi", BuiltinFont::Helvetica, 10.0) - 9.44).abs() < 1e-4);
        // Courier: 600/1000 em per character.
        assert!((text_width("abc", BuiltinFont::Courier, 10.0) - 18.0).abs() < 1e-4);
    }

    #[test]
    fn wrap_keeps_every_word_and_respects_the_width() {
        let s = "the quick brown fox jumps over the lazy dog again and again";
        let lines = wrap(s, BuiltinFont::Helvetica, 10.0, 80.0);
        assert!(lines.len() > 2);
        for l in &lines {
            assert!(text_width(l, BuiltinFont::Helvetica, 10.0) <= 80.0, "{l}");
        }
        assert_eq!(lines.join(" "), s);
    }

    #[test]
    fn long_words_are_cut() {
        let s = "a".repeat(100);
        let lines = wrap(&s, BuiltinFont::Courier, 10.0, 60.0);
        assert_eq!(lines.concat(), s);
        assert!(lines.iter().all(|l| l.chars().count() <= 10));
    }
}
