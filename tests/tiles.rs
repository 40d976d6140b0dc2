//! The tile mode (decision 60) end to end on the quick sphere, which reflects every cube
//! face: tile 1 is per-pixel rendering, a tile corner's pixel is its per-pixel self, and
//! a pixel whose tile spans a face edge is evaluated on its own.

use footprint_core::TableMode;
use footprint_sim::experiment::render::{self, Frame, Method, TileCount};
use footprint_sim::numeric::formats::Format;
use footprint_sim::scene::world::{self, World};
use std::sync::OnceLock;

const METHODS: [Method; 2] = [Method::Reference, Method::Core(Format::Fx32, TableMode::Table10)];

fn sphere() -> &'static World {
    static WORLD: OnceLock<World> = OnceLock::new();
    WORLD.get_or_init(|| {
        let path = world::scenes_dir().join("sphere.toml");
        world::load_worlds(&[path], true).expect("sphere").remove(0)
    })
}

fn per_pixel(m: Method) -> Frame {
    render::render(sphere(), m, &render::derived_params(), 1)
}

fn tiled(m: Method, tile: u32) -> (Frame, TileCount) {
    let (frame, count) = render::render_tiled(sphere(), m, &render::derived_params(), 1, tile);
    (frame, count.expect("Schilling's methods count"))
}

#[test]
fn tile_one_is_per_pixel() {
    for m in METHODS {
        let (frame, count) = tiled(m, 1);
        assert!(frame.image.pixels == per_pixel(m).image.pixels, "{m:?}");
        assert!(count.pixels > 0);
        assert_eq!(count, TileCount { pixels: count.pixels, evaluations: count.pixels, fallbacks: 0 });
    }
}

#[test]
fn corner_pixels_are_per_pixel_and_the_others_cost_less() {
    let w = sphere().camera.width;
    for m in METHODS {
        let reference = per_pixel(m);
        let (frame, count) = tiled(m, 4);
        for (i, (got, want)) in frame.image.pixels.iter().zip(&reference.image.pixels).enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            if x % 4 == 0 && y % 4 == 0 {
                assert_eq!(got, want, "{m:?} corner ({x}, {y})");
            }
        }
        assert!(frame.image.pixels != reference.image.pixels, "{m:?}: nothing interpolated");
        assert!(count.evaluations_per_pixel() < 0.5, "{m:?}: {count:?}");
    }
}

/// Where a tile's corners lie on another face than the pixel's ray (seen in the per-pixel
/// face map), the pixel is its per-pixel self; the sphere has such pixels.
#[test]
fn tiles_across_a_face_edge_fall_back() {
    let world = sphere();
    let (w, h) = (world.camera.width, world.camera.height);
    let tile = 8;
    let reference = per_pixel(Method::Reference);
    let maps = reference.maps.as_ref().expect("maps");
    let (frame, count) = tiled(Method::Reference, tile);
    let mut across = 0;
    for (y, x) in (0..h).flat_map(|y| (0..w).map(move |x| (y, x))) {
        // The corners of nonzero weight: the far ones only off the tile's first column/row.
        let (i, j) = (x / tile * tile, y / tile * tile);
        let xs = if x == i { vec![i] } else { vec![i, i + tile] };
        let ys = if y == j { vec![j] } else { vec![j, j + tile] };
        let corners: Vec<(u32, u32)> = ys.iter().flat_map(|&cy| xs.iter().map(move |&cx| (cx, cy))).collect();
        let face = |(cx, cy): (u32, u32)| maps.face[(cy * w + cx) as usize];
        let pixel = face((x, y));
        let edge = corners.iter().all(|&(cx, cy)| cx < w && cy < h)
            && pixel != 255
            && corners.iter().any(|&c| face(c) != pixel && face(c) != 255);
        if edge {
            across += 1;
            let k = (y * w + x) as usize;
            assert_eq!(frame.image.pixels[k], reference.image.pixels[k], "({x}, {y})");
        }
    }
    assert!(across > 0, "no tile spans a face edge");
    assert!(count.fallbacks >= across, "{count:?} < {across}");
}
