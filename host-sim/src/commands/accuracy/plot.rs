//! The Pareto plot of the study.

use super::table::Row;
use super::{AccuracyError, SCENES};
use crate::imaging;
use crate::numeric::formats::TableMode;
use std::path::Path;

/// DejaVu Sans, where Debian's fonts-dejavu-core puts it: the PNG plot's text.
const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// The Pareto plot: angle error p99 against instructions per fragment on the scene corpus,
/// one series per table size, as `pareto.png` and `pareto.svg` (plotters, text in DejaVu
/// Sans). Without the font no plot is written (and the study says so).
pub fn plot(rows: &[Row], dir: &Path) -> Result<(), AccuracyError> {
    use plotters::prelude::*;
    let pts: Vec<&Row> = rows.iter().filter(|r| r.effects == SCENES && r.instructions.is_some()).collect();
    if pts.is_empty() {
        return Ok(());
    }
    // Text is laid out with the font in both backends.
    let Ok(font) = std::fs::read(FONT) else {
        eprintln!("footprint accuracy: {FONT} missing (Debian fonts-dejavu-core): no plot");
        return Ok(());
    };
    plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(font.into_boxed_slice()))
        .map_err(|_| AccuracyError::Plot(format!("{FONT}: not a usable font")))?;
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area(), &pts)?;
    imaging::write_atomic(&dir.join("pareto.svg"), svg.as_bytes())?;
    let (w, h) = (900u32, 560u32);
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    draw(BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(), &pts)?;
    Ok(imaging::write_png_rgb8(&dir.join("pareto.png"), w, h, &rgb)?)
}

fn draw<DB: plotters::prelude::DrawingBackend>(
    root: plotters::drawing::DrawingArea<DB, plotters::coord::Shift>,
    pts: &[&Row],
) -> Result<(), AccuracyError> {
    use plotters::prelude::*;
    let xs: Vec<f64> = pts.iter().filter_map(|r| r.instructions).collect();
    let ys: Vec<f64> = pts.iter().map(|r| r.accuracy.angle[0].max(1e-3)).collect();
    let (x0, x1) =
        (xs.iter().cloned().fold(f64::INFINITY, f64::min) * 0.95, xs.iter().cloned().fold(0.0, f64::max) * 1.05);
    let (y0, y1) =
        (ys.iter().cloned().fold(f64::INFINITY, f64::min) * 0.5, ys.iter().cloned().fold(0.0, f64::max) * 2.0);
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| AccuracyError::Plot(e.to_string());
    root.fill(&WHITE).map_err(err)?;
    // The formats whose lod misses 0.01 level (p99) on the scenes, named in the caption.
    let mut coarse: Vec<&str> = pts.iter().filter(|r| r.accuracy.lod[1] >= 0.01).map(|r| r.format.name()).collect();
    coarse.dedup();
    let lod = if coarse.is_empty() { String::new() } else { format!(" except {}", coarse.join(", ")) };
    let caption = format!("Angle error p99 on the scene corpus (lod p99 < 0.01{lod}) against cost");
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("instructions per fragment (callgrind, x86_64, all effects)")
        .y_desc("angle error p99 (degrees; 0 shown at 0.001)")
        .draw()
        .map_err(err)?;
    for (i, mode) in TableMode::ALL.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        let series: Vec<(f64, f64, &str)> = pts
            .iter()
            .filter(|r| r.mode == *mode)
            .map(|r| (r.instructions.unwrap_or(1.0), r.accuracy.angle[0].max(1e-3), r.format.name()))
            .collect();
        chart
            .draw_series(series.iter().map(|(x, y, _)| Circle::new((*x, *y), 5, colour.filled())))
            .map_err(err)?
            .label(format!("table {}", mode.name()))
            .legend(move |(x, y)| Circle::new((x, y), 5, colour.filled()));
        chart
            .draw_series(series.iter().map(|(x, y, n)| Text::new(n.to_string(), (*x, *y), ("sans-serif", 11))))
            .map_err(err)?;
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE).draw().map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
