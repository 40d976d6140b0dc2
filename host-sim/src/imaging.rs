//! Images, tone mapping, quality metrics (PSNR, SSIM) and whole-or-nothing file output
//! (PNG, NumPy .npy).
//!
//! An [`Image`] holds linear RGB. [`display`] turns it into sRGB-encoded values in [0, 1];
//! the metrics compare such display values.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use image::{codecs::png::PngEncoder, ExtendedColorType, ImageEncoder};

/// A linear RGB image, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, pixel (x, y) at index `y * width + x`.
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    /// A black image of `width x height`.
    pub fn new(width: u32, height: u32) -> Image {
        Image { width, height, pixels: vec![[0.0; 3]; width as usize * height as usize] }
    }

    fn index(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height).then(|| y as usize * self.width as usize + x as usize)
    }

    /// Pixel (x, y); black outside the image.
    pub fn get(&self, x: u32, y: u32) -> [f32; 3] {
        self.index(x, y).and_then(|i| self.pixels.get(i).copied()).unwrap_or([0.0; 3])
    }

    /// Sets pixel (x, y); does nothing outside the image.
    pub fn set(&mut self, x: u32, y: u32, c: [f32; 3]) {
        if let Some(p) = self.index(x, y).and_then(|i| self.pixels.get_mut(i)) {
            *p = c;
        }
    }
}

/// The sRGB transfer function (OETF) of a linear value clamped to [0, 1] (NaN gives 0).
pub fn srgb_encode(linear: f32) -> f32 {
    let x = if linear > 0.0 { f64::from(linear.min(1.0)) } else { 0.0 };
    (if x <= 0.003_130_8 { 12.92 * x } else { 1.055 * x.powf(1.0 / 2.4) - 0.055 }) as f32
}

/// The inverse of [`srgb_encode`]: an sRGB-encoded value clamped to [0, 1] to linear.
pub fn srgb_decode(encoded: f32) -> f32 {
    let x = if encoded > 0.0 { f64::from(encoded.min(1.0)) } else { 0.0 };
    (if x <= 0.040_45 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) }) as f32
}

/// How linear values map to [0, 1] before sRGB encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ToneMap {
    /// Clamp each channel to [0, 1].
    Clamp,
    /// Reinhard per channel, `x / (1 + x)` (negative values as 0): for HDR environments.
    Reinhard,
}

/// The display values of `img`: tone mapped, then sRGB-encoded, each channel in [0, 1].
pub fn display(img: &Image, tm: ToneMap) -> Vec<[f32; 3]> {
    let map = |x: f32| match tm {
        ToneMap::Clamp => srgb_encode(x),
        ToneMap::Reinhard => {
            let x = x.max(0.0);
            srgb_encode(if x.is_infinite() { 1.0 } else { x / (1.0 + x) })
        }
    };
    img.pixels.iter().map(|p| p.map(map)).collect()
}

/// PSNR in dB of two display images (peak 1.0, over all channels); infinite for identical
/// images, NaN if the lengths differ or the images are empty.
pub fn psnr(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    if a.len() != b.len() || a.is_empty() {
        return f64::NAN;
    }
    let sum: f64 =
        a.iter().zip(b).flat_map(|(p, q)| (0..3).map(move |c| (f64::from(p[c]) - f64::from(q[c])).powi(2))).sum();
    let mse = sum / (3 * a.len()) as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        -10.0 * mse.log10()
    }
}

fn luma(p: &[f32; 3]) -> f64 {
    0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
}

const SSIM_C1: f64 = 0.01 * 0.01;
const SSIM_C2: f64 = 0.03 * 0.03;

fn ssim_term(ma: f64, mb: f64, va: f64, vb: f64, cov: f64) -> f64 {
    ((2.0 * ma * mb + SSIM_C1) * (2.0 * cov + SSIM_C2)) / ((ma * ma + mb * mb + SSIM_C1) * (va + vb + SSIM_C2))
}

/// 'Valid' correlation of a `w x h` map with the separable 11-tap kernel `g x g`.
fn filter_valid(src: &[f64], w: usize, h: usize, g: &[f64; 11]) -> Vec<f64> {
    let (ow, oh) = (w - 10, h - 10);
    let mut rows = vec![0.0; ow * h];
    for y in 0..h {
        for x in 0..ow {
            rows[y * ow + x] = g.iter().enumerate().map(|(k, gk)| gk * src[y * w + x + k]).sum();
        }
    }
    let mut out = vec![0.0; ow * oh];
    for y in 0..oh {
        for x in 0..ow {
            out[y * ow + x] = g.iter().enumerate().map(|(k, gk)| gk * rows[(y + k) * ow + x]).sum();
        }
    }
    out
}

/// SSIM (Wang et al. 2004) of two `width x height` display images, on luma
/// `Y = 0.2126 R + 0.7152 G + 0.0722 B`: 11x11 Gaussian window (sigma 1.5), C1 = 0.01^2,
/// C2 = 0.03^2, the mean over all window positions inside the image. An image narrower or
/// lower than 11 pixels is one window with uniform weights. NaN if a length is not
/// `width * height` or the images are empty.
pub fn ssim(a: &[[f32; 3]], b: &[[f32; 3]], width: u32, height: u32) -> f64 {
    let (w, h) = (width as usize, height as usize);
    let n = w * h;
    if n == 0 || a.len() != n || b.len() != n {
        return f64::NAN;
    }
    let ya: Vec<f64> = a.iter().map(luma).collect();
    let yb: Vec<f64> = b.iter().map(luma).collect();
    if w < 11 || h < 11 {
        let nf = n as f64;
        let (ma, mb) = (ya.iter().sum::<f64>() / nf, yb.iter().sum::<f64>() / nf);
        let va = ya.iter().map(|y| (y - ma).powi(2)).sum::<f64>() / nf;
        let vb = yb.iter().map(|y| (y - mb).powi(2)).sum::<f64>() / nf;
        let cov = ya.iter().zip(&yb).map(|(p, q)| (p - ma) * (q - mb)).sum::<f64>() / nf;
        return ssim_term(ma, mb, va, vb, cov);
    }
    let mut g = [0.0; 11];
    for (k, gk) in g.iter_mut().enumerate() {
        let d = k as f64 - 5.0;
        *gk = (-d * d / (2.0 * 1.5 * 1.5)).exp();
    }
    let total: f64 = g.iter().sum();
    g.iter_mut().for_each(|gk| *gk /= total);
    let prod = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..n).map(f).collect() };
    let mu_a = filter_valid(&ya, w, h, &g);
    let mu_b = filter_valid(&yb, w, h, &g);
    let ea2 = filter_valid(&prod(&|i| ya[i] * ya[i]), w, h, &g);
    let eb2 = filter_valid(&prod(&|i| yb[i] * yb[i]), w, h, &g);
    let eab = filter_valid(&prod(&|i| ya[i] * yb[i]), w, h, &g);
    let sum: f64 = (0..mu_a.len())
        .map(|i| {
            let (ma, mb) = (mu_a[i], mu_b[i]);
            ssim_term(ma, mb, ea2[i] - ma * ma, eb2[i] - mb * mb, eab[i] - ma * mb)
        })
        .sum();
    sum / mu_a.len() as f64
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` whole or not at all: into a new temporary file in the same
/// directory, flushed to disk, then renamed over `path`. On any failure the temporary file
/// is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let name = path.file_name().ok_or_else(|| format!("{}: not a file path", path.display()))?.to_string_lossy();
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
    let result = (|| {
        let mut f = fs::OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        // The temporary file may not exist (creation failed); nothing else to clean up.
        let _ = fs::remove_file(&tmp);
        format!("{}: cannot write: {e}", path.display())
    })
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

/// Viridis (8-bit sRGB) at t = 0, 0.1, ..., 1.
const VIRIDIS: [[u8; 3]; 11] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x24, 0x75],
    [0x41, 0x44, 0x87],
    [0x35, 0x5F, 0x8D],
    [0x2A, 0x78, 0x8E],
    [0x21, 0x91, 0x8C],
    [0x22, 0xA8, 0x84],
    [0x44, 0xBF, 0x70],
    [0x7A, 0xD1, 0x51],
    [0xBD, 0xDF, 0x26],
    [0xFD, 0xE7, 0x25],
];

const MAGENTA: [f32; 3] = [1.0, 0.0, 1.0];

/// Builds an image whose `display(.., ToneMap::Clamp)` is `shown(i)` (display values).
fn image_of_display(width: u32, height: u32, shown: impl Fn(usize) -> [f32; 3]) -> Image {
    let mut img = Image::new(width, height);
    for (i, p) in img.pixels.iter_mut().enumerate() {
        *p = shown(i).map(srgb_decode);
    }
    img
}

/// A heat map of `values / max` clamped to [0, 1] in viridis (linear interpolation between
/// 11 control points); NaN values (or a NaN ratio, e.g. 0/0) and missing values are
/// magenta. The image is stored linear so that `write_png(.., ToneMap::Clamp)` shows the
/// colour map's sRGB colours.
pub fn heat_map(values: &[f64], width: u32, height: u32, max: f64) -> Image {
    image_of_display(width, height, |i| {
        let t = values.get(i).map_or(f64::NAN, |v| v / max);
        if t.is_nan() {
            return MAGENTA;
        }
        let s = t.clamp(0.0, 1.0) * 10.0;
        let k = (s.floor() as usize).min(9);
        let f = (s - k as f64) as f32;
        let (c0, c1) = (VIRIDIS[k].map(f32::from), VIRIDIS[k + 1].map(f32::from));
        [0, 1, 2].map(|c| (c0[c] + f * (c1[c] - c0[c])) / 255.0)
    })
}

/// The difference `gain * |a - b|` of two display images, per channel, clamped to [0, 1];
/// pixels missing from `a` or `b` are magenta. Stored linear, so that
/// `write_png(.., ToneMap::Clamp)` shows the difference values themselves.
pub fn difference(a: &[[f32; 3]], b: &[[f32; 3]], width: u32, height: u32, gain: f32) -> Image {
    image_of_display(width, height, |i| match (a.get(i), b.get(i)) {
        (Some(p), Some(q)) => [0, 1, 2].map(|c| (gain * (p[c] - q[c]).abs()).clamp(0.0, 1.0)),
        _ => MAGENTA,
    })
}

/// The .npy v1.0 header of a C-order `(rows, cols)` array of `descr`, padded with spaces
/// and a final newline to a multiple of 64 bytes.
fn npy_header(descr: &str, rows: usize, cols: usize) -> Result<Vec<u8>, String> {
    let dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + dict.len() + 1;
    let len = dict.len() + 1 + (64 - unpadded % 64) % 64;
    let len16 = u16::try_from(len).map_err(|_| "npy header too long".to_string())?;
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&len16.to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out.resize(10 + len - 1, b' ');
    out.push(b'\n');
    Ok(out)
}

fn write_npy(
    path: &Path,
    descr: &str,
    rows: usize,
    cols: usize,
    count: usize,
    data: impl Iterator<Item = u8>,
) -> Result<(), String> {
    if rows.checked_mul(cols) != Some(count) {
        return Err(format!("{}: {count} values given for shape ({rows}, {cols})", path.display()));
    }
    let mut bytes = npy_header(descr, rows, cols).map_err(|e| format!("{}: {e}", path.display()))?;
    bytes.extend(data);
    write_atomic(path, &bytes)
}

/// Writes a `(rows, cols)` little-endian f32 (`'<f4'`) .npy file in C order.
pub fn write_npy_f32(path: &Path, rows: usize, cols: usize, data: &[f32]) -> Result<(), String> {
    write_npy(path, "<f4", rows, cols, data.len(), data.iter().flat_map(|v| v.to_le_bytes()))
}

/// Writes a `(rows, cols)` u8 (`'|u1'`) .npy file in C order.
pub fn write_npy_u8(path: &Path, rows: usize, cols: usize, data: &[u8]) -> Result<(), String> {
    write_npy(path, "|u1", rows, cols, data.len(), data.iter().copied())
}

/// Writes a `(rows, cols)` little-endian i32 (`'<i4'`) .npy file in C order.
pub fn write_npy_i32(path: &Path, rows: usize, cols: usize, data: &[i32]) -> Result<(), String> {
    write_npy(path, "<i4", rows, cols, data.len(), data.iter().flat_map(|v| v.to_le_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh, empty directory for one test.
    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("footprint-{tag}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).expect("create test directory");
        d
    }

    fn listing(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .expect("read test directory")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn srgb_round_trip_and_tone_maps() {
        for i in 0..=100 {
            let x = i as f32 / 100.0;
            assert!((srgb_decode(srgb_encode(x)) - x).abs() < 1e-5);
        }
        assert_eq!(srgb_encode(-1.0), 0.0);
        assert_eq!(srgb_encode(f32::NAN), 0.0);
        assert!((srgb_encode(7.0) - 1.0).abs() < 1e-6);
        let img = Image { width: 3, height: 1, pixels: vec![[1.0; 3], [f32::INFINITY; 3], [-2.0; 3]] };
        let d = display(&img, ToneMap::Reinhard);
        assert!((d[0][0] - srgb_encode(0.5)).abs() < 1e-6);
        assert!((d[1][0] - 1.0).abs() < 1e-6);
        assert_eq!(d[2][0], 0.0);
    }

    #[test]
    fn image_access_outside_is_harmless() {
        let mut img = Image::new(2, 2);
        img.set(1, 0, [0.5; 3]);
        img.set(2, 0, [9.0; 3]);
        assert_eq!(img.get(1, 0), [0.5; 3]);
        assert_eq!(img.get(5, 5), [0.0; 3]);
        assert_eq!(img.pixels.iter().filter(|p| **p != [0.0; 3]).count(), 1);
    }

    #[test]
    fn psnr_identical_and_known() {
        let a = vec![[0.2f32, 0.4, 0.6]; 2];
        assert_eq!(psnr(&a, &a), f64::INFINITY);
        let z = vec![[0.0f32; 3]; 2];
        let mut b = z.clone();
        b[1][2] = 0.1;
        // mse = 0.01 / 6, psnr = 10 log10(600) = 27.7815...
        let expect = 10.0 * 600f64.log10();
        assert!((psnr(&z, &b) - expect).abs() < 1e-5, "{}", psnr(&z, &b));
        assert!(psnr(&z, &b[..1]).is_nan());
    }

    #[test]
    fn ssim_identical_is_one_and_noise_lowers_it() {
        let (w, h) = (32u32, 24u32);
        let mut state = 12345u32;
        let mut noise = || {
            state = state.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (state >> 8) as f32 / (1u32 << 24) as f32 - 0.5
        };
        let a: Vec<[f32; 3]> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32, (i / w) as f32);
                [0.5 + 0.3 * (x / 4.0).sin(), 0.5 + 0.3 * (y / 3.0).cos(), 0.4]
            })
            .collect();
        let b: Vec<[f32; 3]> = a.iter().map(|p| p.map(|c| (c + 0.3 * noise()).clamp(0.0, 1.0))).collect();
        assert!((ssim(&a, &a, w, h) - 1.0).abs() < 1e-12);
        let s = ssim(&a, &b, w, h);
        assert!(s < 0.8, "{s}");
        // Small images: one window.
        assert!((ssim(&a[..50], &a[..50], 10, 5) - 1.0).abs() < 1e-12);
        assert!(ssim(&a[..50], &b[..50], 10, 5) < 0.9);
        assert!(ssim(&a, &b, w + 1, h).is_nan());
    }

    #[test]
    fn npy_header_bytes() {
        let dict = b"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }";
        // 10 + 59 + 58 spaces + 1 newline = 128.
        let mut expect = b"\x93NUMPY\x01\x00\x76\x00".to_vec();
        expect.extend_from_slice(dict);
        expect.extend_from_slice(&[b' '; 58]);
        expect.push(b'\n');
        assert_eq!(npy_header("<f4", 2, 3), Ok(expect.clone()));
        let dir = temp_dir("npy");
        let p = dir.join("a.npy");
        let data = [1.0f32, 2.0, 3.0, 4.0, 5.0, -6.5];
        write_npy_f32(&p, 2, 3, &data).expect("write npy");
        let bytes = fs::read(&p).expect("read npy");
        assert_eq!(&bytes[..128], &expect[..]);
        assert_eq!(bytes.len(), 128 + 24);
        assert_eq!(&bytes[148..], &(-6.5f32).to_le_bytes());
        assert!(write_npy_i32(&dir.join("b.npy"), 2, 2, &[1, 2, 3]).is_err());
        write_npy_u8(&dir.join("c.npy"), 1, 3, &[1, 2, 3]).expect("write u8 npy");
        assert_eq!(fs::read(dir.join("c.npy")).expect("read").len() % 64, 3);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn write_atomic_is_whole_or_nothing() {
        let dir = temp_dir("atomic");
        let p = dir.join("out.bin");
        write_atomic(&p, b"first").expect("write");
        write_atomic(&p, b"second").expect("overwrite");
        assert_eq!(fs::read(&p).expect("read"), b"second");
        assert_eq!(listing(&dir), vec!["out.bin".to_string()]);
        let missing = dir.join("no-such-dir").join("out.bin");
        let e = write_atomic(&missing, b"x").expect_err("missing directory");
        assert!(e.contains("out.bin"), "{e}");
        assert!(!dir.join("no-such-dir").exists());
        assert_eq!(listing(&dir), vec!["out.bin".to_string()]);
        let _ = fs::remove_dir_all(&dir);
    }

    #[test]
    fn png_and_maps() {
        let dir = temp_dir("png");
        let heat = heat_map(&[0.0, 0.5, 1.0, 2.0, f64::NAN, -1.0], 3, 2, 1.0);
        let shown = display(&heat, ToneMap::Clamp);
        assert!((shown[0][0] * 255.0 - f32::from(VIRIDIS[0][0])).abs() < 1e-3);
        assert!((shown[1][1] * 255.0 - f32::from(VIRIDIS[5][1])).abs() < 1e-3);
        assert_eq!(shown[3], shown[2]);
        assert_eq!(shown[5], shown[0]);
        assert_eq!(shown[4], MAGENTA);
        let diff = difference(&[[0.5; 3], [0.1; 3]], &[[0.25; 3]], 2, 1, 2.0);
        let shown = display(&diff, ToneMap::Clamp);
        assert!((shown[0][0] - 0.5).abs() < 1e-5);
        assert_eq!(shown[1], MAGENTA);
        let p = dir.join("heat.png");
        write_png(&p, &heat, ToneMap::Clamp).expect("write png");
        let back = image::open(&p).expect("decode png").to_rgb8();
        assert_eq!(back.dimensions(), (3, 2));
        assert_eq!(back.get_pixel(1, 1).0, [255, 0, 255]);
        let bad = Image { width: 4, height: 4, pixels: vec![[0.0; 3]; 3] };
        assert!(write_png(&dir.join("bad.png"), &bad, ToneMap::Clamp).is_err());
        assert!(write_png_rgb8(&dir.join("bad.png"), 2, 2, &[0; 11]).is_err());
        assert!(!dir.join("bad.png").exists());
        let _ = fs::remove_dir_all(&dir);
    }
}
