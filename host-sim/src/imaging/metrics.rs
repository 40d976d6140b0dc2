//! Quality metrics on display values: PSNR and SSIM.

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
