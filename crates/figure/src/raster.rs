//! Rasterizing the SVG of a figure to PNG with `resvg`.
//!
//! `resvg` is built without its text stack (no `text`, `system-fonts` or `memmap-fonts`
//! features): the SVG of [`to_svg`] carries its text as glyph outlines, so rendering needs
//! no font and never looks one up on the system. It is also built without raster-image
//! decoders; our SVG references no images.

use std::path::Path;

use anyhow::{anyhow, bail, Context, Result};
use resvg::tiny_skia::{Color, Pixmap, Transform};

use shellindent_files::write_atomic;

use crate::{to_svg, Figure};

/// Largest PNG side we agree to allocate.
const MAX_SIDE: u32 = 16_384;

/// The PNG size of `figure`: its size times [`Figure::png_scale`], rounded.
pub fn png_size(figure: &Figure) -> Result<(u32, u32)> {
    figure.check()?;
    let side = |v: f64| -> Result<u32> {
        let px = (v * figure.png_scale).round();
        if !(1.0..=f64::from(MAX_SIDE)).contains(&px) {
            bail!(
                "a PNG side of {px} pixels is outside 1..={MAX_SIDE} (size {v} × png_scale {})",
                figure.png_scale
            );
        }
        Ok(px as u32)
    };
    Ok((side(figure.width)?, side(figure.height)?))
}

/// The PNG file contents for `figure` (8-bit RGBA, white background).
pub fn render_png(figure: &Figure) -> Result<Vec<u8>> {
    let (w, h) = png_size(figure)?;
    let svg = to_svg(figure);
    // Default options: no font database exists in this build, and no external resources
    // are referenced.
    let tree = resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default())
        .context("the figure's SVG did not parse (a bug in the figure writer)")?;
    let mut pixmap = Pixmap::new(w, h).ok_or_else(|| anyhow!("cannot allocate a {w}×{h} image"))?;
    pixmap.fill(Color::WHITE);
    let sx = w as f32 / tree.size().width();
    let sy = h as f32 / tree.size().height();
    resvg::render(&tree, Transform::from_scale(sx, sy), &mut pixmap.as_mut());
    pixmap.encode_png().context("PNG encoding failed")
}

/// Writes `figure` as a PNG to `path` (atomically, see [`shellindent_files::write_atomic`]).
pub fn write_png(figure: &Figure, path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let bytes = render_png(figure).with_context(|| format!("cannot draw {}", path.display()))?;
    Ok(write_atomic(path, &bytes)?)
}
