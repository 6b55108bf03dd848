//! Radiance pictures as pattern data (colorpict, mixpict; Radiance's
//! `getpict`, scene-language.md §3.14): a picture becomes three 2-D tables,
//! one per channel, interpolated as data files are ([`DataTable::value`]).
//!
//! The first dimension is the row, counted from the bottom of the image;
//! the second the column from the left. Samples sit on grid nodes (the
//! first and last pixels at the edges of the domain). The shorter side of
//! the image spans 0..1 and the longer one its length in those units,
//! allowing for the pixel aspect ratio: with `PIXASPECT=a` (height over
//! width of a pixel, the product of every such header line) the domain is
//! 0..1 across and 0..a·yr/xr up when xr ≤ yr·a, else 0..1 up and
//! 0..xr/(yr·a) across. Values are the stored RGBE values
//! ((byte + ½)·2^(E−136)); `EXPOSURE=` is ignored, as Radiance ignores it
//! here. Pictures in any other format than RGBE (XYZE included) are
//! refused.

use crate::error::{Error, Result};
use crate::io::picture::{read_picture, Picture, RGBE_FORMAT};
use crate::pattern::data::{Axis, DataTable};

/// The red, green and blue tables of the picture file `name`, found
/// through RAYPATH.
pub fn load(name: &str) -> Result<[DataTable; 3]> {
    let path = crate::cal::getpath(name, &crate::cal::raypath())
        .ok_or_else(|| Error::system(format!("cannot find picture file \"{name}\"")))?;
    let f = std::fs::File::open(&path).map_err(|_| Error::system(format!("cannot open picture file \"{path}\"")))?;
    let bad = || Error::user(format!("bad picture file \"{path}\""));
    let picture = read_picture(&mut std::io::BufReader::new(f)).map_err(|_| bad())?;
    tables(name, &picture).ok_or_else(bad)
}

/// The three channel tables of a picture read into memory, or None if
/// Radiance would not take it as pattern data (not RGBE, or a pixel
/// aspect ratio that is not positive).
pub fn tables(name: &str, p: &Picture) -> Option<[DataTable; 3]> {
    if p.info.format.as_deref().is_some_and(|f| f != RGBE_FORMAT) {
        return None;
    }
    let aspect = p.info.pixaspect;
    if aspect.is_nan() || aspect <= crate::FTINY {
        return None;
    }
    let (xr, yr) = (p.width, p.height);
    // The domain of each axis, computed in double and kept in single
    // precision as Radiance's table does.
    let (rows, columns) = if xr as f64 <= yr as f64 * aspect {
        (aspect * yr as f64 / xr as f64, 1.0)
    } else {
        (1.0, xr as f64 / yr as f64 / aspect)
    };
    let axis = |span: f64, count: usize| Axis { origin: 0.0, span: span as f32, count, points: None };
    let axes = vec![axis(rows, yr), axis(columns, xr)];
    let mut channels: [Vec<f32>; 3] = std::array::from_fn(|_| Vec::with_capacity(xr * yr));
    for row in 0..yr {
        // Row 0 of the table is the bottom of the image.
        let y = yr - 1 - row;
        for x in 0..xr {
            let c = p.stored(x, y);
            for k in 0..3 {
                channels[k].push(c[k]);
            }
        }
    }
    Some(channels.map(|values| DataTable { name: name.to_string(), axes: axes.clone(), values }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::picture::{read_picture, rgbe, rgbe_decode, write_scanline};

    /// The value a stored pixel of colour `v` reads back as.
    fn stored(v: f64) -> f64 {
        rgbe_decode(rgbe([v; 3]))[0] as f64
    }

    /// The channel tables of a picture file with these header lines,
    /// resolution line and pixels (in file order).
    fn grid(header: &str, res: &str, pixels: &[[f64; 3]]) -> Option<[DataTable; 3]> {
        let mut bytes = format!("#?RADIANCE\n{header}\n{res}\n").into_bytes();
        let px: Vec<[u8; 4]> = pixels.iter().map(|&c| rgbe(c)).collect();
        write_scanline(&mut bytes, &px);
        let p = read_picture(&mut &bytes[..]).unwrap();
        tables("p.hdr", &p)
    }

    #[test]
    fn rows_run_from_the_bottom_and_nodes_sit_on_the_edges() {
        // 3 wide, 2 high, first scanline the top (-Y): top row 1 2 3, bottom 4 5 6.
        let px: Vec<[f64; 3]> = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0].iter().map(|&v| [v, v, v]).collect();
        let t = grid("FORMAT=32-bit_rle_rgbe\n", "-Y 2 +X 3", &px).unwrap();
        assert_eq!((t[0].axes[0].span, t[0].axes[1].span), (1.0, 1.5));
        // (v, u): the bottom-left node is 4, the top-right one 3.
        assert_eq!(t[0].value(&[0.0, 0.0]), stored(4.0));
        assert_eq!(t[1].value(&[1.0, 1.5]), stored(3.0));
        assert_eq!(t[2].value(&[1.0, 0.75]), stored(2.0));
        assert_eq!(t[0].value(&[0.5, 0.75]), 0.5 * (stored(2.0) + stored(5.0)));
        // The same picture stored bottom row first (+Y) reads the same.
        let flipped: Vec<[f64; 3]> = px[3..].iter().chain(&px[..3]).copied().collect();
        assert_eq!(grid("", "+Y 2 +X 3", &flipped).unwrap(), t);
        // ... and so does it stored column by column, right to left.
        let columns: Vec<[f64; 3]> = [3.0, 6.0, 2.0, 5.0, 1.0, 4.0].iter().map(|&v| [v, v, v]).collect();
        assert_eq!(grid("", "-X 3 -Y 2", &columns).unwrap(), t);
    }

    #[test]
    fn a_single_row_is_constant_up_the_picture() {
        let t = grid("", "-Y 1 +X 2", &[[1.0; 3], [3.0; 3]]).unwrap();
        let mean = 0.5 * (stored(1.0) + stored(3.0));
        assert_eq!(t[0].value(&[0.7, 1.0]), mean);
        assert_eq!(t[0].value(&[-5.0, 1.0]), mean);
        assert_eq!(t[0].value(&[0.0, 2.0]), stored(3.0));
    }

    #[test]
    fn pixel_aspect_sets_the_longer_side() {
        let px = vec![[1.0; 3]; 8];
        let spans = |t: [DataTable; 3]| (t[0].axes[0].span, t[0].axes[1].span);
        // 4 wide, 2 high, pixels twice as tall as wide: square.
        assert_eq!(spans(grid("PIXASPECT=2\n", "-Y 2 +X 4", &px).unwrap()), (1.0, 1.0));
        // 2 wide, 4 high, aspect .5·.5 (header values multiply): 2 across.
        assert_eq!(spans(grid("PIXASPECT=0.5\nPIXASPECT=0.5\n", "-Y 4 +X 2", &px).unwrap()), (1.0, 2.0));
        assert_eq!(spans(grid("PIXASPECT=3\n", "-Y 4 +X 2", &px).unwrap()), (6.0, 1.0));
    }

    #[test]
    fn only_rgbe_pictures_with_a_positive_aspect_are_taken() {
        let px = vec![[1.0; 3]; 2];
        assert!(grid("FORMAT=32-bit_rle_xyze\n", "-Y 1 +X 2", &px).is_none());
        assert!(grid("PIXASPECT=0\n", "-Y 1 +X 2", &px).is_none());
        // EXPOSURE does not scale the values.
        assert_eq!(grid("EXPOSURE=4\n", "-Y 1 +X 2", &px).unwrap()[0].value(&[0.0, 1.0]), stored(1.0));
    }
}
