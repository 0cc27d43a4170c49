//! Pictures a person looks at: the specimen with its cracks, and charts of curves and cases.
//!
//! PNG text is drawn with a font compiled into the binary (DejaVu Sans, subset to the
//! characters the labels use; `assets/fonts/README.md`): a fresh machine has no fontconfig or
//! FreeType, so plotters' `ab_glyph` path is used, never a system font. SVG names the generic
//! `sans-serif` family and leaves the drawing to the viewer.
//!
//! The specimen is rasterised here with anti-aliased, sub-pixel disks (plotters only draws
//! whole-pixel radii, which makes small grains visibly too big or too small) and written as
//! SVG directly, so both formats show the grains at true scale.

use crate::chips::outline_segments;
use crate::contact::BreakMode;
use crate::error::{Error, Result};
use crate::math::{Vec2, perp};
use crate::sim::Simulation;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::fmt::Write as _;
use std::path::Path;

/// Target width of a specimen PNG (px); the height follows from the aspect ratio.
const SPECIMEN_WIDTH_PX: f64 = 1600.0;
/// Largest specimen image side (px), so a tall specimen does not make a huge file.
const SPECIMEN_MAX_SIDE_PX: f64 = 4000.0;
/// Smallest specimen image side (px), so a thin strip is still visible.
const SPECIMEN_MIN_SIDE_PX: f64 = 100.0;
/// Height of the legend band above the specimen (px).
const LEGEND_BAND_PX: f64 = 40.0;
/// Size of the legend's text (px).
const LEGEND_FONT_PX: f64 = 15.0;

/// Chart size (px) of the SVG; the PNG has 1.5 times as many pixels each way, for sharp text.
const CHART_SVG: (u32, u32) = (1024, 720);

/// The font family charts and legends ask for: in SVG the viewer's sans-serif, in PNG the
/// compiled-in font registered under this name.
const FONT_FAMILY: &str = "sans-serif";
/// DejaVu Sans, subset (`assets/fonts/README.md`, licence beside it).
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans-subset.ttf");

/// Registers the compiled-in font with plotters, once; every drawing with text calls this
/// first.
fn register_font() -> Result<()> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Parse {
            what: "the compiled-in font (assets/fonts/DejaVuSans-subset.ttf)".into(),
            detail: "not a font plotters can read".into(),
        })
    }
}

const BACKGROUND: [u8; 3] = [255, 255, 255];
const GRAIN: [u8; 3] = [200, 200, 200];
const WALL: [u8; 3] = [50, 50, 50];
const TENSION: [u8; 3] = [214, 39, 40];
const SHEAR: [u8; 3] = [31, 90, 220];
const OUTLINE: [u8; 3] = [0, 0, 0];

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
/// fixed palette, e.g. to show chips. `outlined` (particle indices, e.g. the main chip's) gets
/// its outline drawn as a thin black line, traced at the picture's pixel
/// (`chips::outline_segments`). The format follows the extension (`.png` or `.svg`); both
/// have a legend band on top with the break counts and a scale bar.
pub fn render_specimen(
    path: &Path,
    sim: &Simulation,
    particle_group: Option<&[u32]>,
    outlined: Option<&[u32]>,
) -> Result<()> {
    let format = format_of(path)?;
    let p = &sim.particles;
    if let Some(groups) = particle_group
        && groups.len() != p.len()
    {
        return Err(Error::invalid(
            "particle_group",
            format!("{} entries for {} particles", groups.len(), p.len()),
            "one group per particle",
        ));
    }
    let mut scene = Scene::new(sim, particle_group);
    let view = View::fit(&scene.bounds, LEGEND_BAND_PX);
    if let Some(chip) = outlined {
        scene.outline = outline_segments(&p.pos, &p.radius, chip, 1.0 / view.scale);
    }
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
    /// A chip's outline, as segments (m); empty when none is drawn.
    outline: Vec<(Vec2, Vec2)>,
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
            outline: Vec::new(),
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
    /// Pixels above the model area (the legend band).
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
    for &(a, b) in &scene.outline {
        canvas.segment(view.px(a), view.px(b), OUTLINE_STROKE_PX, OUTLINE);
    }
    for &(a, b, mode) in &scene.breaks {
        canvas.segment(view.px(a), view.px(b), crack_w, mode_colour(mode));
    }
    let legend = Legend::new(scene, view);
    for &(a, b, colour) in &legend.strokes {
        canvas.segment(a, b, LEGEND_STROKE_PX, colour);
    }
    canvas.save_png(path, &legend.texts)
}

/// Width of the legend's sample ticks and scale bar (px).
const LEGEND_STROKE_PX: f64 = 3.0;
/// Width of a chip's outline (px): thin, so the grains under it still show.
const OUTLINE_STROKE_PX: f64 = 1.25;

/// A straight stroke in pixels: from, to, colour.
type Stroke = ((f64, f64), (f64, f64), [u8; 3]);

/// The legend band above the specimen, in pixels: a sample tick and the count of each break
/// mode, and a scale bar with its length. The same for PNG and SVG.
struct Legend {
    /// The two sample ticks (and the outline's, when one is drawn), then the scale bar.
    strokes: Vec<Stroke>,
    texts: Vec<Label>,
}

/// A line of text, vertically centred on `y` (px), starting at `x` or ending there.
struct Label {
    x: f64,
    y: f64,
    text: String,
    ends_at_x: bool,
}

impl Legend {
    fn new(scene: &Scene, view: &View) -> Legend {
        let y = 0.5 * LEGEND_BAND_PX;
        let mut strokes = Vec::new();
        let mut texts = Vec::new();
        for (k, mode) in [BreakMode::Tension, BreakMode::Shear]
            .into_iter()
            .enumerate()
        {
            let x = 12.0 + 230.0 * k as f64;
            strokes.push(((x, y), (x + 18.0, y), mode_colour(mode)));
            let name = match mode {
                BreakMode::Tension => "tension",
                BreakMode::Shear => "shear",
            };
            texts.push(Label {
                x: x + 26.0,
                y,
                text: format!("{} {name} breaks", scene.count(mode)),
                ends_at_x: false,
            });
        }
        if !scene.outline.is_empty() {
            let x = 12.0 + 230.0 * 2.0;
            strokes.push(((x, y), (x + 18.0, y), OUTLINE));
            texts.push(Label {
                x: x + 26.0,
                y,
                text: "main chip outline".into(),
                ends_at_x: false,
            });
        }
        let (bar_m, label) = scale_bar(0.2 * (view.max.x - view.min.x));
        let x1 = f64::from(view.width) - 12.0;
        let x0 = x1 - bar_m * view.scale;
        strokes.push(((x0, y), (x1, y), [0, 0, 0]));
        texts.push(Label {
            x: x0 - 8.0,
            y,
            text: label,
            ends_at_x: true,
        });
        Legend { strokes, texts }
    }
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
    if !scene.outline.is_empty() {
        let mut segs = scene.outline.iter().copied();
        lines(&mut s, OUTLINE, OUTLINE_STROKE_PX, &mut segs)?;
    }
    for mode in [BreakMode::Tension, BreakMode::Shear] {
        let mut segs = scene
            .breaks
            .iter()
            .filter(|b| b.2 == mode)
            .map(|b| (b.0, b.1));
        lines(&mut s, mode_colour(mode), crack_w, &mut segs)?;
    }

    // Legend band: break counts with a sample tick of each colour, and a scale bar.
    let legend = Legend::new(scene, view);
    writeln!(
        s,
        r#"<g stroke-width="{LEGEND_STROKE_PX}" stroke-linecap="round">"#
    )?;
    let bar = legend.strokes.len() - 1;
    for (k, &((x1, y1), (x2, y2), colour)) in legend.strokes.iter().enumerate() {
        let cap = if k == bar {
            r#" stroke-linecap="butt""#
        } else {
            ""
        };
        writeln!(
            s,
            r#"<line x1="{x1:.2}" y1="{y1}" x2="{x2:.2}" y2="{y2}" stroke="{}"{cap}/>"#,
            hex(colour)
        )?;
    }
    writeln!(s, "</g>")?;
    for l in &legend.texts {
        let anchor = if l.ends_at_x {
            r#" text-anchor="end""#
        } else {
            ""
        };
        writeln!(
            s,
            r#"<text x="{:.2}" y="{}"{anchor} font-family="{FONT_FAMILY}" font-size="{LEGEND_FONT_PX}" dominant-baseline="middle">{}</text>"#,
            l.x, l.y, l.text
        )?;
    }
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

    /// Encodes the image as PNG through plotters' bitmap backend, with `labels` drawn on top
    /// in the compiled-in font.
    fn save_png(&self, path: &Path, labels: &[Label]) -> Result<()> {
        register_font()?;
        let size = (self.width, self.height);
        let mut backend = BitMapBackend::new(path, size);
        backend
            .blit_bitmap((0, 0), size, &self.rgb)
            .map_err(|e| draw_error(path, e))?;
        let root = backend.into_drawing_area();
        for l in labels {
            let h = if l.ends_at_x { HPos::Right } else { HPos::Left };
            let style = TextStyle::from((FONT_FAMILY, LEGEND_FONT_PX).into_font())
                .color(&BLACK)
                .pos(Pos::new(h, VPos::Center));
            root.draw_text(&l.text, &style, (l.x.round() as i32, l.y.round() as i32))
                .map_err(|e| draw_error(path, e))?;
        }
        root.present().map_err(|e| draw_error(path, e))
    }
}

/// How a chart series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Draw<'a> {
    /// A line through the points (a lone point as a dot): a measured curve.
    Line,
    /// A line through the points with a dot on each: cases, each a point.
    LinePoints,
    /// A triangle on the bottom of the plot at each point's x, with `label` above it; the
    /// point's y is not used. For cases that have no value on the y axis (a groove has no
    /// specific energy), so the chart still shows every case.
    AxisMarks(&'a str),
    /// A dot at each point, no line: single draws (an ensemble's members).
    Dots,
    /// A line through the points with a dot on each and a vertical bar from `low` to `high`
    /// at each (one `(low, high)` per point; a non-finite one draws no bar): an ensemble's
    /// means with their intervals.
    ErrorBars(&'a [(f64, f64)]),
}

/// One series of a chart.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// Its name in the legend.
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
    pub draw: Draw<'a>,
    /// Index into the chart palette; `None`: the series' position. Lets two series of one
    /// source (a sweep's chips and its grooves) share a colour.
    pub colour: Option<usize>,
}

impl<'a> Series<'a> {
    pub fn line(name: &'a str, points: &'a [(f64, f64)]) -> Self {
        Series {
            name,
            points,
            draw: Draw::Line,
            colour: None,
        }
    }

    pub fn line_points(name: &'a str, points: &'a [(f64, f64)]) -> Self {
        Series {
            draw: Draw::LinePoints,
            ..Series::line(name, points)
        }
    }

    pub fn axis_marks(name: &'a str, points: &'a [(f64, f64)], label: &'a str) -> Self {
        Series {
            draw: Draw::AxisMarks(label),
            ..Series::line(name, points)
        }
    }

    pub fn dots(name: &'a str, points: &'a [(f64, f64)]) -> Self {
        Series {
            draw: Draw::Dots,
            ..Series::line(name, points)
        }
    }

    /// Points with an interval each (`bars`: `(low, high)` per point).
    pub fn error_bars(name: &'a str, points: &'a [(f64, f64)], bars: &'a [(f64, f64)]) -> Self {
        Series {
            draw: Draw::ErrorBars(bars),
            ..Series::line(name, points)
        }
    }

    /// The bars of an error-bar series that are drawn: `(x, low, high)` of finite points
    /// with finite ends.
    fn finite_bars(&self) -> Vec<(f64, f64, f64)> {
        let Draw::ErrorBars(bars) = self.draw else {
            return Vec::new();
        };
        self.points
            .iter()
            .zip(bars)
            .filter(|(p, b)| {
                p.0.is_finite() && p.1.is_finite() && b.0.is_finite() && b.1.is_finite()
            })
            .map(|(p, b)| (p.0, b.0, b.1))
            .collect()
    }

    /// The same series in palette colour `k`.
    pub fn coloured(self, k: usize) -> Self {
        Series {
            colour: Some(k),
            ..self
        }
    }

    /// The points that are drawn: finite ones (x only for axis marks).
    fn finite(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        let marks = matches!(self.draw, Draw::AxisMarks(_));
        self.points
            .iter()
            .copied()
            .filter(move |p| p.0.is_finite() && (marks || p.1.is_finite()))
    }
}

/// Draws a chart of `series` with its title, axis labels, tick labels and legend; the format
/// follows the extension, and both have the same layout (PNG at 1.5× the SVG's pixels).
/// Non-finite points are skipped.
pub fn plot_curves(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> Result<()> {
    let format = format_of(path)?;
    // SVG too: plotters measures the text with the font to lay the chart out.
    register_font()?;
    let ranges = chart_ranges(series);
    let text = ChartText {
        title,
        x_label,
        y_label,
    };
    let drawn = match format {
        Format::Png => {
            let scale = 1.5;
            let size = (
                (scale * f64::from(CHART_SVG.0)) as u32,
                (scale * f64::from(CHART_SVG.1)) as u32,
            );
            let root = BitMapBackend::new(path, size).into_drawing_area();
            draw_chart(&root, scale, &text, ranges, series)
                .and_then(|()| root.present())
                .map_err(|e| e.to_string())
        }
        Format::Svg => {
            let root = SVGBackend::new(path, CHART_SVG).into_drawing_area();
            draw_chart(&root, 1.0, &text, ranges, series)
                .and_then(|()| root.present())
                .map_err(|e| e.to_string())
        }
    };
    drawn.map_err(|e| draw_error(path, e))
}

/// The words on a chart.
struct ChartText<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
}

type Ranges = (std::ops::Range<f64>, std::ops::Range<f64>);

/// Data ranges of all drawn points with a margin (2 %; 5 % in x for dots and marks);
/// degenerate ranges are widened. With axis
/// marks the y range reaches down to 0, so the marks sit on the zero line, below every value;
/// above the values there is room for the legend.
fn chart_ranges(series: &[Series]) -> Ranges {
    let range = |values: &mut dyn Iterator<Item = f64>, margin: f64| {
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        if lo > hi {
            return 0.0..1.0;
        }
        let span = hi - lo;
        if span > 0.0 {
            (lo - margin * span)..(hi + margin * span)
        } else {
            let pad = if lo != 0.0 { 0.05 * lo.abs() } else { 1.0 };
            (lo - pad)..(hi + pad)
        }
    };
    let valued = || {
        series
            .iter()
            .filter(|s| !matches!(s.draw, Draw::AxisMarks(_)))
            .flat_map(Series::finite)
    };
    let marks = series.iter().any(|s| matches!(s.draw, Draw::AxisMarks(_)));
    let zero = marks.then_some(0.0);
    let bar_ends: Vec<f64> = series
        .iter()
        .flat_map(|s| s.finite_bars())
        .flat_map(|(_, lo, hi)| [lo, hi])
        .collect();
    let y = range(
        &mut valued()
            .map(|p| p.1)
            .chain(zero)
            .chain(bar_ends.iter().copied()),
        0.02,
    );
    // Headroom for the legend in the upper right, so that it hides no point: the fraction of
    // the plot's height it takes, from the SVG layout (rows of ~26 px in a plot of ~590 px).
    let legend = if series.is_empty() {
        0.0
    } else {
        (26.0 * series.len() as f64 + 24.0) / 590.0
    };
    let headroom = (y.end - y.start) * legend / (1.0 - legend);
    // Dots and marks at the first and last x need half their width inside the plot, and a
    // mark's label about three times that.
    let x_margin = if series.iter().all(|s| s.draw == Draw::Line) {
        0.02
    } else {
        0.05
    };
    (
        range(
            &mut series.iter().flat_map(Series::finite).map(|p| p.0),
            x_margin,
        ),
        y.start..y.end + headroom,
    )
}

fn draw_chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    scale: f64,
    text: &ChartText,
    (xr, yr): Ranges,
    series: &[Series],
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let px = |v: f64| (scale * v).round() as u32;
    let font = |size: f64| (FONT_FAMILY, scale * size);
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(root)
        .caption(text.title, font(30.0))
        .margin(px(16.0))
        .x_label_area_size(px(56.0))
        .y_label_area_size(px(96.0))
        .build_cartesian_2d(xr.clone(), yr.clone())?;
    let x_reach = xr.start.abs().max(xr.end.abs());
    let y_reach = yr.start.abs().max(yr.end.abs());
    chart
        .configure_mesh()
        .x_desc(text.x_label)
        .y_desc(text.y_label)
        .x_label_formatter(&|v| tick_label(*v, x_reach))
        .y_label_formatter(&|v| tick_label(*v, y_reach))
        .label_style(font(17.0))
        .axis_desc_style(font(21.0))
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(215, 215, 215))
        .axis_style(BLACK.stroke_width(px(1.0)))
        .draw()?;

    let line_width = px(2.0);
    let dot = px(5.0) as i32;
    let sample = px(20.0) as i32;
    let mut mark_row = 0;
    for (k, s) in series.iter().enumerate() {
        let colour = SERIES_PALETTE[s.colour.unwrap_or(k) % SERIES_PALETTE.len()];
        let line = colour.stroke_width(line_width);
        let points: Vec<(f64, f64)> = s.finite().collect();
        match s.draw {
            Draw::Line | Draw::LinePoints if points.len() == 1 => {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        points[0],
                        dot,
                        colour.filled(),
                    )))?
                    .label(s.name)
                    .legend(move |(x, y)| Circle::new((x + sample / 2, y), dot, colour.filled()));
            }
            Draw::Line => {
                chart
                    .draw_series(LineSeries::new(points, line))?
                    .label(s.name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + sample, y)], line));
            }
            Draw::LinePoints => {
                chart.draw_series(LineSeries::new(points.iter().copied(), line))?;
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, dot, colour.filled())))?
                    .label(s.name)
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (sample, 0)], line)
                            + Circle::new((sample / 2, 0), dot, colour.filled())
                    });
            }
            Draw::Dots => {
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, dot, colour.filled())))?
                    .label(s.name)
                    .legend(move |(x, y)| Circle::new((x + sample / 2, y), dot, colour.filled()));
            }
            Draw::ErrorBars(_) => {
                let cap = px(6.0) as i32;
                let bars = s.finite_bars();
                chart.draw_series(
                    bars.iter()
                        .map(|&(x, lo, hi)| PathElement::new(vec![(x, lo), (x, hi)], line)),
                )?;
                // A cap at each end of each bar.
                chart.draw_series(bars.iter().flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)]).map(
                    |end| EmptyElement::at(end) + PathElement::new(vec![(-cap, 0), (cap, 0)], line),
                ))?;
                chart.draw_series(LineSeries::new(points.iter().copied(), line))?;
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, dot, colour.filled())))?
                    .label(s.name)
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (sample, 0)], line)
                            + PathElement::new(vec![(sample / 2, -cap), (sample / 2, cap)], line)
                            + Circle::new((sample / 2, 0), dot, colour.filled())
                    });
            }
            Draw::AxisMarks(label) => {
                // Each series of marks one row higher, so marks of two sources at one x
                // stay apart.
                let lift = -(px(8.0 + 44.0 * f64::from(mark_row)) as i32);
                mark_row += 1;
                let size = px(9.0) as i32;
                let text_style = TextStyle::from(font(15.0).into_font())
                    .color(&colour)
                    .pos(Pos::new(HPos::Center, VPos::Bottom));
                let above = lift - size - px(3.0) as i32;
                chart
                    .draw_series(points.iter().map(|&(x, _)| {
                        EmptyElement::at((x, yr.start))
                            + TriangleMarker::new((0, lift), size, colour.filled())
                            + Text::new(label.to_string(), (0, above), text_style.clone())
                    }))?
                    .label(s.name)
                    .legend(move |(x, y)| {
                        TriangleMarker::new((x + sample / 2, y), px(7.0) as i32, colour.filled())
                    });
            }
        }
    }
    if !series.is_empty() {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .margin(px(10.0))
            .legend_area_size(px(30.0))
            .label_font(font(17.0))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
    }
    Ok(())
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
        render_specimen(&png, &sim, None, None).unwrap();
        assert_png(&png);

        let svg = dir.0.join("specimen.svg");
        render_specimen(&svg, &sim, None, None).unwrap();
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
            render_specimen(&path, &sim, Some(&groups), None).unwrap();
        }
        assert_png(&dir.0.join("chips.png"));
        let text = read_svg(&dir.0.join("chips.SVG"));
        for g in &GROUP_PALETTE[..3] {
            assert!(text.contains(&hex(*g)));
        }
        assert!(!text.contains("main chip outline"));

        // The first row of grains outlined: a legend entry and a ring of thin black lines
        // round them, none on the grains' far side; indices past the particles are skipped.
        let first_row: Vec<u32> = (0..14).chain([n as u32 + 5]).collect();
        for name in ["outlined.png", "outlined.svg"] {
            let path = dir.0.join(name);
            render_specimen(&path, &sim, Some(&groups), Some(&first_row)).unwrap();
        }
        assert_png(&dir.0.join("outlined.png"));
        let text = read_svg(&dir.0.join("outlined.svg"));
        assert!(text.contains("main chip outline"));
        let stroke = format!(
            r#"<g stroke="{}" stroke-width="{OUTLINE_STROKE_PX:.2}""#,
            hex(OUTLINE)
        );
        let group = &text[text.find(&stroke).expect("an outline group")..];
        let ring = &group[..group.find("</g>").unwrap()];
        assert!(ring.matches("<line").count() > 100, "{ring}");

        let err = render_specimen(&dir.0.join("x.jpg"), &sim, None, None).unwrap_err();
        assert!(err.to_string().contains(".jpg"), "{err}");
        assert!(render_specimen(&dir.0.join("x"), &sim, None, None).is_err());
        assert!(render_specimen(&dir.0.join("x.png"), &sim, Some(&groups[1..]), None).is_err());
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
        render_specimen(&dir.0.join("e.png"), &sim, None, None).unwrap();
        render_specimen(&dir.0.join("e.svg"), &sim, None, None).unwrap();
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
        let series = [
            Series::line("axial", &stress),
            Series::line("lateral", &lateral),
            Series::line("peak", &single),
        ];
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
            assert!(render_specimen(&path, &tiny_sim(), None, None).is_err());
        }
    }

    /// The pixels of a PNG as RGB rows, and its width.
    fn decode_png(path: &Path) -> (Vec<[u8; 3]>, usize) {
        let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
        let mut reader = decoder.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
        let pixels = buf[..info.buffer_size()]
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        (pixels, info.width as usize)
    }

    /// How many pixels in the box `xs` × `ys` are clearly not white.
    fn ink(
        (pixels, width): &(Vec<[u8; 3]>, usize),
        xs: std::ops::Range<usize>,
        ys: std::ops::Range<usize>,
    ) -> usize {
        ys.flat_map(|y| xs.clone().map(move |x| y * width + x))
            .filter(|&k| pixels[k].iter().any(|&c| c < 200))
            .count()
    }

    /// The title band, the left margin (where the y label goes, left of the tick labels) and
    /// the bottom margin (the x label, below the tick labels) of a PNG chart hold only text:
    /// blank with blank labels, inked with real ones. So a font that fails to load, or lacks
    /// the labels' glyphs, fails here.
    #[test]
    fn chart_png_draws_its_words() {
        let dir = TempDir::new("words");
        let curve: Vec<(f64, f64)> = (0..50).map(|k| (k as f64, (k * k) as f64)).collect();
        let series = [Series::line("pass 1", &curve)];
        let margins = |title: &str, x: &str, y: &str| {
            let path = dir.0.join("words.png");
            plot_curves(&path, title, x, y, &series).unwrap();
            let image = decode_png(&path);
            assert_eq!(image.0.len(), 1536 * 1080);
            [
                ink(&image, 0..1536, 0..60),
                ink(&image, 0..80, 150..900),
                ink(&image, 200..1400, 1010..1080),
            ]
        };
        assert_eq!(
            margins(" ", " ", " "),
            [0, 0, 0],
            "the margins hold text only"
        );
        let inked = margins(
            "Normal force vs penetration",
            "penetration (mm)",
            "σ (MPa) ≤ √2 µm² × 10³ − 1",
        );
        for (ink, place) in inked.iter().zip(["title", "y label", "x label"]) {
            assert!(*ink > 100, "no {place} drawn: {ink} inked pixels");
        }
    }

    /// The specimen's PNG has its legend band: text right of the sample ticks.
    #[test]
    fn specimen_png_has_its_legend() {
        let dir = TempDir::new("legend");
        let path = dir.0.join("specimen.png");
        render_specimen(&path, &tiny_sim(), None, None).unwrap();
        let image = decode_png(&path);
        let band = LEGEND_BAND_PX as usize;
        assert!(ink(&image, 38..220, 0..band) > 50, "no break counts drawn");
    }

    /// Axis marks sit on the bottom of the plot with their label, and the y range reaches 0
    /// for them; the legend names every series.
    #[test]
    fn axis_marks_label_the_cases_without_a_value() {
        let dir = TempDir::new("marks");
        let chips = [(10.0, 15.0), (12.5, 16.6)];
        let grooves = [(15.9, f64::NAN), (5.0, f64::NAN)];
        let series = [
            Series::line_points("main chip", &chips).coloured(0),
            Series::axis_marks("groove (no main chip)", &grooves, "groove").coloured(0),
        ];
        let (xr, yr) = chart_ranges(&series);
        assert!(xr.start < 5.0 && xr.end > 15.9, "{xr:?}");
        assert!(yr.start <= 0.0 && yr.end > 16.6, "{yr:?}");
        let svg = dir.0.join("se.svg");
        plot_curves(&svg, "Specific energy", "s/p", "MJ/m³", &series).unwrap();
        let text = read_svg(&svg);
        let labels = text.lines().filter(|l| l.trim() == "groove").count();
        assert_eq!(labels, 2, "{text}");
        // One triangle per groove and one in the legend; one dot per chip and one in the legend.
        assert_eq!(text.matches("<polygon").count(), 3);
        assert_eq!(text.matches("<circle").count(), 3);
        assert!(text.contains("groove (no main chip)") && text.contains("main chip"));
        plot_curves(
            &dir.0.join("se.png"),
            "Specific energy",
            "s/p",
            "MJ/m³",
            &series,
        )
        .unwrap();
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
        assert_eq!(scale_bar(0.009).1, "5 mm");
        assert_eq!(scale_bar(3.0).1, "2 m");
    }
}
