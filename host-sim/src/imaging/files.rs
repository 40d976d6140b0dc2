//! Output files written whole or not at all: any bytes, PNG, NumPy `.npy`.

use super::images::{display, Image, ToneMap};
use image::{codecs::png::PngEncoder, ExtendedColorType, ImageEncoder};
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` whole or not at all: into a new temporary file in the same
/// directory (`tempfile`), flushed to disk, then renamed over `path`. On any failure the
/// temporary file is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// [`write_atomic`] of what `write` writes.
fn write_atomic_with(path: &Path, write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>) -> Result<(), String> {
    let fail = |e: std::io::Error| format!("{}: cannot write: {e}", path.display());
    if path.file_name().is_none() {
        return Err(format!("{}: not a file path", path.display()));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::Builder::new().prefix(".footprint-").suffix(".tmp").tempfile_in(dir).map_err(fail)?;
    write(tmp.as_file_mut()).and_then(|()| tmp.as_file().sync_all()).map_err(fail)?;
    tmp.persist(path).map(drop).map_err(|e| fail(e.error))
}

/// Writes an 8-bit RGB PNG of `width x height` from `rgb` (3 bytes a pixel, row 0 at the
/// top), whole or not at all.
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), String> {
    if rgb.len() as u64 != 3 * u64::from(width) * u64::from(height) {
        return Err(format!("{}: {} bytes given for a {width}x{height} RGB image", path.display(), rgb.len()));
    }
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(rgb, width, height, ExtendedColorType::Rgb8)
        .map_err(|e| format!("{}: cannot encode PNG: {e}", path.display()))?;
    write_atomic(path, &png)
}

/// Writes `img` as an 8-bit sRGB RGB PNG after the tone map `tm`, whole or not at all.
pub fn write_png(path: &Path, img: &Image, tm: ToneMap) -> Result<(), String> {
    if img.pixels.len() as u64 != u64::from(img.width) * u64::from(img.height) {
        return Err(format!("{}: {} pixels in a {}x{} image", path.display(), img.pixels.len(), img.width, img.height));
    }
    let bytes: Vec<u8> = display(img, tm).iter().flat_map(|p| p.map(|c| (c * 255.0).round() as u8)).collect();
    write_png_rgb8(path, img.width, img.height, &bytes)
}

/// Writes a `(rows, cols)` .npy file in C order of `data` (`npyz`'s dtype for `T`:
/// little-endian `<f4`, `<i4`, `|u1`), whole or not at all.
pub fn write_npy<T: npyz::AutoSerialize>(path: &Path, rows: usize, cols: usize, data: &[T]) -> Result<(), String> {
    if rows.checked_mul(cols) != Some(data.len()) {
        return Err(format!("{}: {} values given for shape ({rows}, {cols})", path.display(), data.len()));
    }
    write_atomic_with(path, |f| {
        use npyz::WriterBuilder;
        let shape = [rows as u64, cols as u64];
        let mut w =
            npyz::WriteOptions::new().default_dtype().shape(&shape).writer(std::io::BufWriter::new(f)).begin_nd()?;
        w.extend(data.iter())?;
        w.finish()
    })
}
