//! Images, tone mapping, quality metrics (PSNR, SSIM) and whole-or-nothing file output
//! (PNG, NumPy .npy).
//!
//! An [`Image`] holds linear RGB. [`display`] turns it into sRGB-encoded values in [0, 1];
//! the metrics compare such display values.

mod files;
mod images;
mod metrics;

pub use files::{create_dir, write_atomic, write_npy, write_png, write_png_rgb8, WriteError};
pub use images::{difference, display, heat_map, srgb_decode, srgb_encode, Image, ToneMap};
pub use metrics::{psnr, ssim};

#[cfg(test)]
mod tests {
    use super::images::{MAGENTA, VIRIDIS};
    use super::*;
    use std::fs;
    use std::path::Path;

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
    fn npy_files_follow_the_format() {
        // NumPy's format 1.0: magic, version, header length (little-endian u16), a dict
        // padded with spaces to a 64-byte boundary and ending in a newline, then the data.
        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path();
        let p = dir.join("a.npy");
        let data = [1.0f32, 2.0, 3.0, 4.0, 5.0, -6.5];
        write_npy(&p, 2, 3, &data).expect("write npy");
        let bytes = fs::read(&p).expect("read npy");
        assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00");
        let header_end = 10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]));
        assert_eq!(header_end % 64, 0);
        let header = std::str::from_utf8(&bytes[10..header_end]).expect("ascii header");
        assert!(header.ends_with('\n'), "{header:?}");
        let dict: String = header.chars().filter(|c| !c.is_whitespace()).collect();
        assert_eq!(dict.replace(",)", ")"), "{'descr':'<f4','fortran_order':False,'shape':(2,3),}");
        assert_eq!(bytes.len(), header_end + 24);
        assert_eq!(&bytes[header_end + 20..], &(-6.5f32).to_le_bytes());
        let e = write_npy(&dir.join("b.npy"), 2, 2, &[1i32, 2, 3]).expect_err("3 values for 2x2");
        assert!(matches!(e, WriteError::Shape { given: 3, .. }), "{e}");
        assert!(!dir.join("b.npy").exists());
        write_npy(&dir.join("c.npy"), 1, 3, &[1u8, 2, 3]).expect("write u8 npy");
        assert_eq!(fs::read(dir.join("c.npy")).expect("read").len() % 64, 3);
    }

    #[test]
    fn write_atomic_is_whole_or_nothing() {
        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path();
        let p = dir.join("out.bin");
        write_atomic(&p, b"first").expect("write");
        write_atomic(&p, b"second").expect("overwrite");
        assert_eq!(fs::read(&p).expect("read"), b"second");
        assert_eq!(listing(dir), vec!["out.bin".to_string()]);
        let missing = dir.join("no-such-dir").join("out.bin");
        let e = write_atomic(&missing, b"x").expect_err("missing directory");
        assert!(matches!(&e, WriteError::Io { path, .. } if path == &missing), "{e}");
        let e = write_atomic(&dir.join(".."), b"x").expect_err("not a file");
        assert!(matches!(e, WriteError::NotAFile { .. }), "{e}");
        assert!(!dir.join("no-such-dir").exists());
        assert_eq!(listing(dir), vec!["out.bin".to_string()]);
    }

    #[test]
    fn png_and_maps() {
        let tmp = tempfile::tempdir().expect("temporary directory");
        let dir = tmp.path();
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
    }
}
