//! Cube environment maps: storage, mip chains, seamless bilinear and trilinear sampling,
//! image loading, and baking a procedural [`Pattern`]. Face coordinates are
//! [`cubeface`](crate::scene::cubeface)'s.
//!
//! Texel mapping, every level: a face of `s x s` texels spans u, v in [-1, 1]; texel column
//! `x = floor((u + 1)/2 s)`, row `y = floor((v + 1)/2 s)`; texel (i, j) has its centre at
//! `u = 2(i + 0.5)/s - 1`, `v = 2(j + 0.5)/s - 1`; row 0 is at v = -1, column 0 at u = -1.
//! Texel (x, y) is pixel (x, y) of a face image (row 0 at the top), the OpenGL upload order.
//!
//! Over 500 lines because of its tests (about 220 lines): sampling across face edges and
//! corners, mips and every loading error are checked here, beside the code they pin down.

use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

use footprint_core::Face;
use glam::DVec3;
use image::ColorType;
use rayon::prelude::*;

use super::SceneError;
use crate::imaging::srgb_decode;
use crate::scene::cubeface::{face_dir, face_uv};
use crate::scene::pattern::Pattern;

/// The largest accepted face size.
pub const MAX_FACE_SIZE: u32 = 8192;

/// Centre of texel `i` of `s` along one face axis, in face units.
fn texel_centre(i: i64, s: u32) -> f64 {
    2.0 * (i as f64 + 0.5) / f64::from(s) - 1.0
}

/// The name of face `f` (by code order) in messages.
fn face_name(f: usize) -> &'static str {
    Face::ALL.get(f).map_or("?", |face| face.name())
}

fn check_size(size: u32) -> Result<(), String> {
    if size == 0 || size > MAX_FACE_SIZE || !size.is_power_of_two() {
        Err(format!("face size {size} is not a power of two in 1..={MAX_FACE_SIZE}"))
    } else {
        Ok(())
    }
}

/// The bilinear blend at texel-space point (`fx`, `fy`) (texel centres at whole numbers) of
/// the four texels around it, as `texel` gives them (it wraps or clamps as its image does).
fn bilinear_weighted(fx: f64, fy: f64, texel: impl Fn(i64, i64) -> [f32; 3]) -> [f32; 3] {
    let (x0, y0) = (fx.floor(), fy.floor());
    let (tx, ty) = (fx - x0, fy - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let mut acc = [0.0f64; 3];
    for (dy, wy) in [(0, 1.0 - ty), (1, ty)] {
        for (dx, wx) in [(0, 1.0 - tx), (1, tx)] {
            let c = texel(x0 + dx, y0 + dy);
            (0..3).for_each(|k| acc[k] += wx * wy * f64::from(c[k]));
        }
    }
    acc.map(|c| c as f32)
}

/// A cube environment map: six square faces of `face_size` (a power of two) texels of linear
/// RGB, each with a full mip chain (level 0 of `face_size` down to 1x1, each level the 2x2
/// box average of the previous one).
#[derive(Clone, Debug)]
pub struct CubeMap {
    face_size: u32,
    /// `mips[level][face]`: `(face_size >> level)^2` texels, row-major.
    mips: Vec<[Vec<[f32; 3]>; 6]>,
}

fn downsample(src: &[[f32; 3]], s: usize) -> Vec<[f32; 3]> {
    let h = s / 2;
    (0..h * h)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (2 * (i % h), 2 * (i / h));
            let (a, b, c, d) = (src[y * s + x], src[y * s + x + 1], src[(y + 1) * s + x], src[(y + 1) * s + x + 1]);
            [0, 1, 2].map(|k| 0.25 * (a[k] + b[k] + c[k] + d[k]))
        })
        .collect()
}

/// Reads an image as linear RGB: 8/16-bit images are decoded from sRGB, float images
/// (HDR, EXR) taken as linear; alpha is dropped.
fn read_linear(path: &Path) -> Result<(u32, u32, Vec<[f32; 3]>), SceneError> {
    let img = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(SceneError::read(path))?
        .decode()
        .map_err(|source| SceneError::Image { path: path.to_path_buf(), source })?;
    let float = matches!(img.color(), ColorType::Rgb32F | ColorType::Rgba32F);
    let rgb = img.to_rgb32f();
    let (w, h) = rgb.dimensions();
    if w == 0 || h == 0 {
        return Err(SceneError::invalid(path.display(), "empty image"));
    }
    let px = rgb.pixels().map(|p| if float { p.0 } else { p.0.map(srgb_decode) }).collect();
    Ok((w, h, px))
}

impl CubeMap {
    fn build(face_size: u32, level0: [Vec<[f32; 3]>; 6]) -> CubeMap {
        let mut mips = Vec::new();
        let mut cur = level0;
        let mut s = face_size as usize;
        while s > 1 {
            let next = std::array::from_fn(|f| downsample(&cur[f], s));
            mips.push(std::mem::replace(&mut cur, next));
            s /= 2;
        }
        mips.push(cur);
        CubeMap { face_size, mips }
    }

    /// A cube map from six level-0 faces (face order +x, -x, +y, -y, +z, -z), each
    /// `size * size` texels row-major; `size` a power of two in 1..=8192.
    pub fn from_faces(size: u32, faces: [Vec<[f32; 3]>; 6]) -> Result<CubeMap, SceneError> {
        check_size(size).map_err(|e| SceneError::invalid("cube map", e))?;
        let n = size as usize * size as usize;
        if let Some(f) = (0..6).find(|&f| faces[f].len() != n) {
            let problem = format!("face {} has {} texels, expected {size}x{size}", face_name(f), faces[f].len());
            return Err(SceneError::invalid("cube map", problem));
        }
        Ok(CubeMap::build(size, faces))
    }

    /// A procedural cube map of `kind`; each texel is the mean of 4x4 sub-samples of the
    /// pattern over the texel. `face_size` is clamped to 1..=8192 and rounded up to a power
    /// of two.
    pub fn procedural(kind: Pattern, face_size: u32) -> CubeMap {
        let size = face_size.clamp(1, MAX_FACE_SIZE).next_power_of_two();
        let s = size as usize;
        let sub = |i: usize, k: usize| 2.0 * (i as f64 + (k as f64 + 0.5) / 4.0) / s as f64 - 1.0;
        let faces = std::array::from_fn(|f| {
            (0..s * s)
                .into_par_iter()
                .map(|i| {
                    let mut acc = [0.0f32; 3];
                    for a in 0..4 {
                        for b in 0..4 {
                            let d = face_dir(f as u8, [sub(i % s, a), sub(i / s, b)]).normalize();
                            let c = kind.colour(d);
                            (0..3).for_each(|k| acc[k] += c[k]);
                        }
                    }
                    acc.map(|c| c / 16.0)
                })
                .collect()
        });
        CubeMap::build(size, faces)
    }

    /// Loads six square face images of equal power-of-two size (order +x, -x, +y, -y, +z,
    /// -z; PNGs are decoded from sRGB to linear, HDR/EXR taken as linear).
    pub fn load_faces(paths: [&Path; 6]) -> Result<CubeMap, SceneError> {
        let read = |f: usize| -> Result<(u32, Vec<[f32; 3]>), SceneError> {
            let path = paths[f];
            let (w, h, px) = read_linear(path)?;
            if w != h {
                return Err(SceneError::invalid(
                    path.display(),
                    format!("face {} is {w}x{h}, not square", face_name(f)),
                ));
            }
            check_size(w).map_err(|e| SceneError::invalid(path.display(), e))?;
            Ok((w, px))
        };
        let (size, first) = read(0)?;
        let mut faces: [Vec<[f32; 3]>; 6] = Default::default();
        faces[0] = first;
        for (f, face) in faces.iter_mut().enumerate().skip(1) {
            let (w, px) = read(f)?;
            if w != size {
                let problem =
                    format!("face {} is {w}x{w}, but face +x ({}) is {size}x{size}", face_name(f), paths[0].display());
                return Err(SceneError::invalid(paths[f].display(), problem));
            }
            *face = px;
        }
        Ok(CubeMap::build(size, faces))
    }

    /// Loads an equirectangular (longitude/latitude) image (PNG decoded from sRGB, .hdr or
    /// .exr taken as linear) and resamples it to a cube of `face_size` (a power of two in
    /// 1..=8192) by a bilinear lookup at each texel centre's direction: column
    /// `(lon + pi)/(2 pi) width` with `lon = atan2(x, -z)` (wrapping; -z at the centre),
    /// row `(pi/2 - lat)/pi height` with `lat = asin(y)` (clamped; +y at the top).
    pub fn load_equirect(path: &Path, face_size: u32) -> Result<CubeMap, SceneError> {
        check_size(face_size).map_err(|e| SceneError::invalid(path.display(), e))?;
        let (w, h, px) = read_linear(path)?;
        let (wi, hi) = (i64::from(w), i64::from(h));
        let at = |x: i64, y: i64| px[(y.clamp(0, hi - 1) * wi + x.rem_euclid(wi)) as usize];
        let lookup = |d: DVec3| {
            let d = d.normalize();
            let fx = (d.x.atan2(-d.z) + PI) / (2.0 * PI) * f64::from(w) - 0.5;
            let fy = (FRAC_PI_2 - d.y.clamp(-1.0, 1.0).asin()) / PI * f64::from(h) - 0.5;
            bilinear_weighted(fx, fy, at)
        };
        let s = face_size as usize;
        let faces = std::array::from_fn(|f| {
            (0..s * s)
                .into_par_iter()
                .map(|i| {
                    let uv = [texel_centre((i % s) as i64, face_size), texel_centre((i / s) as i64, face_size)];
                    lookup(face_dir(f as u8, uv))
                })
                .collect()
        });
        Ok(CubeMap::build(face_size, faces))
    }

    /// Level-0 face size in texels.
    pub fn face_size(&self) -> u32 {
        self.face_size
    }

    /// Number of mip levels, `log2(face_size) + 1`.
    pub fn levels(&self) -> usize {
        self.mips.len()
    }

    /// Texel (x, y) of `face` at `level`; black outside the face, the level range or the
    /// face codes.
    pub fn texel(&self, face: u8, level: usize, x: u32, y: u32) -> [f32; 3] {
        let s = self.face_size >> level.min(31);
        if x >= s || y >= s {
            return [0.0; 3];
        }
        self.mips
            .get(level)
            .and_then(|faces| faces.get(usize::from(face)))
            .and_then(|t| t.get(y as usize * s as usize + x as usize))
            .copied()
            .unwrap_or([0.0; 3])
    }

    /// Texel (x, y) of `face` at `level`, where (x, y) may lie one texel outside the face:
    /// then the texel of the face its centre's direction selects, nearest to that direction.
    fn texel_seamless(&self, face: u8, level: usize, x: i64, y: i64) -> [f32; 3] {
        let s = self.face_size >> level;
        let inside = 0..i64::from(s);
        if inside.contains(&x) && inside.contains(&y) {
            return self.texel(face, level, x as u32, y as u32);
        }
        let (f, [u, v]) = face_uv(face_dir(face, [texel_centre(x, s), texel_centre(y, s)]));
        let nearest = |c: f64| ((c + 1.0) * 0.5 * f64::from(s)).floor().clamp(0.0, f64::from(s - 1)) as u32;
        self.texel(f, level, nearest(u), nearest(v))
    }

    /// Bilinear sample of `face` at face coordinates `uv` on mip `level` (clamped to the
    /// chain), seamless across face edges and corners: a texel of the 2x2 footprint beyond
    /// the face is taken from the face its direction selects; `uv` beyond [-1, 1] is first
    /// re-projected to the face its direction selects. Black for a face code above 5.
    pub fn bilinear(&self, face: u8, uv: [f64; 2], level: usize) -> [f32; 3] {
        if face > 5 {
            return [0.0; 3];
        }
        let (face, uv) =
            if uv[0].abs() <= 1.0 && uv[1].abs() <= 1.0 { (face, uv) } else { face_uv(face_dir(face, uv)) };
        let level = level.min(self.levels() - 1);
        let s = f64::from(self.face_size >> level);
        let fx = (uv[0] + 1.0) * 0.5 * s - 0.5;
        let fy = (uv[1] + 1.0) * 0.5 * s - 0.5;
        bilinear_weighted(fx, fy, |x, y| self.texel_seamless(face, level, x, y))
    }

    /// The level below `lod` clamped to [0, levels - 1] (NaN as 0) and the blend towards the
    /// next one.
    fn levels_at(&self, lod: f64) -> (usize, f32) {
        let top = (self.levels() - 1) as f64;
        let lod = if lod > 0.0 { lod.min(top) } else { 0.0 };
        let l0 = lod.floor();
        (l0 as usize, (lod - l0) as f32)
    }

    /// Trilinear sample: `lod` clamped to [0, levels - 1] (NaN as 0), the linear blend of the
    /// bilinear samples of the two levels around it.
    pub fn trilinear(&self, face: u8, uv: [f64; 2], lod: f64) -> [f32; 3] {
        let (l0, t) = self.levels_at(lod);
        let a = self.bilinear(face, uv, l0);
        if t == 0.0 {
            return a;
        }
        let b = self.bilinear(face, uv, l0 + 1);
        [0, 1, 2].map(|k| a[k] + t * (b[k] - a[k]))
    }

    /// The texels one [`CubeMap::trilinear`] sample at `lod` reads: 4 on one level (lod
    /// clamped to 0 or the top, or whole), else 8.
    pub fn trilinear_fetches(&self, lod: f64) -> u32 {
        if self.levels_at(lod).1 == 0.0 {
            4
        } else {
            8
        }
    }

    /// [`CubeMap::bilinear`] in direction `dir` (any length).
    pub fn bilinear_dir(&self, dir: DVec3, level: usize) -> [f32; 3] {
        let (face, uv) = face_uv(dir);
        self.bilinear(face, uv, level)
    }

    /// [`CubeMap::trilinear`] in direction `dir` (any length).
    pub fn trilinear_dir(&self, dir: DVec3, lod: f64) -> [f32; 3] {
        let (face, uv) = face_uv(dir);
        self.trilinear(face, uv, lod)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::imaging::write_png_rgb8;
    use crate::scene::testing::spiral;
    use std::fs;
    use std::path::PathBuf;

    fn close(a: [f32; 3], b: [f32; 3], tol: f32) -> bool {
        (0..3).all(|k| (a[k] - b[k]).abs() <= tol)
    }

    fn dist(a: [f32; 3], b: [f32; 3]) -> f32 {
        (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f32::max)
    }

    #[test]
    fn mip_chain_averages() {
        let m = CubeMap::procedural(Pattern::Glyphs { rows: 5 }, 16);
        assert_eq!(m.levels(), 5);
        for f in 0..6u8 {
            for (x, y) in [(0, 0), (3, 5), (7, 7)] {
                let kids = [(0, 0), (1, 0), (0, 1), (1, 1)].map(|(dx, dy)| m.texel(f, 0, 2 * x + dx, 2 * y + dy));
                let mean = [0, 1, 2].map(|k| kids.iter().map(|c| c[k]).sum::<f32>() / 4.0);
                assert!(close(m.texel(f, 1, x, y), mean, 1e-6));
            }
            let mut sum = [0.0f64; 3];
            for y in 0..16 {
                for x in 0..16 {
                    let c = m.texel(f, 0, x, y);
                    (0..3).for_each(|k| sum[k] += f64::from(c[k]));
                }
            }
            let mean = sum.map(|s| (s / 256.0) as f32);
            assert!(close(m.texel(f, 4, 0, 0), mean, 1e-5));
        }
    }

    #[test]
    fn constant_map_samples_constant_everywhere() {
        let c = [0.25f32, 0.5, 2.0];
        let m = CubeMap::from_faces(8, std::array::from_fn(|_| vec![c; 64])).expect("valid faces");
        let coords = [-1.0005, -1.0, -0.999, -0.3, 0.0, 0.6, 0.9999, 1.0, 1.0005];
        for f in 0..6u8 {
            for &u in &coords {
                for &v in &coords {
                    for level in 0..5 {
                        assert!(close(m.bilinear(f, [u, v], level), c, 1e-6), "{f} {u} {v} {level}");
                    }
                    assert!(close(m.trilinear(f, [u, v], 1.7), c, 1e-6));
                }
            }
        }
        for d in spiral(300).chain([DVec3::ONE, DVec3::new(-1.0, 1.0, -1.0), DVec3::new(1.0, 1.0, 0.0)]) {
            assert!(close(m.bilinear_dir(d, 0), c, 1e-6) && close(m.trilinear_dir(d, 0.5), c, 1e-6));
        }
        assert!(close(m.trilinear(0, [0.0, 0.0], f64::NAN), c, 1e-6));
        assert!(close(m.trilinear(0, [0.0, 0.0], 99.0), c, 1e-6));
        assert_eq!(m.bilinear(6, [0.0, 0.0], 0), [0.0; 3]);
    }

    /// Over every face edge: the worst |sample just inside - sample just beyond| where the
    /// bilinear footprint stays off the corner texels, the same within half a texel of a
    /// corner, and the worst difference between samples one texel apart.
    fn edge_jumps(m: &CubeMap, level: usize) -> (f32, f32, f32) {
        let s = f64::from(m.face_size() >> level);
        let eps = 1e-9;
        let (mut edge, mut corner, mut texel) = (0.0f32, 0.0f32, 0.0f32);
        for f in 0..6u8 {
            for side in 0..4 {
                for i in 0..=400 {
                    let t = -0.9999 + 1.9998 * f64::from(i) / 400.0;
                    let at = |d: f64| match side {
                        0 => [1.0 + d, t],
                        1 => [-1.0 - d, t],
                        2 => [t, 1.0 + d],
                        _ => [t, -1.0 - d],
                    };
                    let inside = m.bilinear(f, at(-eps), level);
                    let seam = dist(inside, m.bilinear(f, at(eps), level));
                    if t.abs() < 1.0 - 1.0 / s {
                        edge = edge.max(seam);
                    } else {
                        corner = corner.max(seam);
                    }
                    texel = texel.max(dist(inside, m.bilinear(f, at(-2.0 / s), level)));
                }
            }
        }
        (edge, corner, texel)
    }

    #[test]
    fn bilinear_is_continuous_across_edges() {
        // The texel grids of adjacent faces meet along each edge, so a texel beyond an edge
        // is its neighbour's texel and the seam vanishes; only the missing fourth texel at a
        // corner is an approximation (the corner texel of one of the two other faces).
        let size = 16u32;
        let smooth = std::array::from_fn(|f| {
            (0..size * size)
                .map(|i| {
                    let uv = [texel_centre(i64::from(i % size), size), texel_centre(i64::from(i / size), size)];
                    let d = face_dir(f as u8, uv).normalize();
                    [d.x, d.y, d.z].map(|c| (0.5 + 0.5 * c) as f32)
                })
                .collect()
        });
        let maps = [
            (CubeMap::from_faces(size, smooth).expect("valid faces"), 0.25),
            (CubeMap::procedural(Pattern::Checker { cells: 12 }, 32), 0.5),
            (CubeMap::procedural(Pattern::Glyphs { rows: 6 }, 32), 0.5),
        ];
        for (m, corner_bound) in maps {
            for level in 0..m.levels() - 1 {
                let (edge, corner, texel) = edge_jumps(&m, level);
                assert!(edge < 1e-5, "level {level}: seam {edge} (texel step {texel})");
                assert!(corner <= corner_bound * texel, "level {level}: corner {corner}, texel step {texel}");
            }
        }
    }

    #[test]
    fn procedural_patterns_are_sane() {
        for kind in [
            Pattern::Checker { cells: 16 },
            Pattern::Stripes { count: 24 },
            Pattern::Grid { lines: 24, width: 2.0 },
            Pattern::Glyphs { rows: 12 },
        ] {
            let m = CubeMap::procedural(kind, 32);
            let top = m.texel(0, m.levels() - 1, 0, 0);
            let (lo, hi) = (0..32 * 32).fold((f32::MAX, f32::MIN), |(lo, hi), i| {
                let c = m.texel(2, 0, i % 32, i / 32)[1];
                (lo.min(c), hi.max(c))
            });
            assert!(hi - lo > 0.3, "{kind:?}: contrast {lo}..{hi}");
            assert!(top.iter().all(|c| c.is_finite() && (0.0..=1.0).contains(c)), "{kind:?}");
        }
        assert_eq!(CubeMap::procedural(Pattern::Checker { cells: 0 }, 0).face_size(), 1);
        assert_eq!(CubeMap::procedural(Pattern::Checker { cells: 1 }, 100).face_size(), 128);
    }

    #[test]
    fn loading_and_load_errors() {
        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path();
        let write = |name: &str, w: u32, h: u32, v: u8| {
            let p = dir.join(name);
            write_png_rgb8(&p, w, h, &vec![v; (3 * w * h) as usize]).expect("write test png");
            p
        };
        let faces: Vec<PathBuf> = (0..6).map(|f| write(&format!("f{f}.png"), 4, 4, 40 * f as u8)).collect();
        let paths: [&Path; 6] = std::array::from_fn(|f| faces[f].as_path());
        let m = CubeMap::load_faces(paths).expect("load faces");
        assert_eq!((m.face_size(), m.levels()), (4, 3));
        for f in 0..6u8 {
            let want = srgb_decode(f32::from(40 * f) / 255.0);
            assert!(close(m.texel(f, 0, 3, 1), [want; 3], 1e-6));
        }
        let eq = write("equirect.png", 16, 8, 128);
        let m = CubeMap::load_equirect(&eq, 8).expect("load equirect");
        let want = srgb_decode(128.0 / 255.0);
        assert!(spiral(100).all(|d| close(m.bilinear_dir(d, 0), [want; 3], 1e-6)));

        // Each error names the file, as the kind of error it is.
        let read = |e: &SceneError, p: &Path| matches!(e, SceneError::Read { path, .. } if path == p);
        let image = |e: &SceneError, p: &Path| matches!(e, SceneError::Image { path, .. } if path == p);
        let invalid = |e: &SceneError, p: &Path| matches!(e, SceneError::Invalid { part, .. } if *part == p.display().to_string());
        let missing = dir.join("missing.png");
        let truncated = dir.join("truncated.png");
        let bytes = fs::read(&faces[0]).expect("read test png");
        fs::write(&truncated, &bytes[..bytes.len() / 2]).expect("write truncated png");
        let text = dir.join("text.png");
        fs::write(&text, b"not an image").expect("write text");
        let (wide, odd, big) = (write("wide.png", 4, 2, 9), write("odd.png", 3, 3, 9), write("big.png", 8, 8, 9));
        type Kind<'a> = &'a dyn Fn(&SceneError, &Path) -> bool;
        let bad: [(usize, &Path, &str, Kind<'_>); 6] = [
            (3, &missing, "missing file", &read),
            (1, &truncated, "truncated png", &image),
            (0, &text, "not an image", &image),
            (2, &wide, "non-square", &invalid),
            (0, &odd, "non-power-of-two", &invalid),
            (5, &big, "mismatched", &invalid),
        ];
        for (face, file, what, kind) in bad {
            let mut p = paths;
            p[face] = file;
            let e = CubeMap::load_faces(p).err().unwrap_or_else(|| panic!("{what}: no error"));
            assert!(kind(&e, file), "{what}: {e:?}");
        }

        for bad in [0, 3, 16384] {
            let e = CubeMap::load_equirect(&eq, bad).err().unwrap_or_else(|| panic!("face_size {bad}: no error"));
            assert!(invalid(&e, &eq) && e.to_string().contains("face size"), "{e:?}");
        }
        assert!(CubeMap::load_equirect(&truncated, 8).is_err_and(|e| image(&e, &truncated)));
        let cube = |e: SceneError| matches!(e, SceneError::Invalid { part, .. } if part == "cube map");
        assert!(CubeMap::from_faces(4, std::array::from_fn(|_| vec![[0.0; 3]; 15])).is_err_and(cube));
        assert!(CubeMap::from_faces(0, Default::default()).is_err_and(cube));
    }
}
