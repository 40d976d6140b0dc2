//! Linear RGB images, sRGB, tone mapping, and images made of values (heat maps, differences).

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

/// Viridis (8-bit sRGB) at t = 0, 0.1, ..., 1.
pub(super) const VIRIDIS: [[u8; 3]; 11] = [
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

pub(super) const MAGENTA: [f32; 3] = [1.0, 0.0, 1.0];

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
