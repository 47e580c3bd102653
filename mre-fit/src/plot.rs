//! The two PNGs, one panel per current: the fitted loop over the measured
//! points (the paper's Fig. 7 analogue) and the best RMSE per generation
//! (the Fig. 4 analogue).

use crate::error::Error;
use crate::fit::CurrentFit;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

const SIZE_PER_PANEL: (u32, u32) = (640, 480);

type Chart<'a> = ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn err<E: std::fmt::Display>(e: E) -> Error {
    Error::Plot(e.to_string())
}

/// (lo, hi) of `values` widened by 5 % so nothing sits on the frame.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
    let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// A panel with axes; titles and labels only when a font is available.
/// `x_decimals`: digits after the point on the x axis (0 for generations).
fn chart<'a>(
    area: &Area<'a>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
    desc: (&str, &str),
    x_decimals: usize,
    text: bool,
) -> Result<Chart<'a>, Error> {
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(12)
        .x_label_area_size(if text { 42 } else { 8 })
        .y_label_area_size(if text { 70 } else { 8 });
    if text {
        builder.caption(title, ("sans-serif", 20));
    }
    let mut chart = builder.build_cartesian_2d(x.0..x.1, y.0..y.1).map_err(err)?;
    let mut mesh = chart.configure_mesh();
    let x_label = |v: &f64| format!("{v:.x_decimals$}");
    if text {
        mesh.x_desc(desc.0).y_desc(desc.1).x_label_formatter(&x_label);
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(err)?;
    Ok(chart)
}

fn legend(chart: &mut Chart<'_>, text: bool) -> Result<(), Error> {
    if text {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

/// Draws `panels` side by side into an RGB buffer and writes it as PNG.
fn render(path: &Path, panels: usize, draw: impl FnOnce(&Area<'_>) -> Result<(), Error>) -> Result<(), Error> {
    let (w, h) = (SIZE_PER_PANEL.0 * panels as u32, SIZE_PER_PANEL.1);
    let mut rgb = vec![0u8; 3 * w as usize * h as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        draw(&root)?;
        root.present().map_err(err)?;
    }
    let io = |e: std::io::Error| Error::write(path, e);
    let png_err = |e: png::EncodingError| Error::write(path, e);
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?), w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(png_err)?;
    writer.write_image_data(&rgb).map_err(png_err)?;
    writer.finish().map_err(png_err)
}

fn loops(root: &Area<'_>, fits: &[CurrentFit], text: bool) -> Result<(), Error> {
    for (area, fit) in root.split_evenly((1, fits.len())).iter().zip(fits) {
        let d = &fit.data;
        let model: Vec<f64> = (0..d.len()).map(|k| fit.params.force(d.x[k], d.v[k])).collect();
        let x = range(d.x.iter().copied());
        let y = range(d.f.iter().chain(&model).copied());
        let title = format!("{} A: RMSE {:.4} N", fit.current, fit.rmse);
        let mut chart = chart(area, &title, x, y, ("displacement [mm]", "force [N]"), 1, text)?;
        let measured =
            d.x.iter()
                .zip(&d.f)
                .map(|(&x, &f)| Circle::new((x, f), 2, RGBColor(90, 90, 90).filled()));
        chart
            .draw_series(measured)
            .map_err(err)?
            .label("measured")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, RGBColor(90, 90, 90).filled()));
        // One line per record: the model follows each record's own time order.
        let mut start = 0;
        for (i, source) in fit.sources.iter().enumerate() {
            let segment = (start..start + source.points).map(|k| (d.x[k], model[k]));
            let series = chart
                .draw_series(LineSeries::new(segment, RED.stroke_width(2)))
                .map_err(err)?;
            if i == 0 {
                series
                    .label("fitted")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(2)));
            }
            start += source.points;
        }
        legend(&mut chart, text)?;
    }
    Ok(())
}

fn convergence(root: &Area<'_>, fits: &[CurrentFit], text: bool) -> Result<(), Error> {
    for (area, fit) in root.split_evenly((1, fits.len())).iter().zip(fits) {
        let h = &fit.outcome.history;
        let x = (0.0, h.len().max(2) as f64 - 1.0);
        let y = range(h.iter().map(|g| g.best_rmse).chain([fit.scan.optimum.rmse]));
        let title = format!("{} A: {} generations", fit.current, fit.outcome.generations);
        let mut chart = chart(area, &title, x, y, ("generation", "best RMSE [N]"), 0, text)?;
        let best = h.iter().map(|g| (g.generation as f64, g.best_rmse));
        chart
            .draw_series(LineSeries::new(best, BLUE.stroke_width(2)))
            .map_err(err)?
            .label("GA best")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        let optimum = [(x.0, fit.scan.optimum.rmse), (x.1, fit.scan.optimum.rmse)];
        chart
            .draw_series(LineSeries::new(optimum, BLACK.stroke_width(1)))
            .map_err(err)?
            .label("least-squares optimum")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1)));
        legend(&mut chart, text)?;
    }
    Ok(())
}

/// Writes `fit_loops.png` and `convergence.png` into `dir`. Returns their
/// paths and, when the plots carry no text, why.
pub fn write(dir: &Path, fits: &[CurrentFit]) -> Result<(Vec<PathBuf>, Option<Error>), Error> {
    if fits.is_empty() {
        return Ok((vec![], None));
    }
    std::fs::create_dir_all(dir).map_err(|e| Error::create_dir(dir, e))?;
    let no_text = crate::font::register().err();
    let text = no_text.is_none();
    let (a, b) = (dir.join("fit_loops.png"), dir.join("convergence.png"));
    render(&a, fits.len(), |root| loops(root, fits, text))?;
    render(&b, fits.len(), |root| convergence(root, fits, text))?;
    Ok((vec![a, b], no_text))
}
