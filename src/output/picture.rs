//! Pictures a person looks at: the specimen with its cracks, and line charts of curves.
//!
//! Nothing here needs font files. A fresh machine has no fontconfig or FreeType, and plotters
//! built without its `ttf`/`ab_glyph` features panics if a bitmap backend is asked to draw
//! text. So PNG output is shapes only; text appears only in SVG, where the viewer draws it.
//!
//! The specimen is rasterised here with anti-aliased, sub-pixel disks (plotters only draws
//! whole-pixel radii, which makes small grains visibly too big or too small) and written as
//! SVG directly, so both formats show the grains at true scale.

use crate::contact::BreakMode;
use crate::error::{Error, Result};
use crate::math::{Vec2, perp};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Target width of a specimen PNG (px); the height follows from the aspect ratio.
const SPECIMEN_WIDTH_PX: f64 = 1600.0;
/// Largest specimen image side (px), so a tall specimen does not make a huge file.
const SPECIMEN_MAX_SIDE_PX: f64 = 4000.0;
/// Smallest specimen image side (px), so a thin strip is still visible.
const SPECIMEN_MIN_SIDE_PX: f64 = 100.0;
/// Height of the SVG legend band above the specimen (px).
const LEGEND_BAND_PX: f64 = 40.0;

/// Chart sizes (px): large for PNG since it carries no text to scale with.
const CHART_PNG: (u32, u32) = (1600, 1000);
const CHART_SVG: (u32, u32) = (1024, 720);

const BACKGROUND: [u8; 3] = [255, 255, 255];
const GRAIN: [u8; 3] = [200, 200, 200];
const WALL: [u8; 3] = [50, 50, 50];
const TENSION: [u8; 3] = [214, 39, 40];
const SHEAR: [u8; 3] = [31, 90, 220];

/// Colours of particle groups 1, 2, …: saturated enough to tell chips apart, and none of them
/// red or blue, which mark the bond breaks.
const GROUP_PALETTE: [[u8; 3]; 10] = [
    [255, 127, 14],
    [44, 160, 44],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [188, 189, 34],
    [23, 190, 207],
    [255, 187, 120],
    [152, 223, 138],
    [197, 176, 213],
];

/// Line colours of chart series (Tableau 10).
const SERIES_PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Png,
    Svg,
}

/// The picture format named by the path's extension (case-insensitive).
fn format_of(path: &Path) -> Result<Format> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        Some(other) => Err(Error::invalid(
            &format!("picture file extension of {}", path.display()),
            format!(".{other}"),
            ".png or .svg",
        )),
        None => Err(Error::invalid(
            &format!("picture file extension of {}", path.display()),
            "(none)",
            ".png or .svg",
        )),
    }
}

/// Drawing failures carry the file they were for; plotters' errors are mostly I/O.
fn draw_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::io(path, std::io::Error::other(e.to_string()))
}

/// Draws the specimen: particles as disks at true scale, walls as dark segments, and each
/// bond break as a short tick across its contact, red for tension and blue for shear.
///
/// `particle_group` (one entry per particle) colours group 0 light grey and groups ≥ 1 from a
/// fixed palette, e.g. to show chips. The format follows the extension (`.png` or `.svg`); only
/// the SVG has a legend, because PNG output must not need fonts.
pub fn render_specimen(
    path: &Path,
    sim: &Simulation,
    particle_group: Option<&[u32]>,
) -> Result<()> {
    let format = format_of(path)?;
    let p = &sim.particles;
    if let Some(groups) = particle_group {
        if groups.len() != p.len() {
            return Err(Error::invalid(
                "particle_group",
                format!("{} entries for {} particles", groups.len(), p.len()),
                "one group per particle",
            ));
        }
    }
    let scene = Scene::new(sim, particle_group);
    let top = if format == Format::Svg {
        LEGEND_BAND_PX
    } else {
        0.0
    };
    let view = View::fit(&scene.bounds, top);
    match format {
        Format::Png => write_specimen_png(path, &scene, &view),
        Format::Svg => {
            let text = specimen_svg(&scene, &view).expect("formatting into a String cannot fail");
            std::fs::write(path, text).map_err(|e| Error::io(path, e))
        }
    }
}

/// Everything the specimen picture shows, in model coordinates (m).
struct Scene {
    disks: Vec<(Vec2, f64, [u8; 3])>,
    walls: Vec<(Vec2, Vec2)>,
    breaks: Vec<(Vec2, Vec2, BreakMode)>,
    mean_radius: f64,
    bounds: Bounds,
}

impl Scene {
    fn new(sim: &Simulation, particle_group: Option<&[u32]>) -> Scene {
        let p = &sim.particles;
        let colour = |k: usize| match particle_group.map_or(0, |g| g[k]) {
            0 => GRAIN,
            g => GROUP_PALETTE[(g as usize - 1) % GROUP_PALETTE.len()],
        };
        let disks: Vec<_> = (0..p.len())
            .map(|k| (p.pos[k], p.radius[k], colour(k)))
            .collect();
        let walls: Vec<_> = sim.walls.iter().map(|w| (w.a, w.b)).collect();

        // Where there are walls, the frame is the square around them (plus a fifth of their
        // span), so a few grains flung far off do not shrink the specimen to a strip, and
        // walls that span one axis only (a Brazilian test's jaws) do not crop the other.
        let mut frame = Bounds::default();
        for &(a, b) in &walls {
            frame.add(a);
            frame.add(b);
        }
        let centre = 0.5 * (frame.min + frame.max);
        let reach = 0.7 * frame.size().max();
        let inside = |c: Vec2| {
            walls.is_empty() || ((c.x - centre.x).abs() <= reach && (c.y - centre.y).abs() <= reach)
        };
        let mut bounds = Bounds::default();
        for &(c, r, _) in disks.iter().filter(|d| inside(d.0)) {
            bounds.add(c - Vec2::new(r, r));
            bounds.add(c + Vec2::new(r, r));
        }
        for &(a, b) in &walls {
            bounds.add(a);
            bounds.add(b);
        }
        for b in sim.breaks.iter().filter(|b| inside(b.position)) {
            bounds.add(b.position);
        }
        let span = bounds.size().max();
        let mean_radius = if p.is_empty() {
            0.01 * span
        } else {
            p.radius.iter().sum::<f64>() / p.len() as f64
        };

        // A tick across the contact: perpendicular to the line of centres, i.e. along the crack.
        // Indices can be stale after particles were removed; such ticks are drawn horizontal.
        let half = 0.5 * mean_radius;
        let breaks = sim
            .breaks
            .iter()
            .map(|b| {
                let (i, j) = (b.i as usize, b.j as usize);
                let along = if i < p.len() && j < p.len() {
                    let d = p.pos[j] - p.pos[i];
                    let len = d.norm();
                    if len > 0.0 && len.is_finite() {
                        perp(d / len)
                    } else {
                        Vec2::x()
                    }
                } else {
                    Vec2::x()
                };
                (b.position - along * half, b.position + along * half, b.mode)
            })
            .collect();
        bounds.pad(0.03 * span);
        Scene {
            disks,
            walls,
            breaks,
            mean_radius,
            bounds,
        }
    }

    fn count(&self, mode: BreakMode) -> usize {
        self.breaks.iter().filter(|b| b.2 == mode).count()
    }
}

/// Axis-aligned box of finite model points (m).
#[derive(Debug, Clone, Copy)]
struct Bounds {
    min: Vec2,
    max: Vec2,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            min: Vec2::repeat(f64::INFINITY),
            max: Vec2::repeat(f64::NEG_INFINITY),
        }
    }
}

impl Bounds {
    fn add(&mut self, p: Vec2) {
        if p.x.is_finite() && p.y.is_finite() {
            self.min = self.min.inf(&p);
            self.max = self.max.sup(&p);
        }
    }

    /// Size of the box; an empty box is treated as the unit square so nothing divides by zero.
    fn size(&self) -> Vec2 {
        if self.min.x <= self.max.x {
            self.max - self.min
        } else {
            Vec2::new(1.0, 1.0)
        }
    }

    fn pad(&mut self, margin: f64) {
        if self.min.x > self.max.x {
            *self = Bounds {
                min: Vec2::zeros(),
                max: Vec2::new(1.0, 1.0),
            };
        }
        let margin = if margin > 0.0 { margin } else { 1.0 };
        self.min -= Vec2::repeat(margin);
        self.max += Vec2::repeat(margin);
    }
}

/// Maps model coordinates (m, y up) to image pixels (y down) at one scale for both axes.
struct View {
    min: Vec2,
    max: Vec2,
    /// Pixels per metre.
    scale: f64,
    /// Pixels above the model area (SVG legend).
    top: f64,
    width: u32,
    height: u32,
}

impl View {
    fn fit(bounds: &Bounds, top: f64) -> View {
        let (mut min, mut max) = (bounds.min, bounds.max);
        let size = max - min;
        let mut scale = SPECIMEN_WIDTH_PX / size.x;
        if size.y * scale > SPECIMEN_MAX_SIDE_PX {
            scale = SPECIMEN_MAX_SIDE_PX / size.y;
        }
        // Widen a thin box around its centre rather than distort it.
        for k in 0..2 {
            let need = SPECIMEN_MIN_SIDE_PX / scale;
            if max[k] - min[k] < need {
                let grow = 0.5 * (need - (max[k] - min[k]));
                min[k] -= grow;
                max[k] += grow;
            }
        }
        let size = max - min;
        View {
            min,
            max,
            scale,
            top,
            // Rounded, not ceiled: `size.x * scale` is 1600 up to rounding error.
            width: (size.x * scale).round().max(1.0) as u32,
            height: (size.y * scale + top).round().max(1.0) as u32,
        }
    }

    fn px(&self, p: Vec2) -> (f64, f64) {
        (
            (p.x - self.min.x) * self.scale,
            self.top + (self.max.y - p.y) * self.scale,
        )
    }
}

/// Widths of strokes (px), tied to the grain size so they read at any resolution.
fn stroke_widths(scene: &Scene, view: &View) -> (f64, f64) {
    let r_px = scene.mean_radius * view.scale;
    let wall = (0.4 * r_px).clamp(2.0, 6.0);
    let crack = (0.25 * r_px).clamp(1.5, 4.0);
    (wall, crack)
}

fn write_specimen_png(path: &Path, scene: &Scene, view: &View) -> Result<()> {
    let mut canvas = Canvas::new(view.width, view.height, BACKGROUND);
    for &(c, r, colour) in &scene.disks {
        let (x, y) = view.px(c);
        canvas.disk(x, y, r * view.scale, colour);
    }
    let (wall_w, crack_w) = stroke_widths(scene, view);
    for &(a, b) in &scene.walls {
        canvas.segment(view.px(a), view.px(b), wall_w, WALL);
    }
    for &(a, b, mode) in &scene.breaks {
        canvas.segment(view.px(a), view.px(b), crack_w, mode_colour(mode));
    }
    canvas.save_png(path)
}

fn mode_colour(mode: BreakMode) -> [u8; 3] {
    match mode {
        BreakMode::Tension => TENSION,
        BreakMode::Shear => SHEAR,
    }
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

fn specimen_svg(scene: &Scene, view: &View) -> std::result::Result<String, std::fmt::Error> {
    let (w, h) = (view.width, view.height);
    let mut s = String::new();
    writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    )?;
    writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#)?;

    // One group per colour keeps the file small; grains hardly overlap, so order barely shows.
    let mut colours: Vec<[u8; 3]> = scene.disks.iter().map(|d| d.2).collect();
    colours.sort_unstable();
    colours.dedup();
    for colour in colours {
        writeln!(s, r#"<g fill="{}">"#, hex(colour))?;
        for &(c, r, _) in scene.disks.iter().filter(|d| d.2 == colour) {
            let (x, y) = view.px(c);
            writeln!(
                s,
                r#"<circle cx="{x:.2}" cy="{y:.2}" r="{:.3}"/>"#,
                r * view.scale
            )?;
        }
        writeln!(s, "</g>")?;
    }

    let (wall_w, crack_w) = stroke_widths(scene, view);
    let lines = |s: &mut String,
                 colour: [u8; 3],
                 width: f64,
                 segs: &mut dyn Iterator<Item = (Vec2, Vec2)>|
     -> std::fmt::Result {
        writeln!(
            s,
            r#"<g stroke="{}" stroke-width="{width:.2}" stroke-linecap="round">"#,
            hex(colour)
        )?;
        for (a, b) in segs {
            let ((x1, y1), (x2, y2)) = (view.px(a), view.px(b));
            writeln!(
                s,
                r#"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}"/>"#
            )?;
        }
        writeln!(s, "</g>")
    };
    lines(&mut s, WALL, wall_w, &mut scene.walls.iter().copied())?;
    for mode in [BreakMode::Tension, BreakMode::Shear] {
        let mut segs = scene
            .breaks
            .iter()
            .filter(|b| b.2 == mode)
            .map(|b| (b.0, b.1));
        lines(&mut s, mode_colour(mode), crack_w, &mut segs)?;
    }

    // Legend band: break counts with a sample tick of each colour, and a scale bar.
    let y = 0.5 * LEGEND_BAND_PX;
    let text = r#"font-family="sans-serif" font-size="15" dominant-baseline="middle""#;
    writeln!(s, r#"<g stroke-width="3" stroke-linecap="round">"#)?;
    for (k, mode) in [BreakMode::Tension, BreakMode::Shear]
        .into_iter()
        .enumerate()
    {
        let x = 12.0 + 230.0 * k as f64;
        writeln!(
            s,
            r#"<line x1="{x}" y1="{y}" x2="{}" y2="{y}" stroke="{}"/>"#,
            x + 18.0,
            hex(mode_colour(mode))
        )?;
        let name = match mode {
            BreakMode::Tension => "tension",
            BreakMode::Shear => "shear",
        };
        writeln!(
            s,
            r#"<text x="{}" y="{y}" {text}>{} {name} breaks</text>"#,
            x + 26.0,
            scene.count(mode)
        )?;
    }
    let (bar_m, label) = scale_bar(0.2 * (view.max.x - view.min.x));
    let bar_px = bar_m * view.scale;
    let x1 = f64::from(w) - 12.0;
    let x0 = x1 - bar_px;
    writeln!(
        s,
        r#"<line x1="{x0:.2}" y1="{y}" x2="{x1:.2}" y2="{y}" stroke="black" stroke-linecap="butt"/>"#
    )?;
    writeln!(s, "</g>")?;
    writeln!(
        s,
        r#"<text x="{:.2}" y="{y}" text-anchor="end" {text}>{label}</text>"#,
        x0 - 8.0
    )?;
    writeln!(s, "</svg>")?;
    Ok(s)
}

/// A round scale-bar length no longer than `max_m` (1, 2 or 5 times a power of ten) and its
/// label in a unit that keeps the number small.
fn scale_bar(max_m: f64) -> (f64, String) {
    let length = nice_floor(max_m);
    let (factor, unit) = if length >= 1.0 {
        (1.0, "m")
    } else if length >= 1e-3 {
        (1e3, "mm")
    } else {
        (1e6, "µm")
    };
    (
        length,
        format!("{} {unit}", trim_number(length * factor, 6)),
    )
}

/// The largest 1, 2 or 5 × 10^k not above `x` (x > 0).
fn nice_floor(x: f64) -> f64 {
    let power = 10f64.powf(x.log10().floor());
    let mantissa = x / power;
    let m = if mantissa >= 5.0 {
        5.0
    } else if mantissa >= 2.0 {
        2.0
    } else {
        1.0
    };
    m * power
}

/// An RGB image with anti-aliased drawing at sub-pixel precision.
struct Canvas {
    width: u32,
    height: u32,
    rgb: Vec<u8>,
}

impl Canvas {
    fn new(width: u32, height: u32, background: [u8; 3]) -> Canvas {
        let n = width as usize * height as usize;
        Canvas {
            width,
            height,
            rgb: background.repeat(n),
        }
    }

    /// Blends `colour` over pixel (x, y) with opacity `alpha` in [0, 1].
    fn blend(&mut self, x: usize, y: usize, colour: [u8; 3], alpha: f64) {
        let k = 3 * (y * self.width as usize + x);
        for (c, &target) in self.rgb[k..k + 3].iter_mut().zip(&colour) {
            *c = (f64::from(*c) * (1.0 - alpha) + f64::from(target) * alpha).round() as u8;
        }
    }

    /// Pixel index range covering `[lo, hi]` in pixel units, clipped to `0..n`.
    fn span(lo: f64, hi: f64, n: u32) -> std::ops::Range<usize> {
        let a = lo.floor().max(0.0);
        let b = hi.ceil().min(f64::from(n));
        if a < b { a as usize..b as usize } else { 0..0 }
    }

    /// Fills the disk of centre (cx, cy) and radius r (px); edge pixels get partial coverage.
    fn disk(&mut self, cx: f64, cy: f64, r: f64, colour: [u8; 3]) {
        if !(cx.is_finite() && cy.is_finite() && r.is_finite()) {
            return;
        }
        let reach = r + 1.0;
        for y in Self::span(cy - reach, cy + reach, self.height) {
            for x in Self::span(cx - reach, cx + reach, self.width) {
                let d = ((x as f64 + 0.5 - cx).powi(2) + (y as f64 + 0.5 - cy).powi(2)).sqrt();
                let coverage = (r + 0.5 - d).clamp(0.0, 1.0);
                if coverage > 0.0 {
                    self.blend(x, y, colour, coverage);
                }
            }
        }
    }

    /// Strokes the segment a–b with round caps, `width` px wide.
    fn segment(&mut self, a: (f64, f64), b: (f64, f64), width: f64, colour: [u8; 3]) {
        if ![a.0, a.1, b.0, b.1, width].iter().all(|v| v.is_finite()) {
            return;
        }
        let half = 0.5 * width;
        let reach = half + 1.0;
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        for y in Self::span(a.1.min(b.1) - reach, a.1.max(b.1) + reach, self.height) {
            for x in Self::span(a.0.min(b.0) - reach, a.0.max(b.0) + reach, self.width) {
                let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                let t = if len2 > 0.0 {
                    (((px - a.0) * dx + (py - a.1) * dy) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let d = ((px - a.0 - t * dx).powi(2) + (py - a.1 - t * dy).powi(2)).sqrt();
                let coverage = (half + 0.5 - d).clamp(0.0, 1.0);
                if coverage > 0.0 {
                    self.blend(x, y, colour, coverage);
                }
            }
        }
    }

    /// Encodes the image as PNG through plotters' bitmap backend (no text involved).
    fn save_png(&self, path: &Path) -> Result<()> {
        let size = (self.width, self.height);
        let mut backend = BitMapBackend::new(path, size);
        backend
            .blit_bitmap((0, 0), size, &self.rgb)
            .map_err(|e| draw_error(path, e))?;
        backend.present().map_err(|e| draw_error(path, e))
    }
}

/// Draws a line chart of `series` (name, points); the format follows the extension.
///
/// SVG gets the title, axis labels, tick labels and a legend; PNG gets the frame, grid and
/// lines only, because PNG output must not need fonts. Non-finite points are skipped.
pub fn plot_curves(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, &[(f64, f64)])],
) -> Result<()> {
    let format = format_of(path)?;
    let ranges = chart_ranges(series);
    let labels = ChartText {
        title,
        x_label,
        y_label,
    };
    let drawn = match format {
        Format::Png => {
            let root = BitMapBackend::new(path, CHART_PNG).into_drawing_area();
            draw_chart(&root, None, ranges, series)
                .and_then(|()| root.present())
                .map_err(|e| e.to_string())
        }
        Format::Svg => {
            let root = SVGBackend::new(path, CHART_SVG).into_drawing_area();
            draw_chart(&root, Some(&labels), ranges, series)
                .and_then(|()| root.present())
                .map_err(|e| e.to_string())
        }
    };
    drawn.map_err(|e| draw_error(path, e))
}

/// The words on a chart; only drawn where text is allowed (SVG).
struct ChartText<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
}

type Ranges = (std::ops::Range<f64>, std::ops::Range<f64>);

/// Data ranges of all finite points with a 2 % margin; degenerate ranges are widened.
fn chart_ranges(series: &[(&str, &[(f64, f64)])]) -> Ranges {
    let finite = || {
        series
            .iter()
            .flat_map(|s| s.1.iter())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let range = |values: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if lo > hi {
            return 0.0..1.0;
        }
        let span = hi - lo;
        if span > 0.0 {
            (lo - 0.02 * span)..(hi + 0.02 * span)
        } else {
            let pad = if lo != 0.0 { 0.05 * lo.abs() } else { 1.0 };
            (lo - pad)..(hi + pad)
        }
    };
    (
        range(&mut finite().map(|p| p.0)),
        range(&mut finite().map(|p| p.1)),
    )
}

fn draw_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    text: Option<&ChartText>,
    (xr, yr): Ranges,
    series: &[(&str, &[(f64, f64)])],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let mut builder = ChartBuilder::on(root);
    if let Some(t) = text {
        builder
            .caption(t.title, ("sans-serif", 30))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(96);
    } else {
        builder.margin(40);
    }
    let mut chart = builder.build_cartesian_2d(xr.clone(), yr.clone())?;
    let x_reach = xr.start.abs().max(xr.end.abs());
    let y_reach = yr.start.abs().max(yr.end.abs());

    if let Some(t) = text {
        chart
            .configure_mesh()
            .x_desc(t.x_label)
            .y_desc(t.y_label)
            .x_label_formatter(&|v| tick_label(*v, x_reach))
            .y_label_formatter(&|v| tick_label(*v, y_reach))
            .label_style(("sans-serif", 17))
            .axis_desc_style(("sans-serif", 21))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(215, 215, 215))
            .draw()?;
    } else {
        // Grid and frame by hand: plotters' mesh would draw tick labels, i.e. text.
        let grid = RGBColor(215, 215, 215).stroke_width(1);
        for x in nice_ticks(xr.start, xr.end) {
            chart.draw_series(LineSeries::new([(x, yr.start), (x, yr.end)], grid))?;
        }
        for y in nice_ticks(yr.start, yr.end) {
            chart.draw_series(LineSeries::new([(xr.start, y), (xr.end, y)], grid))?;
        }
        let zero = RGBColor(120, 120, 120).stroke_width(2);
        if xr.contains(&0.0) {
            chart.draw_series(LineSeries::new([(0.0, yr.start), (0.0, yr.end)], zero))?;
        }
        if yr.contains(&0.0) {
            chart.draw_series(LineSeries::new([(xr.start, 0.0), (xr.end, 0.0)], zero))?;
        }
        chart.draw_series(std::iter::once(Rectangle::new(
            [(xr.start, yr.start), (xr.end, yr.end)],
            BLACK.stroke_width(2),
        )))?;
    }

    let line_width = if text.is_some() { 2 } else { 3 };
    for (k, &(name, points)) in series.iter().enumerate() {
        let colour = SERIES_PALETTE[k % SERIES_PALETTE.len()];
        let finite: Vec<(f64, f64)> = points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let drawn = if finite.len() == 1 {
            chart.draw_series(std::iter::once(Circle::new(finite[0], 4, colour.filled())))?
        } else {
            chart.draw_series(LineSeries::new(finite, colour.stroke_width(line_width)))?
        };
        if text.is_some() {
            drawn.label(name).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        }
    }
    if text.is_some() && !series.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 17))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
    }
    Ok(())
}

/// Round tick positions (1, 2 or 5 × 10^k apart) inside `[lo, hi]`, about eight of them.
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return Vec::new();
    }
    let rough = span / 8.0;
    let mut step = nice_floor(rough);
    if step < rough * 0.75 {
        step = nice_floor(rough * 2.5);
    }
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Tick labels of one axis whose values reach `reach` = max(|lo|, |hi|): exponent form on axes
/// of very large or small numbers (stresses in Pa, strains of 1e-4), plain digits otherwise,
/// the same style on every tick of the axis and without floating-point noise.
fn tick_label(v: f64, reach: f64) -> String {
    if v.abs() <= 1e-9 * reach {
        "0".to_string()
    } else if !(1e-3..1e5).contains(&reach) {
        let s = format!("{v:.3e}");
        let (mantissa, exp) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{exp}", trim_zeros(mantissa))
    } else {
        let magnitude = reach.log10().floor() as i32;
        let decimals = (5 - magnitude).clamp(0, 12) as usize;
        trim_zeros(&format!("{v:.decimals$}")).to_string()
    }
}

/// `v` with `significant` digits, trailing zeros removed.
fn trim_number(v: f64, significant: i32) -> String {
    let magnitude = if v != 0.0 {
        v.abs().log10().floor() as i32
    } else {
        0
    };
    let decimals = (significant - 1 - magnitude).clamp(0, 12) as usize;
    trim_zeros(&format!("{v:.decimals$}")).to_string()
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::BondBreak;
    use crate::material::Material;
    use crate::sim::SimConfig;
    use crate::wall::Wall;

    /// A fresh directory per test; kept when `ROCKCUT_KEEP_TEST_OUTPUT` is set, for a look.
    struct TempDir(std::path::PathBuf);

    impl TempDir {
        fn new(name: &str) -> TempDir {
            let dir =
                std::env::temp_dir().join(format!("rockcut-picture-{}-{name}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            TempDir(dir)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            if std::env::var_os("ROCKCUT_KEEP_TEST_OUTPUT").is_none() {
                let _ = std::fs::remove_dir_all(&self.0);
            }
        }
    }

    /// A small hexagonal block of bonded grains between two platens, with a few breaks.
    fn tiny_sim() -> Simulation {
        let material = Material::load("idaho-basalt").unwrap();
        let r = 1e-3;
        let (cols, rows) = (14usize, 8usize);
        let mut pos = Vec::new();
        let mut radius = Vec::new();
        for row in 0..rows {
            for col in 0..cols {
                let x = (2 * col + row % 2) as f64 * r;
                let y = row as f64 * 3f64.sqrt() * r;
                pos.push(Vec2::new(x, y));
                radius.push(r * (0.8 + 0.2 * ((row * 7 + col * 3) % 5) as f64 / 4.0));
            }
        }
        let mut bonds = Vec::new();
        for a in 0..pos.len() {
            for b in a + 1..pos.len() {
                if (pos[b] - pos[a]).norm() < 2.1 * r {
                    bonds.push((a as u32, b as u32));
                }
            }
        }
        let width = (2 * cols) as f64 * r;
        let height = (rows - 1) as f64 * 3f64.sqrt() * r;
        let kn = material.kn();
        let walls = vec![
            Wall::new(
                "bottom",
                Vec2::new(-2.0 * r, -r),
                Vec2::new(width + r, -r),
                kn,
                kn,
                0.5,
            ),
            Wall::new(
                "top",
                Vec2::new(-2.0 * r, height + r),
                Vec2::new(width + r, height + r),
                kn,
                kn,
                0.5,
            ),
        ];
        let mut sim =
            Simulation::new(&material, pos, radius, &bonds, walls, SimConfig::default()).unwrap();
        for (k, &(i, j)) in bonds.iter().step_by(9).enumerate() {
            let (pi, pj) = (sim.particles.pos[i as usize], sim.particles.pos[j as usize]);
            sim.breaks.push(BondBreak {
                step: k as u64,
                time_s: k as f64 * 1e-7,
                position: 0.5 * (pi + pj),
                mode: if k % 3 == 0 {
                    BreakMode::Shear
                } else {
                    BreakMode::Tension
                },
                i,
                j,
            });
        }
        sim
    }

    fn assert_png(path: &Path) {
        let bytes = std::fs::read(path).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{} is not a PNG",
            path.display()
        );
    }

    fn read_svg(path: &Path) -> String {
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.contains("<svg"), "{} is not an SVG", path.display());
        text
    }

    #[test]
    fn specimen_png_and_svg() {
        let dir = TempDir::new("specimen");
        let sim = tiny_sim();
        let png = dir.0.join("specimen.png");
        render_specimen(&png, &sim, None).unwrap();
        assert_png(&png);

        let svg = dir.0.join("specimen.svg");
        render_specimen(&svg, &sim, None).unwrap();
        let text = read_svg(&svg);
        assert_eq!(text.matches("<circle").count(), sim.particles.len());
        let shear = sim
            .breaks
            .iter()
            .filter(|b| b.mode == BreakMode::Shear)
            .count();
        let tension = sim.breaks.len() - shear;
        assert!(
            text.contains(&format!("{tension} tension breaks")),
            "{text}"
        );
        assert!(text.contains(&format!("{shear} shear breaks")));
        assert!(text.contains(&hex(TENSION)) && text.contains(&hex(SHEAR)));
    }

    #[test]
    fn specimen_groups_and_errors() {
        let dir = TempDir::new("groups");
        let sim = tiny_sim();
        let n = sim.particles.len();
        let groups: Vec<u32> = (0..n as u32).map(|k| (k % 28) / 7).collect();
        for name in ["chips.png", "chips.SVG"] {
            let path = dir.0.join(name);
            render_specimen(&path, &sim, Some(&groups)).unwrap();
        }
        assert_png(&dir.0.join("chips.png"));
        let text = read_svg(&dir.0.join("chips.SVG"));
        for g in &GROUP_PALETTE[..3] {
            assert!(text.contains(&hex(*g)));
        }

        let err = render_specimen(&dir.0.join("x.jpg"), &sim, None).unwrap_err();
        assert!(err.to_string().contains(".jpg"), "{err}");
        assert!(render_specimen(&dir.0.join("x"), &sim, None).is_err());
        assert!(render_specimen(&dir.0.join("x.png"), &sim, Some(&groups[1..])).is_err());
    }

    #[test]
    fn empty_simulation_still_draws() {
        let dir = TempDir::new("empty");
        let material = Material::load("idaho-basalt").unwrap();
        let sim = Simulation::new(
            &material,
            Vec::new(),
            Vec::new(),
            &[],
            Vec::new(),
            SimConfig::default(),
        )
        .unwrap();
        render_specimen(&dir.0.join("e.png"), &sim, None).unwrap();
        render_specimen(&dir.0.join("e.svg"), &sim, None).unwrap();
    }

    #[test]
    fn curves_png_and_svg() {
        let dir = TempDir::new("curves");
        let stress: Vec<(f64, f64)> = (0..200)
            .map(|k| {
                let e = k as f64 * 2e-5;
                (e, 60e9 * e * (-(e / 2.5e-3).powi(2)).exp())
            })
            .collect();
        let lateral: Vec<(f64, f64)> = stress.iter().map(|&(e, s)| (-0.25 * e, s)).collect();
        let single = [(1e-3, 1e8), (f64::NAN, 0.0)];
        let series: [(&str, &[(f64, f64)]); 3] =
            [("axial", &stress), ("lateral", &lateral), ("peak", &single)];
        let png = dir.0.join("ucs.png");
        plot_curves(&png, "UCS test", "strain", "stress (Pa)", &series).unwrap();
        assert_png(&png);

        let svg = dir.0.join("ucs.svg");
        plot_curves(&svg, "UCS test", "strain", "stress (Pa)", &series).unwrap();
        let text = read_svg(&svg);
        for word in [
            "UCS test",
            "strain",
            "stress (Pa)",
            "axial",
            "lateral",
            "<text",
        ] {
            assert!(text.contains(word), "SVG lacks {word}");
        }

        plot_curves(&dir.0.join("none.png"), "t", "x", "y", &[]).unwrap();
        plot_curves(&dir.0.join("none.svg"), "t", "x", "y", &[]).unwrap();
        assert!(plot_curves(&dir.0.join("c.pdf"), "t", "x", "y", &series).is_err());
        for name in ["c.png", "c.svg"] {
            let path = Path::new("/nonexistent-rockcut-dir").join(name);
            let err = plot_curves(&path, "t", "x", "y", &series).unwrap_err();
            assert!(err.to_string().contains("nonexistent-rockcut-dir"), "{err}");
            assert!(render_specimen(&path, &tiny_sim(), None).is_err());
        }
    }

    #[test]
    fn labels_and_ticks() {
        assert_eq!(tick_label(0.0, 1.0), "0");
        assert_eq!(tick_label(-1e-19, 0.005), "0");
        assert_eq!(tick_label(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick_label(5e-4, 0.005), "0.0005");
        assert_eq!(tick_label(1.5e8, 2e8), "1.5e8");
        assert_eq!(tick_label(-2e-4, 5e-4), "-2e-4");
        assert_eq!(tick_label(12345.0, 20000.0), "12345");
        assert_eq!(nice_ticks(0.0, 1.0).len(), 11);
        assert_eq!(scale_bar(0.009).1, "5 mm");
        assert_eq!(scale_bar(3.0).1, "2 m");
    }
}
