//! Writing a run: PNGs per method, difference images, lod maps, heat maps of the core's
//! errors, `.npy` dumps with a JSON of their parameters, and the Markdown report. Every file
//! is written whole or not at all.

use crate::experiment::render::{self, Maps, Method};
use crate::experiment::study::SceneRun;
use crate::imaging::{self, Image, WriteError};
use crate::numeric::formats::{Format, TableMode};
use crate::scene::world::World;
use std::fmt::Write as _;
use std::path::Path;

/// The `.npy` maps of `--dump`: file suffix, meaning, unit (one vocabulary for every method).
pub const MAPS: [(&str, &str, &str); 9] = [
    ("lod", "level of detail of the probes", "mip levels"),
    ("lambda1", "major semi-axis of K (Schilling's methods only)", "level-0 texels"),
    ("lambda2", "minor semi-axis of K (Schilling's methods only)", "level-0 texels"),
    ("half_line", "centre to the outermost probe plus half a probe spacing", "level-0 texels"),
    ("face", "cube face code 0..5 (+x, -x, +y, -y, +z, -z), 255 off the object", "code"),
    ("angle", "probe line's direction in face (u, v)", "degrees in [0, 180)"),
    ("probes", "probe count, 0 off the object", "count"),
    ("fetches", "texel fetches (8 per trilinear probe, 4 on one level)", "count"),
    ("flags", "flag bits of method.md 2b", "bits"),
];

/// Writes one scene's images (and with `dump` its `.npy` maps) into `dir/<scene>/` and
/// returns the scene's Markdown section.
pub fn write_scene(world: &World, run: &SceneRun, dir: &Path, dump: bool) -> Result<String, WriteError> {
    let name = &world.scene.name;
    let sub = dir.join(name);
    imaging::create_dir(&sub)?;
    let (w, h) = run.size;
    let tm = world.tone_map;
    let png = |file: &str, img: &Image| imaging::write_png(&sub.join(file), img, tm);
    png("ground-truth.png", &run.ground_truth.image)?;
    let gt = &run.ground_truth.image;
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
                write_maps(&sub, world, run, r.method, maps)?;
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

/// The format and table a footprint method's footprint came from (f64: the reference).
fn source(m: Method) -> Option<(Format, Option<TableMode>)> {
    match m {
        Method::Reference => Some((Format::F64, None)),
        Method::Core(f, t) | Method::Elliptical(f, t) => Some((f, Some(t))),
        _ => None,
    }
}

/// `<method>-<map>.npy` for each non-empty map and `<method>.json`: what made them.
fn write_maps(dir: &Path, world: &World, run: &SceneRun, method: Method, m: &Maps) -> Result<(), WriteError> {
    let (rows, cols) = (run.size.1 as usize, run.size.0 as usize);
    let name = method.name();
    let npy = |map: &str| dir.join(format!("{name}-{map}.npy"));
    imaging::write_npy(&npy("lod"), rows, cols, &m.lod)?;
    if !m.lambda1.is_empty() {
        imaging::write_npy(&npy("lambda1"), rows, cols, &m.lambda1)?;
        imaging::write_npy(&npy("lambda2"), rows, cols, &m.lambda2)?;
    }
    imaging::write_npy(&npy("half_line"), rows, cols, &m.half_line)?;
    imaging::write_npy(&npy("face"), rows, cols, &m.face)?;
    imaging::write_npy(&npy("angle"), rows, cols, &m.angle)?;
    imaging::write_npy(&npy("probes"), rows, cols, &m.probes)?;
    imaging::write_npy(&npy("fetches"), rows, cols, &m.fetches)?;
    imaging::write_npy(&npy("flags"), rows, cols, &m.flags)?;
    let schilling = source(method);
    let maps: serde_json::Map<String, serde_json::Value> = MAPS
        .iter()
        .filter(|(map, ..)| !map.starts_with("lambda") || !m.lambda1.is_empty())
        .map(|(map, meaning, unit)| {
            let v = serde_json::json!({ "file": format!("{name}-{map}.npy"), "meaning": meaning, "unit": unit });
            (map.to_string(), v)
        })
        .collect();
    let json = serde_json::json!({
        "method": name,
        "format": schilling.map(|(f, _)| f.name()),
        "table": schilling.and_then(|(_, t)| t).map(TableMode::name),
        "pixel_radius": schilling.map(|_| run.params.pixel_radius),
        "k3_weight": schilling.filter(|_| world.effects.bump).map(|_| run.params.k3_scale),
        "filter": render::FILTER,
        "face_size": world.env.face_size(),
        "max_aniso": world.max_aniso,
        "size": [cols, rows],
        "rows": "row 0 at the top",
        "maps": maps,
    });
    let text = serde_json::to_string_pretty(&json).unwrap_or_default() + "\n";
    imaging::write_atomic(&dir.join(format!("{name}.json")), text.as_bytes())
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
    let p = run.params;
    let _ = writeln!(
        s,
        "Ground truth and metrics with the {}; Schilling's methods ran with pixel_radius {:.4} and K3 weight {:.4}, derived from it (decision 50).\n",
        render::FILTER,
        p.pixel_radius,
        p.k3_scale
    );
    let shown: Vec<String> =
        std::iter::once("ground-truth".to_string()).chain(run.methods.iter().map(|r| r.method.name())).collect();
    let _ = writeln!(s, "| {} |", shown.join(" | "));
    let _ = writeln!(s, "|{}|", shown.iter().map(|_| "---").collect::<Vec<_>>().join("|"));
    let _ =
        writeln!(s, "| {} |", shown.iter().map(|m| format!("![{m}]({name}/{m}.png)")).collect::<Vec<_>>().join(" | "));
    let diffs: Vec<String> = std::iter::once(String::new())
        .chain(run.methods.iter().map(|r| format!("![diff]({name}/{}-diff.png)", r.method.name())))
        .collect();
    let _ = writeln!(s, "| {} |\n", diffs.join(" | "));
    let _ = writeln!(
        s,
        "| method | PSNR (dB) | SSIM | texel fetches per pixel, mean | max | time per frame (ms, median) |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for r in &run.methods {
        let _ = writeln!(
            s,
            "| {} | {:.2} | {:.4} | {:.1} | {} | {:.1} |",
            r.method.name(),
            r.quality.psnr,
            r.quality.ssim,
            r.fetches.mean,
            r.fetches.max,
            r.frame.seconds * 1e3
        );
    }
    let _ = writeln!(s, "\nPixel-radius study (Schilling f64 against the ground truth; a study, not a choice):\n");
    let _ = writeln!(s, "| pixel_radius | K3 weight | PSNR (dB) |\n|---|---|---|");
    for (rho, k3, psnr) in &run.radius_study {
        let _ = writeln!(s, "| {rho:.4} | {k3:.4} | {psnr:.2} |");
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
    let _ = writeln!(s, "\nSupersampling ladder:\n");
    let _ = writeln!(
        s,
        "| rays per pixel | PSNR (dB) | texel fetches per pixel | time per frame (ms) |\n|---|---|---|---|"
    );
    for l in &run.ladder {
        let _ = writeln!(s, "| {} | {:.2} | {:.1} | {:.1} |", l.spp, l.psnr, l.fetches.mean, l.seconds * 1e3);
    }
    s.push('\n');
    s
}

/// The headline's methods: point, the GPU peer, Schilling's f64 (paper rule), the elliptical
/// rule and the core in the default format, with table 10 (the first of `--format`/`--table`).
pub fn headline_methods(run: &SceneRun) -> Vec<Method> {
    let first = |pick: fn(Method) -> bool| run.methods.iter().map(|r| r.method).find(|m| pick(*m));
    [
        Some(Method::Point),
        Some(Method::Gpu),
        Some(Method::Reference),
        first(|m| matches!(m, Method::Elliptical(..))),
        first(|m| matches!(m, Method::Core(..))),
    ]
    .into_iter()
    .flatten()
    .filter(|m| run.result(*m).is_some())
    .collect()
}

/// The headline rows of one scene: quality, and cost with the matching supersampling rate.
pub fn headline_rows(world: &World, run: &SceneRun) -> (String, String) {
    let methods = headline_methods(run);
    let quality: Vec<String> = methods
        .iter()
        .filter_map(|m| run.result(*m))
        .map(|r| format!("{:.2} / {:.3}", r.quality.psnr, r.quality.ssim))
        .collect();
    let cost: Vec<String> = methods
        .iter()
        .filter(|m| **m != Method::Point)
        .filter_map(|m| run.result(*m).map(|r| (m, r)))
        .map(|(m, r)| {
            let matched = match run.matching(*m) {
                Some(x) => format!("{} spp, {:.1}x time, {:.1}x fetches", x.spp, x.time_ratio, x.fetch_ratio),
                None => format!("> {} spp", run.ladder.last().map_or(0, |l| l.spp)),
            };
            format!("{:.1} (max {}); {matched}", r.fetches.mean, r.fetches.max)
        })
        .collect();
    let scene = format!("| {} | {} |", world.scene.name, world.effects);
    (format!("{scene} {} |", quality.join(" | ")), format!("{scene} {} |", cost.join(" | ")))
}

/// The report's header and headline tables; `methods` are the headline's, in order.
pub fn header(command: &str, gt_spp: u32, tile: u32, methods: &[Method], rows: &[(String, String)]) -> String {
    let mut s = String::new();
    let names: Vec<String> = methods.iter().map(Method::name).collect();
    let _ = writeln!(s, "# footprint report\n");
    let _ = writeln!(s, "Command: `{command}`. Ground truth: {gt_spp} stratified rays per pixel with the {} (the one filter of every scene and method, decision 50), level-0 bilinear, exact normals and full-resolution bump geometry per ray; PSNR on interior pixels, SSIM with silhouettes taken from the ground truth; LDR maps clamped, HDR maps tone-mapped by Reinhard x/(1+x), both sRGB-encoded. Schilling's methods run with pixel_radius {:.4} and K3 weight {:.4}, derived from the filter (decision 50); `ellipse-*` is the elliptical probe rule on the core's footprint (decisions 51, 59). Times are wall-clock medians of frames on this machine with rayon over rows; texel fetches: 8 per trilinear probe, 4 per probe on one level, 4 per supersampling ray.\n", render::FILTER, render::derived_params().pixel_radius, render::derived_params().k3_scale);
    if tile > 1 {
        let _ = writeln!(s, "Tile mode (decision 60): Schilling's methods evaluate the footprint once per {tile} x {tile} pixel tile corner and interpolate K between; `footprint tiles` measures what it costs.\n");
    }
    let _ = writeln!(s, "## Headline\n");
    let _ = writeln!(s, "PSNR (dB) / SSIM:\n");
    let _ = writeln!(s, "| scene | effects | {} |", names.join(" | "));
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(names.len()));
    for (q, _) in rows {
        let _ = writeln!(s, "{q}");
    }
    let footprint: Vec<&String> = names.iter().filter(|n| *n != &Method::Point.name()).collect();
    let _ = writeln!(s, "\nTexel fetches per pixel, mean (max); the supersampling rate whose PSNR reaches the method's, its time and its fetches over the method's:\n");
    let _ =
        writeln!(s, "| scene | effects | {} |", footprint.iter().map(|n| n.as_str()).collect::<Vec<_>>().join(" | "));
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(footprint.len()));
    for (_, c) in rows {
        let _ = writeln!(s, "{c}");
    }
    s.push('\n');
    s
}
