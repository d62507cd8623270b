//! Figures: line plots of time series to PNG (or SVG), with an embedded font so that they
//! render the same on any machine.

use std::path::Path;
use std::sync::Once;

use anyhow::{Context, Result, anyhow};
use plotters::prelude::*;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        // DejaVu Sans (Bitstream Vera licence, assets/fonts/DejaVu-LICENSE.txt).
        let bytes: &'static [u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, bytes);
    });
}

/// Draw into `path` with `draw(area, args...)`: SVG by the path's extension, else PNG.
macro_rules! render {
    ($path:expr, $size:expr, $draw:ident($($arg:expr),*)) => {{
        register_font();
        if $path.extension().is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
            $draw(SVGBackend::new($path, $size).into_drawing_area(), $($arg),*)?;
        } else {
            $draw(BitMapBackend::new($path, $size).into_drawing_area(), $($arg),*)?;
        }
        // plotters reports some write failures only on drop; check the file is there.
        std::fs::metadata($path).with_context(|| format!("{}: the figure was not written", $path.display()))?;
        Ok(())
    }};
}

/// The legend box every figure uses.
fn legend<'a, DB: DrawingBackend + 'a, CT: plotters::coord::CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
}

/// One line of a panel.
#[derive(Debug)]
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// (x, y) points.
    pub points: &'a [(f64, f64)],
}

/// One panel: a title, axis labels with units, and its lines.
#[derive(Debug)]
pub struct Panel<'a> {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Lines.
    pub series: Vec<Series<'a>>,
    /// Horizontal reference lines (value, label), e.g. an MSL.
    pub hlines: Vec<(f64, String)>,
    /// Vertical markers (time, label), e.g. the instant a lashing parted.
    pub vlines: Vec<(f64, String)>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// Draw panels stacked vertically into `path` (PNG, or SVG by extension).
pub fn line_panels(path: &Path, panels: &[Panel<'_>]) -> Result<()> {
    render!(path, (1200, 320 * panels.len() as u32 + 20), draw(panels))
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, panels: &[Panel<'_>]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing the figure: {e}");
    root.fill(&WHITE).map_err(e)?;
    let areas = root.margin(10, 10, 10, 10).split_evenly((panels.len(), 1));
    for (area, p) in areas.iter().zip(panels) {
        let kept: Vec<Vec<(f64, f64)>> = p.series.iter().map(|s| plottable(s.points)).collect();
        let left_out: usize = p.series.iter().zip(&kept).map(|(s, k)| s.points.len() - k.len()).sum();
        if left_out > 0 {
            lashsim_bus::writeln_err(&format!(
                "warning: figure `{}`: {left_out} point(s) that are not finite or lie beyond ±{PLOT_LIMIT:e} were left out",
                p.title
            ));
        }
        let hlines: Vec<&(f64, String)> = p.hlines.iter().filter(|(v, _)| drawable(*v)).collect();
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for points in &kept {
            for &(x, y) in points {
                x0 = x0.min(x);
                x1 = x1.max(x);
                y0 = y0.min(y);
                y1 = y1.max(y);
            }
        }
        for (v, _) in &hlines {
            y0 = y0.min(*v);
            y1 = y1.max(*v);
        }
        if x0 > x1 {
            (x0, x1) = (0.0, 1.0);
        }
        if y0 > y1 {
            (y0, y1) = (0.0, 1.0);
        }
        // A span too narrow for its magnitude has no ticks to draw: widen it.
        if x1 - x0 <= 1e-9 * x0.abs().max(1.0) {
            (x0, x1) = (x0 - 1.0, x1 + 1.0);
        }
        if y1 - y0 <= 1e-9 * y0.abs().max(1.0) {
            (y0, y1) = (y0 - 1.0, y1 + 1.0);
        }
        let pad = 0.05 * (y1 - y0);
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 22))
            .margin(8)
            .x_label_area_size(42)
            .y_label_area_size(70)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(&p.x_label)
            .y_desc(&p.y_label)
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e)?;
        for (i, (s, points)) in p.series.iter().zip(&kept).enumerate() {
            let c = COLOURS[i % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(points.iter().copied(), c.stroke_width(2)))
                .map_err(e)?
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        }
        for (v, label) in hlines {
            let c = RGBColor(90, 90, 90);
            chart
                .draw_series(LineSeries::new([(x0, *v), (x1, *v)], c.stroke_width(1)))
                .map_err(e)?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(1)));
        }
        for (x, label) in p.vlines.iter().filter(|(x, _)| drawable(*x)) {
            let c = RGBColor(200, 0, 0);
            let (lo, hi) = (y0 - pad, y1 + pad);
            chart
                .draw_series(DashedLineSeries::new([(*x, lo), (*x, hi)], 6, 4, c.stroke_width(2)))
                .map_err(e)?
                .label(label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        }
        legend(&mut chart).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

/// The largest magnitude a figure draws, in its own units (kN, degrees, seconds): beyond it
/// a value is a numerical blow-up, not a load, and plotters would spend for ever laying out
/// an axis that wide.
pub const PLOT_LIMIT: f64 = 1e9;

/// Whether a figure can draw value `v`: finite, within ±[`PLOT_LIMIT`].
fn drawable(v: f64) -> bool {
    v.is_finite() && v.abs() <= PLOT_LIMIT
}

/// The points of a series that a figure can draw.
fn plottable(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points.iter().copied().filter(|&(x, y)| drawable(x) && drawable(y)).collect()
}

/// A long series thinned for drawing as it is read, in memory that does not grow with it:
/// the points fall in buckets of equal counts, and of each bucket the lowest and the highest
/// point are kept (in their order), so every peak stays visible and the drawn maximum is the
/// series' maximum. When `2 × buckets` buckets are full, neighbours are merged and each bucket
/// takes twice as many points; a series of fewer than `2 × buckets` points is kept whole.
#[derive(Debug, Clone)]
pub struct Envelope {
    buckets: usize,
    per: u64,
    done: Vec<Extremes>,
    current: Option<Extremes>,
    in_current: u64,
    seen: u64,
}

/// A bucket's lowest and highest point, each with its place in the series.
#[derive(Debug, Clone, Copy)]
struct Extremes {
    lo: (u64, (f64, f64)),
    hi: (u64, (f64, f64)),
}

impl Extremes {
    /// Of two buckets, the lower low and the higher high; ties go to the earlier point.
    fn merge(a: Self, b: Self) -> Self {
        Self { lo: if b.lo.1.1 < a.lo.1.1 { b.lo } else { a.lo }, hi: if b.hi.1.1 > a.hi.1.1 { b.hi } else { a.hi } }
    }
}

impl Envelope {
    /// An empty series, to be kept in between `buckets` and `2 × buckets` buckets (at least 1).
    pub fn new(buckets: usize) -> Self {
        Self { buckets: buckets.max(1), per: 1, done: Vec::new(), current: None, in_current: 0, seen: 0 }
    }

    /// The next point of the series.
    pub fn push(&mut self, p: (f64, f64)) {
        let at = (self.seen, p);
        self.seen += 1;
        let e = Extremes { lo: at, hi: at };
        self.current = Some(self.current.map_or(e, |c| Extremes::merge(c, e)));
        self.in_current += 1;
        if self.in_current == self.per {
            self.done.push(self.current.take().expect("just set"));
            self.in_current = 0;
            if self.done.len() == 2 * self.buckets {
                self.done = self.done.chunks(2).map(|c| Extremes::merge(c[0], c[1])).collect();
                self.per *= 2;
            }
        }
    }

    /// Whether no point was pushed.
    pub fn is_empty(&self) -> bool {
        self.seen == 0
    }

    /// The points kept, in the series' order.
    pub fn points(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(2 * self.done.len() + 2);
        for e in self.done.iter().chain(self.current.as_ref()) {
            let (a, b) = if e.lo.0 <= e.hi.0 { (e.lo, e.hi) } else { (e.hi, e.lo) };
            out.push(a.1);
            if b.0 != a.0 {
                out.push(b.1);
            }
        }
        out
    }
}

/// A bar chart: one bar per label, with horizontal reference lines (value, label).
pub fn bars(path: &Path, title: &str, y_label: &str, bars: &[(String, f64)], hlines: &[(f64, String)]) -> Result<()> {
    render!(path, (1000, 560), draw_bars(title, y_label, bars, hlines))
}

fn draw_bars<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    y_label: &str,
    bars: &[(String, f64)],
    hlines: &[(f64, String)],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("drawing the figure: {e}");
    root.fill(&WHITE).map_err(e)?;
    let left_out = bars.iter().filter(|b| !drawable(b.1)).count();
    if left_out > 0 {
        lashsim_bus::writeln_err(&format!(
            "warning: figure `{title}`: {left_out} bar(s) that are not finite or lie beyond ±{PLOT_LIMIT:e} were left out"
        ));
    }
    let bars: Vec<(String, f64)> = bars.iter().map(|b| (b.0.clone(), if drawable(b.1) { b.1 } else { 0.0 })).collect();
    let hlines: Vec<&(f64, String)> = hlines.iter().filter(|h| drawable(h.0)).collect();
    let top = bars.iter().map(|b| b.1).chain(hlines.iter().map(|h| h.0)).fold(0.0f64, f64::max).max(1e-9) * 1.15;
    let n = bars.len().max(1);
    let labels: Vec<String> = bars.iter().map(|b| b.0.clone()).collect();
    let mut chart = ChartBuilder::on(&root.margin(10, 10, 10, 10))
        .caption(title, ("sans-serif", 22))
        .margin(8)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d((0..n.max(2) - 1).into_segmented(), 0.0..top)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("lashing")
        .y_desc(y_label)
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(i) => labels.get(*i).cloned().unwrap_or_default(),
            _ => String::new(),
        })
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    chart
        .draw_series(bars.iter().enumerate().map(|(i, b)| {
            let c = if b.1 > 1.0 { COLOURS[1] } else { COLOURS[0] };
            let mut r = Rectangle::new([(SegmentValue::Exact(i), 0.0), (SegmentValue::Exact(i + 1), b.1)], c.filled());
            r.set_margin(0, 0, 12, 12);
            r
        }))
        .map_err(e)?;
    for (v, label) in &hlines {
        let c = RGBColor(90, 90, 90);
        chart
            .draw_series(LineSeries::new(
                [(SegmentValue::Exact(0), *v), (SegmentValue::Exact(n), *v)],
                c.stroke_width(2),
            ))
            .map_err(e)?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    if !hlines.is_empty() {
        legend(&mut chart).map_err(e)?;
    }
    root.present().map_err(e)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::Envelope;
    use proptest::prelude::*;

    /// The reference, written out by hand: the series cut into buckets of `per` points, and of
    /// each the first lowest and the first highest point, in their order.
    fn by_hand(points: &[(f64, f64)], per: usize) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for c in points.chunks(per) {
            let (mut lo, mut hi) = (0, 0);
            for (i, p) in c.iter().enumerate() {
                if p.1 < c[lo].1 {
                    lo = i;
                }
                if p.1 > c[hi].1 {
                    hi = i;
                }
            }
            out.push(c[lo.min(hi)]);
            if lo != hi {
                out.push(c[lo.max(hi)]);
            }
        }
        out
    }

    proptest! {
        #[test]
        fn the_streamed_envelope_is_the_buckets_extremes(
            // Few distinct values, so that ties (which go to the earlier point) are common.
            ys in proptest::collection::vec((-6i32..6).prop_map(f64::from), 0..3000),
            buckets in 1usize..40,
        ) {
            let points: Vec<(f64, f64)> = ys.iter().enumerate().map(|(i, y)| (i as f64 * 0.01, *y)).collect();
            let mut e = Envelope::new(buckets);
            for p in &points {
                e.push(*p);
            }
            let kept = e.points();
            // Short series are kept whole; longer ones in buckets of a power of two points, of
            // which there are between `buckets` and `2 × buckets`.
            // (A merge happens when 2 × buckets are full, so `per` is the least power of two
            // with fewer than 2 × buckets full buckets.)
            let mut per = 1;
            while points.len() / per >= 2 * buckets {
                per *= 2;
            }
            if points.len() < 2 * buckets {
                prop_assert_eq!(&kept, &points);
            }
            prop_assert!(kept.len() <= 4 * buckets + 2);
            prop_assert_eq!(&kept, &by_hand(&points, per));
            if let (Some(max), Some(min)) = (
                ys.iter().copied().reduce(f64::max),
                ys.iter().copied().reduce(f64::min),
            ) {
                prop_assert!(kept.iter().any(|p| p.1 == max) && kept.iter().any(|p| p.1 == min));
            }
        }
    }
}
