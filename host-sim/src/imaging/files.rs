//! Output files written whole or not at all: any bytes, PNG, NumPy `.npy`.

use super::images::{display, Image, ToneMap};
use image::{codecs::png::PngEncoder, ExtendedColorType, ImageEncoder};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output file (or its folder) was not written; the file is then untouched.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// Creating, writing, flushing or renaming failed.
    #[error("{}: cannot write: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The path names no file (it ends in `..` or is a root).
    #[error("{}: not a file path", path.display())]
    NotAFile {
        /// The path.
        path: PathBuf,
    },
    /// The data does not have the shape it is written as (a bug of the caller).
    #[error("{}: {given} values given for {shape}", path.display())]
    Shape {
        /// The file.
        path: PathBuf,
        /// How many values (bytes, pixels) were given.
        given: usize,
        /// The shape they were to fill.
        shape: String,
    },
    /// The PNG encoder refused the image.
    #[error("{}: cannot encode PNG: {source}", path.display())]
    Png {
        /// The file.
        path: PathBuf,
        /// What the encoder said.
        source: image::ImageError,
    },
}

/// Creates `dir` and its parents (`std::fs::create_dir_all`).
pub fn create_dir(dir: &Path) -> Result<(), WriteError> {
    std::fs::create_dir_all(dir).map_err(|source| WriteError::Io { path: dir.to_path_buf(), source })
}

/// Writes `bytes` to `path` whole or not at all: into a new temporary file in the same
/// directory (`tempfile`), flushed to disk, then renamed over `path`. On any failure the
/// temporary file is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic_with(path, |f| f.write_all(bytes))
}

/// [`write_atomic`] of what `write` writes.
fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut std::fs::File) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    let fail = |source: std::io::Error| WriteError::Io { path: path.to_path_buf(), source };
    if path.file_name().is_none() {
        return Err(WriteError::NotAFile { path: path.to_path_buf() });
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
pub fn write_png_rgb8(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), WriteError> {
    if rgb.len() as u64 != 3 * u64::from(width) * u64::from(height) {
        let shape = format!("a {width}x{height} RGB image (bytes)");
        return Err(WriteError::Shape { path: path.to_path_buf(), given: rgb.len(), shape });
    }
    let mut png = Vec::new();
    PngEncoder::new(&mut png)
        .write_image(rgb, width, height, ExtendedColorType::Rgb8)
        .map_err(|source| WriteError::Png { path: path.to_path_buf(), source })?;
    write_atomic(path, &png)
}

/// Writes `img` as an 8-bit sRGB RGB PNG after the tone map `tm`, whole or not at all.
pub fn write_png(path: &Path, img: &Image, tm: ToneMap) -> Result<(), WriteError> {
    if img.pixels.len() as u64 != u64::from(img.width) * u64::from(img.height) {
        let shape = format!("a {}x{} image (pixels)", img.width, img.height);
        return Err(WriteError::Shape { path: path.to_path_buf(), given: img.pixels.len(), shape });
    }
    let bytes: Vec<u8> = display(img, tm).iter().flat_map(|p| p.map(|c| (c * 255.0).round() as u8)).collect();
    write_png_rgb8(path, img.width, img.height, &bytes)
}

/// Writes a `(rows, cols)` .npy file in C order of `data` (`npyz`'s dtype for `T`:
/// little-endian `<f4`, `<i4`, `|u1`), whole or not at all.
pub fn write_npy<T: npyz::AutoSerialize>(path: &Path, rows: usize, cols: usize, data: &[T]) -> Result<(), WriteError> {
    if rows.checked_mul(cols) != Some(data.len()) {
        let shape = format!("shape ({rows}, {cols})");
        return Err(WriteError::Shape { path: path.to_path_buf(), given: data.len(), shape });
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
