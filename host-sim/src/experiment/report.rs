//! Writing a run: PNGs per method, difference images, lod maps, heat maps of the core's
//! errors, `.npy` dumps, and the Markdown report. Every file is written whole or not at all.

use crate::experiment::render::{Filter, Maps, Method};
use crate::experiment::study::SceneRun;
use crate::imaging::{self, Image, WriteError};
use crate::scene::world::World;
use std::fmt::Write as _;
use std::path::Path;

/// Writes one scene's images (and with `dump` its `.npy` maps) into `dir/<scene>/` and
/// returns the scene's Markdown section.
pub fn write_scene(world: &World, run: &SceneRun, dir: &Path, dump: bool) -> Result<String, WriteError> {
    let name = &world.scene.name;
    let sub = dir.join(name);
    imaging::create_dir(&sub)?;
    let (w, h) = run.size;
    let tm = world.tone_map;
    let png = |file: &str, img: &Image| imaging::write_png(&sub.join(file), img, tm);
    png("ground-truth-box.png", &run.ground_truth[0].image)?;
    png("ground-truth-tent.png", &run.ground_truth[1].image)?;
    let gt = &run.ground_truth[usize::from(run.best.1 == Filter::Tent)].image;
    let top = world.env.face_size().trailing_zeros() as f64;
    for r in &run.methods {
        let m = r.method.name();
        png(&format!("{m}.png"), &r.frame.image)?;
        let diff = imaging::difference(&imaging::display(&r.frame.image, tm), &imaging::display(gt, tm), w, h, 4.0);
        imaging::write_png(&sub.join(format!("{m}-diff.png")), &diff, imaging::ToneMap::Clamp)?;
        if let Some(maps) = &r.frame.maps {
            let lod: Vec<f64> = maps.lod.iter().map(|x| *x as f64).collect();
            imaging::write_png(
                &sub.join(format!("{m}-lod.png")),
                &imaging::heat_map(&lod, w, h, top.max(1.0)),
                imaging::ToneMap::Clamp,
            )?;
            if dump {
                write_maps(&sub, &m, maps, w, h)?;
            }
        }
    }
    for e in &run.core_errors {
        let lod_max = e.lod[0].max(1.0 / 256.0);
        imaging::write_png(
            &sub.join(format!("{}-lod-error.png", e.name)),
            &imaging::heat_map(&e.lod_error_map, w, h, lod_max),
            imaging::ToneMap::Clamp,
        )?;
        let angle_max = e.angle[1].max(0.1);
        imaging::write_png(
            &sub.join(format!("{}-angle-error.png", e.name)),
            &imaging::heat_map(&e.angle_error_map, w, h, angle_max),
            imaging::ToneMap::Clamp,
        )?;
    }
    Ok(section(world, run))
}

fn write_maps(dir: &Path, method: &str, m: &Maps, w: u32, h: u32) -> Result<(), WriteError> {
    let (rows, cols) = (h as usize, w as usize);
    imaging::write_npy(&dir.join(format!("{method}-lod.npy")), rows, cols, &m.lod)?;
    imaging::write_npy(&dir.join(format!("{method}-lambda1.npy")), rows, cols, &m.lambda1)?;
    imaging::write_npy(&dir.join(format!("{method}-lambda2.npy")), rows, cols, &m.lambda2)?;
    imaging::write_npy(&dir.join(format!("{method}-face.npy")), rows, cols, &m.face)?;
    imaging::write_npy(&dir.join(format!("{method}-angle.npy")), rows, cols, &m.angle)?;
    imaging::write_npy(&dir.join(format!("{method}-probes.npy")), rows, cols, &m.probes)
}

fn section(world: &World, run: &SceneRun) -> String {
    let name = &world.scene.name;
    let mut s = String::new();
    let (w, h) = run.size;
    let _ = writeln!(s, "## {name}\n\n{}\n", world.scene.description);
    let _ = writeln!(
        s,
        "{w} x {h} pixels, face size {}, max anisotropy {}, effect set: **{}**; {} interior pixels measured.\n",
        world.env.face_size(),
        world.max_aniso,
        world.effects,
        run.interior.iter().filter(|i| **i).count()
    );
    let (p, f) = run.best;
    let _ = writeln!(
        s,
        "Schilling's method ran with pixel_radius {} and K3 weight {} (the best of the study below, against the {} filter).\n",
        p.pixel_radius,
        p.k3_scale,
        f.name()
    );
    let shown: Vec<String> =
        std::iter::once("ground-truth-tent".to_string()).chain(run.methods.iter().map(|r| r.method.name())).collect();
    let _ = writeln!(s, "| {} |", shown.join(" | "));
    let _ = writeln!(s, "|{}|", shown.iter().map(|_| "---").collect::<Vec<_>>().join("|"));
    let _ =
        writeln!(s, "| {} |", shown.iter().map(|m| format!("![{m}]({name}/{m}.png)")).collect::<Vec<_>>().join(" | "));
    let diffs: Vec<String> = std::iter::once(String::new())
        .chain(run.methods.iter().map(|r| format!("![diff]({name}/{}-diff.png)", r.method.name())))
        .collect();
    let _ = writeln!(s, "| {} |\n", diffs.join(" | "));
    let _ = writeln!(s, "| method | PSNR box (dB) | SSIM box | PSNR tent (dB) | SSIM tent | time per frame (ms) |");
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for r in &run.methods {
        let [b, t] = r.quality;
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.4} | {:.2} | {:.4} | {:.1} |",
            r.method.name(),
            b.psnr,
            b.ssim,
            t.psnr,
            t.ssim,
            r.frame.seconds * 1e3
        );
    }
    let _ = writeln!(s, "\nPixel-radius study (Schilling f64 against each ground truth):\n");
    let _ = writeln!(s, "| pixel_radius | K3 weight | PSNR box | PSNR tent |\n|---|---|---|---|");
    for (rho, k3, b, t) in &run.radius_study {
        let _ = writeln!(s, "| {rho} | {k3} | {b:.2} | {t:.2} |");
    }
    if !run.core_errors.is_empty() {
        let _ = writeln!(s, "\nThe core against the f64 reference, per pixel:\n");
        let _ = writeln!(s, "| core | lod err max | p99 | mean | mip level changes | angle err p99 (deg) | max | face mismatches | flags |");
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
        for e in &run.core_errors {
            let _ = writeln!(
                s,
                "| {} | {:.4} | {:.4} | {:.5} | {} | {:.3} | {:.3} | {} of {} | {} |",
                e.name,
                e.lod[0],
                e.lod[1],
                e.lod[2],
                e.level_changes,
                e.angle[0],
                e.angle[1],
                e.face_mismatches,
                e.pixels,
                SceneRun::flag_summary(e)
            );
        }
        let first = &run.core_errors[0].name;
        let _ = writeln!(s, "\n| lod error ({first}) | angle error ({first}) | lod map (f64) |\n|---|---|---|");
        let _ = writeln!(
            s,
            "| ![]({name}/{first}-lod-error.png) | ![]({name}/{first}-angle-error.png) | ![]({name}/{}-lod.png) |",
            Method::Reference.name()
        );
    }
    let _ = writeln!(s, "\nSupersampling ladder against the {} ground truth:\n", f.name());
    let _ = writeln!(s, "| rays per pixel | PSNR (dB) | time per frame (ms) |\n|---|---|---|");
    for (spp, psnr, secs) in &run.ladder {
        let _ = writeln!(s, "| {spp} | {psnr:.2} | {:.1} |", secs * 1e3);
    }
    s.push('\n');
    s
}

/// The headline row of one scene.
pub fn headline_row(world: &World, run: &SceneRun) -> String {
    let i = usize::from(run.best.1 == Filter::Tent);
    let r = run.result(Method::Reference);
    let psnr = r.map_or(f64::NAN, |r| r.quality[i].psnr);
    let point = run.result(Method::Point).map_or(f64::NAN, |r| r.quality[i].psnr);
    let gpu = run.result(Method::Gpu).map_or(f64::NAN, |r| r.quality[i].psnr);
    let (rate, ratio) = match run.headline() {
        Some((spp, ratio)) => (format!("{spp}"), format!("{ratio:.1}x")),
        None => (format!("> {}", run.ladder.last().map_or(0, |l| l.0)), "-".into()),
    };
    format!(
        "| {} | {} | {:.2} | {:.2} | {:.2} | {} | {} | {} |",
        world.scene.name,
        world.effects,
        point,
        gpu,
        psnr,
        run.best.1.name(),
        rate,
        ratio
    )
}

/// The report's header and headline table.
pub fn header(command: &str, gt_spp: u32, rows: &[String]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# footprint report\n");
    let _ = writeln!(s, "Command: `{command}`. Ground truth: {gt_spp} stratified rays per pixel, level-0 bilinear, exact normals and full-resolution bump geometry per ray; PSNR on interior pixels, SSIM with silhouettes taken from the ground truth; LDR maps clamped, HDR maps tone-mapped by Reinhard x/(1+x), both sRGB-encoded. Times are wall-clock on this machine with rayon over rows, single runs.\n");
    let _ = writeln!(s, "## Headline\n");
    let _ = writeln!(s, "The supersampling rate that reaches Schilling's (f64) PSNR, and its time over Schilling's:\n");
    let _ = writeln!(
        s,
        "| scene | effects | point PSNR | GPU PSNR | Schilling PSNR | filter | rays per pixel to match | time ratio |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(s, "{r}");
    }
    s.push('\n');
    s
}
