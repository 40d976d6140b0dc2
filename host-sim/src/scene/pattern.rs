//! Procedural environments: patterns defined on the sphere of directions, high-frequency on
//! purpose so that unfiltered lookups alias ([`CubeMap::procedural`](crate::scene::envmap::CubeMap::procedural)
//! bakes one into a cube map).

use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, PI};

/// A procedural environment, defined on the sphere of directions (continuous across face
/// edges), high-frequency on purpose so that unfiltered lookups alias. With
/// `lon = atan2(x, -z)` and `lat = asin(y)` of the unit direction; a count of 0 counts as 1.
/// An odd count around the equator makes two cells of one colour meet at lon = 180 deg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pattern {
    /// Checkerboard in longitude/latitude, light/dark: `cells` cells around the equator,
    /// `cells / 2` from pole to pole (square at the equator).
    Checker {
        /// Cells around the equator.
        cells: u32,
    },
    /// Meridian stripes, red/cream: `count` stripes around the equator.
    Stripes {
        /// Stripes around the equator.
        count: u32,
    },
    /// Grid of thin lines, `360/lines` degrees apart, on a dark background: meridians
    /// (great circles, yellow) and parallels from the equator (cyan).
    Grid {
        /// Lines around the equator.
        lines: u32,
        /// Line width in degrees (clamped to [0, the spacing]).
        width: f64,
    },
    /// Text-like lines of blocky glyphs (5x7 blocks in 6x8 cells) from a hash of the cell,
    /// in three inks on paper: `rows` text lines from pole to pole, glyph cells kept roughly
    /// square at every latitude.
    Glyphs {
        /// Text lines from pole to pole.
        rows: u32,
    },
}

const CHECKER: [[f32; 3]; 2] = [[0.9, 0.9, 0.85], [0.03, 0.05, 0.12]];
const STRIPES: [[f32; 3]; 2] = [[0.8, 0.15, 0.05], [0.9, 0.85, 0.6]];
const GRID_BACKGROUND: [f32; 3] = [0.02, 0.03, 0.05];
const GRID_PARALLEL: [f32; 3] = [0.1, 0.7, 0.9];
const GRID_MERIDIAN: [f32; 3] = [0.95, 0.75, 0.1];
const PAPER: [f32; 3] = [0.85, 0.82, 0.72];
const INKS: [[f32; 3]; 3] = [[0.02, 0.02, 0.03], [0.45, 0.03, 0.02], [0.02, 0.06, 0.35]];

fn splitmix64(z: u64) -> u64 {
    let z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    let z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn hash3(a: u64, b: u64, c: u64) -> u64 {
    splitmix64(a ^ splitmix64(b ^ splitmix64(c)))
}

impl Pattern {
    /// The colour (linear RGB) in unit direction `d`.
    pub(super) fn colour(&self, d: DVec3) -> [f32; 3] {
        let lon = d.x.atan2(-d.z);
        let lat = d.y.clamp(-1.0, 1.0).asin();
        let t_lon = (lon + PI) / PI; // [0, 2] around
        let t_lat = (lat + FRAC_PI_2) / PI; // [0, 1] south to north
        match *self {
            Pattern::Checker { cells } => {
                let n = f64::from(cells.max(1));
                let i = (0.5 * t_lon * n).floor() as i64 + (0.5 * t_lat * n).floor() as i64;
                CHECKER[i.rem_euclid(2) as usize]
            }
            Pattern::Stripes { count } => {
                let i = (0.5 * t_lon * f64::from(count.max(1))).floor() as i64;
                STRIPES[i.rem_euclid(2) as usize]
            }
            Pattern::Grid { lines, width } => {
                let spacing = 2.0 * PI / f64::from(lines.max(1));
                let half = 0.5 * width.to_radians().clamp(0.0, spacing);
                let off = |a: f64| {
                    let r = a.rem_euclid(spacing);
                    r.min(spacing - r)
                };
                if off(lat) < half {
                    GRID_PARALLEL
                } else if off(lon) * lat.cos() < half {
                    GRID_MERIDIAN
                } else {
                    GRID_BACKGROUND
                }
            }
            Pattern::Glyphs { rows } => {
                let n = rows.max(1);
                let fr = t_lat * f64::from(n);
                let row = (fr.floor() as i64).clamp(0, i64::from(n) - 1);
                let lat_c = (row as f64 + 0.5) / f64::from(n) * PI - FRAC_PI_2;
                // Cells 6 blocks wide, 8 high: width 0.75 of the row height.
                let cols = ((2.0 * f64::from(n) * lat_c.cos() / 0.75).round() as i64).max(1);
                let fc = 0.5 * t_lon * cols as f64;
                let col = (fc.floor() as i64).clamp(0, cols - 1);
                let bx = ((fc - col as f64) * 6.0).floor() as u64;
                let by = ((fr - row as f64) * 8.0).floor() as u64;
                let cell = hash3(row as u64, col as u64, 0x676c_7970);
                if bx >= 5 || by >= 7 || cell & 7 == 0 || hash3(cell, bx, by) & 1 == 0 {
                    PAPER
                } else {
                    INKS[((cell >> 3) % 3) as usize]
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An odd stripe count makes two stripes of one colour meet at lon = 180 deg (the +z
    /// direction), an even one two of each colour.
    #[test]
    fn stripes_meet_at_the_back() {
        let (east, west) = (DVec3::new(1e-6, 0.0, 1.0).normalize(), DVec3::new(-1e-6, 0.0, 1.0).normalize());
        let odd = Pattern::Stripes { count: 3 };
        assert_eq!(odd.colour(east), odd.colour(west));
        let even = Pattern::Stripes { count: 4 };
        assert_ne!(even.colour(east), even.colour(west));
        assert_eq!(even.colour(-DVec3::Z), STRIPES[0]);
    }
}
