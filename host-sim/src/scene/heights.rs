//! Height fields for bump maps: where the heights come from (waves, scratches, value noise,
//! a PNG height map), sampled at texel centres, and the bump map they make: slopes by wrapped
//! central differences in [`bump`](crate::scene::bump)'s convention `(b1, b2) = (dH/dv,
//! -dH/du)`, then its roughness pyramid.

use super::SceneError;
use crate::scene::bump::{check_resolution, BumpMap, MAX_RESOLUTION};
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};

/// Where a bump map's heights come from. Lengths are world lengths; the map repeats with
/// period `L = resolution * texel_size` in u and v.
#[derive(Clone, Debug, PartialEq)]
pub enum BumpSource {
    /// `H = amplitude sum_k sin(k_k . (u, v) + phase_k)` over `directions` waves at angles
    /// `pi (k + offset)/directions`, each wave vector rounded to the nearest that repeats
    /// with the map (so the wavelength is approximate); offset and phases from `seed`.
    Waves {
        /// Amplitude of each wave.
        amplitude: f64,
        /// Wavelength.
        wavelength: f64,
        /// Number of waves (at least 1).
        directions: u32,
        /// Random seed.
        seed: u64,
    },
    /// `count` straight grooves of random position, direction and length (L/4 to L/2):
    /// `H = -depth (1 - (d/width)^2)^2` within `width` of the segment, the deepest groove
    /// wins where they cross.
    Scratches {
        /// Number of grooves.
        count: u32,
        /// Groove depth (nonnegative).
        depth: f64,
        /// Groove half-width (at most L/4).
        width: f64,
        /// Random seed.
        seed: u64,
    },
    /// Periodic value noise: values uniform in [-amplitude, amplitude] on a lattice of
    /// about `feature_size` spacing (L/feature_size cells rounded, 1 to resolution),
    /// interpolated with the quintic fade `6t^5 - 15t^4 + 10t^3`.
    Noise {
        /// Largest height.
        amplitude: f64,
        /// Lattice spacing.
        feature_size: f64,
        /// Random seed.
        seed: u64,
    },
    /// A square, power-of-two PNG (grey, or the luma of RGB) whose size sets the resolution:
    /// `H = luma * height_scale` with luma in [0, 1]; image x runs along u, the bottom row is
    /// v = 0.
    HeightMap {
        /// PNG file.
        path: PathBuf,
        /// World height of luma 1.
        height_scale: f64,
    },
}

/// Builds a bump map from `source` on a `resolution x resolution` grid (a power of two up to
/// [`MAX_RESOLUTION`]; ignored for a height map, whose size sets it): heights at texel
/// centres, slopes by wrapped central differences, then the pyramid.
pub fn build(source: &BumpSource, resolution: u32, texel_size: f64) -> Result<BumpMap, SceneError> {
    if !(texel_size > 0.0 && texel_size.is_finite()) {
        return Err(SceneError::invalid("bump map", format!("texel size {texel_size} is not positive")));
    }
    let (n, heights) = heights(source, resolution, texel_size)?;
    let n_us = n as usize;
    let h = |i: usize, j: usize| heights[(j % n_us) * n_us + i % n_us];
    let slopes: Vec<[f64; 2]> = (0..n_us * n_us)
        .map(|k| {
            let (i, j) = (k % n_us + n_us, k / n_us + n_us);
            let du = (h(i + 1, j) - h(i - 1, j)) / (2.0 * texel_size);
            let dv = (h(i, j + 1) - h(i, j - 1)) / (2.0 * texel_size);
            [dv, -du]
        })
        .collect();
    BumpMap::from_slopes(n, texel_size, &slopes)
}

/// The waves of [`BumpSource::Waves`]: (wave vector, phase).
fn wave_set(wavelength: f64, directions: u32, seed: u64, period: f64) -> Vec<(DVec2, f64)> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let offset: f64 = rng.random();
    (0..directions)
        .map(|k| {
            let angle = PI * (f64::from(k) + offset) / f64::from(directions);
            let dir = DVec2::new(angle.cos(), angle.sin());
            let mut cycles = (dir * (period / wavelength)).round();
            if cycles == DVec2::ZERO {
                cycles = if dir.x.abs() >= dir.y.abs() {
                    DVec2::new(dir.x.signum(), 0.0)
                } else {
                    DVec2::new(0.0, dir.y.signum())
                };
            }
            (cycles * (TAU / period), TAU * rng.random::<f64>())
        })
        .collect()
}

/// The grid size and the heights at the texel centres ((i + 1/2) ts, (j + 1/2) ts).
fn heights(source: &BumpSource, resolution: u32, ts: f64) -> Result<(u32, Vec<f64>), SceneError> {
    let n = resolution as usize;
    let period = n as f64 * ts;
    let centre = |k: usize| DVec2::new((k % n) as f64 + 0.5, (k / n) as f64 + 0.5) * ts;
    let finite = |name: &str, x: f64| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(SceneError::invalid("bump map", format!("{name} {x} is not finite")))
        }
    };
    match source {
        BumpSource::Waves { amplitude, wavelength, directions, seed } => {
            check_resolution(resolution)?;
            finite("wave amplitude", *amplitude)?;
            if !(*wavelength > 0.0 && wavelength.is_finite()) || *directions == 0 {
                return Err(SceneError::invalid(
                    "bump map",
                    format!(
                        "waves need a positive wavelength ({wavelength}) and at least one direction ({directions})"
                    ),
                ));
            }
            let waves = wave_set(*wavelength, *directions, *seed, period);
            let height = |p: DVec2| waves.iter().map(|(kv, ph)| (kv.dot(p) + ph).sin()).sum::<f64>();
            Ok((resolution, (0..n * n).map(|k| amplitude * height(centre(k))).collect()))
        }
        BumpSource::Scratches { count, depth, width, seed } => {
            check_resolution(resolution)?;
            finite("scratch depth", *depth)?;
            if *depth < 0.0 || !(*width > 0.0 && *width <= period / 4.0) {
                return Err(SceneError::invalid(
                    "bump map",
                    format!("scratches need depth >= 0 ({depth}) and 0 < width <= {} ({width})", period / 4.0),
                ));
            }
            let mut rng = Pcg64::seed_from_u64(*seed);
            let mut heights = vec![0.0f64; n * n];
            for _ in 0..*count {
                let c = DVec2::new(rng.random(), rng.random()) * period;
                let angle = PI * rng.random::<f64>();
                let dir = DVec2::new(angle.cos(), angle.sin());
                let half = period * (0.125 + 0.125 * rng.random::<f64>());
                // Texels within reach, by unwrapped index (so offsets need no wrapping).
                let reach = ((half + width) / ts).ceil() as i64 + 1;
                let (ci, cj) = ((c.x / ts).floor() as i64, (c.y / ts).floor() as i64);
                for j in cj - reach..=cj + reach {
                    for i in ci - reach..=ci + reach {
                        let p = DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * ts - c;
                        let d = (p - dir * p.dot(dir).clamp(-half, half)).length();
                        if d < *width {
                            let x = 1.0 - (d / width).powi(2);
                            let wrap = |k: i64| k.rem_euclid(n as i64) as usize;
                            let h = &mut heights[wrap(j) * n + wrap(i)];
                            *h = (*h).min(-depth * x * x);
                        }
                    }
                }
            }
            Ok((resolution, heights))
        }
        BumpSource::Noise { amplitude, feature_size, seed } => {
            check_resolution(resolution)?;
            finite("noise amplitude", *amplitude)?;
            if !(*feature_size > 0.0 && feature_size.is_finite()) {
                return Err(SceneError::invalid(
                    "bump map",
                    format!("noise feature size {feature_size} is not positive"),
                ));
            }
            let cells = ((period / feature_size).round() as usize).clamp(1, n);
            let mut rng = Pcg64::seed_from_u64(*seed);
            let lattice: Vec<f64> = (0..cells * cells).map(|_| rng.random_range(-1.0..=1.0)).collect();
            let value = |i: usize, j: usize| lattice[(j % cells) * cells + i % cells];
            let fade = |t: f64| t * t * t * (t * (6.0 * t - 15.0) + 10.0);
            Ok((
                resolution,
                (0..n * n)
                    .map(|k| {
                        let p = centre(k) * (cells as f64 / period);
                        let (i, j) = (p.x.floor() as usize, p.y.floor() as usize);
                        let (fx, fy) = (fade(p.x - p.x.floor()), fade(p.y - p.y.floor()));
                        let row = |j| value(i, j) + (value(i + 1, j) - value(i, j)) * fx;
                        amplitude * (row(j) + (row(j + 1) - row(j)) * fy)
                    })
                    .collect(),
            ))
        }
        BumpSource::HeightMap { path, height_scale } => load_heights(path, *height_scale),
    }
}

/// Heights of a PNG height map, bottom row first; errors name the file.
fn load_heights(path: &Path, scale: f64) -> Result<(u32, Vec<f64>), SceneError> {
    let name = path.display();
    if !scale.is_finite() {
        return Err(SceneError::invalid(name, format!("height scale {scale} is not finite")));
    }
    let image = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(SceneError::read(path))?
        .decode()
        .map_err(|source| SceneError::Image { path: path.to_path_buf(), source })?;
    let (w, h) = (image.width(), image.height());
    if w != h || !w.is_power_of_two() || w > MAX_RESOLUTION {
        return Err(SceneError::invalid(
            name,
            format!("height map is {w}x{h}, not square with a power-of-two side up to {MAX_RESOLUTION}"),
        ));
    }
    let luma = image.to_luma32f();
    let heights = (0..w * w).map(|k| f64::from(luma.get_pixel(k % w, w - 1 - k / w).0[0]) * scale).collect();
    Ok((w, heights))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::bump::roughness;

    #[test]
    fn wave_slopes_are_the_height_derivative() {
        let (n, ts, wavelength, amplitude) = (64, 0.05, 32.0 * 0.05, 0.01);
        let source = BumpSource::Waves { amplitude, wavelength, directions: 3, seed: 11 };
        let map = build(&source, n, ts).unwrap();
        let waves = wave_set(wavelength, 3, 11, f64::from(n) * ts);
        let slope_scale: f64 = waves.iter().map(|(k, _)| amplitude * k.length()).sum();
        for j in 0..n as usize {
            for i in 0..n as usize {
                let p = DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * ts;
                let grad: DVec2 = waves.iter().map(|(k, ph)| amplitude * *k * (k.dot(p) + ph).cos()).sum();
                let b = map.texel(0, i, j).m1;
                assert!((b[0] - grad.y).abs() < 1e-2 * slope_scale, "b1 = dH/dv");
                assert!((b[1] + grad.x).abs() < 1e-2 * slope_scale, "b2 = -dH/du");
            }
        }
    }

    #[test]
    fn procedural_sources_and_their_errors() {
        let sources = [
            BumpSource::Scratches { count: 20, depth: 0.01, width: 0.05, seed: 1 },
            BumpSource::Noise { amplitude: 0.02, feature_size: 0.2, seed: 2 },
        ];
        for s in &sources {
            let map = build(s, 64, 0.02).unwrap();
            assert_eq!((map.resolution(), map.texel_size()), (64, 0.02));
            let top = map.texel(map.resolution().trailing_zeros() as usize, 0, 0);
            let (_, d) = roughness(&top);
            assert!(d.iter().all(|x| x.is_finite()) && d[0] + d[2] > 0.0, "{s:?}: {d:?}");
        }
        let bad = [
            build(&sources[0], 48, 0.02),
            build(&sources[0], 64, 0.0),
            build(&sources[0], 8, 0.02), // width above L/4
            build(&BumpSource::Waves { amplitude: 1.0, wavelength: 1.0, directions: 0, seed: 0 }, 8, 0.1),
        ];
        assert!(bad.iter().all(Result::is_err));
    }

    #[test]
    fn height_maps_load_and_bad_files_name_themselves() {
        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path();
        let load = |path: &Path| build(&BumpSource::HeightMap { path: path.to_path_buf(), height_scale: 1.0 }, 0, 0.5);
        // Brighter towards the top: H rises with v, so b1 = dH/dv > 0 away from the wrap.
        let good = dir.join("ramp.png");
        image::GrayImage::from_fn(4, 4, |_, y| image::Luma([(3 - y) as u8 * 80])).save(&good).unwrap();
        let map = load(&good).unwrap();
        assert_eq!(map.resolution(), 4);
        for j in 1..3 {
            let b = map.texel(0, 2, j).m1;
            assert!((b[0] - 160.0 / 255.0).abs() < 1e-6 && b[1] == 0.0, "{b:?}");
        }
        let bytes = std::fs::read(&good).unwrap();
        let truncated = dir.join("truncated.png");
        std::fs::write(&truncated, &bytes[..bytes.len() / 2]).unwrap();
        let text = dir.join("text.png");
        std::fs::write(&text, "not an image").unwrap();
        let wide = dir.join("wide.png");
        image::GrayImage::new(4, 2).save(&wide).unwrap();
        let missing = dir.join("missing.png");
        for path in [&truncated, &text, &wide, &missing] {
            let err = load(path).unwrap_err();
            let named = match &err {
                SceneError::Read { path: p, .. } => p == path && path == &missing,
                SceneError::Image { path: p, .. } => p == path && path != &wide,
                SceneError::Invalid { part, problem } => {
                    path == &wide && *part == wide.display().to_string() && problem.contains("4x2")
                }
                _ => false,
            };
            assert!(named, "{}: {err:?}", path.display());
        }
    }
}
