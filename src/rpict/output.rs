//! Where rpict's rows go: a Radiance picture streamed band by band, or an
//! OpenEXR (float RGB, view and command line in its header) or PNG (8-bit
//! sRGB after an exposure) written when the frame is done; to standard
//! output or an exclusively created file.

use std::fs::File;
use std::io::{self, Write};

use crate::io::picture::{write_scanline, write_scanline_f32, Resolution};
use crate::rpict::options::PictureFormat;
use crate::rpict::sample::{Sample, Scanline};
use crate::rpict::Frame;
use crate::{Error, Result};

enum Destination {
    Stdout(io::BufWriter<io::Stdout>),
    File(io::BufWriter<File>),
}

impl Write for Destination {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Destination::Stdout(w) => w.write(buf),
            Destination::File(w) => w.write(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match self {
            Destination::Stdout(w) => w.flush(),
            Destination::File(w) => w.flush(),
        }
    }
}

/// A picture kept until the frame is done (EXR, PNG).
struct Held {
    format: PictureFormat,
    width: usize,
    height: usize,
    /// Rows from the top.
    pixels: Vec<[f32; 3]>,
    /// The Radiance header (for the EXR's attributes).
    header: String,
    view: String,
    pixel_aspect: f64,
    /// `--exposure` for PNG (automatic when `None`).
    exposure: Option<f64>,
}

/// Writes one frame.
pub struct FrameWriter {
    out: Destination,
    held: Option<Held>,
}

fn write_error(e: &io::Error) -> Error {
    Error::io("write error in render", e)
}

impl FrameWriter {
    /// Open the destination (`-o` files are created exclusively, as rpict
    /// does) and write the header.
    pub fn open(format: PictureFormat, path: Option<&str>, header: String, frame: &Frame, exposure: Option<f64>) -> Result<FrameWriter> {
        let out = match path {
            None => Destination::Stdout(io::BufWriter::with_capacity(1 << 16, io::stdout())),
            Some(p) => {
                let f = File::options()
                    .write(true)
                    .create_new(true)
                    .open(p)
                    .map_err(|e| Error::io(&format!("cannot open output file \"{p}\""), &e))?;
                Destination::File(io::BufWriter::with_capacity(1 << 16, f))
            }
        };
        let mut w = FrameWriter { out, held: None };
        if format == PictureFormat::Hdr {
            w.out.write_all(header.as_bytes()).map_err(|e| write_error(&e))?;
        } else {
            w.held = Some(Held {
                format,
                width: frame.width.max(0) as usize,
                height: frame.height.max(0) as usize,
                pixels: Vec::new(),
                header,
                view: frame.view.format(),
                pixel_aspect: frame.pixel_aspect,
                exposure,
            });
        }
        Ok(w)
    }

    /// The resolution line.
    pub fn begin(&mut self, res: Resolution) -> Result<()> {
        if self.held.is_some() {
            return Ok(());
        }
        writeln!(self.out, "{}", res.line()).map_err(|e| write_error(&e))
    }

    /// Whether rows are written as RGBE scanlines as they come (else they
    /// are held for an EXR or PNG at the end).
    pub fn writes_rgbe(&self) -> bool {
        self.held.is_none()
    }

    /// Rows, top of the picture first, with their encoding where the
    /// sampler made it ([`encode_row`]).
    pub fn rows(&mut self, rows: &[Scanline]) -> Result<()> {
        if let Some(h) = self.held.as_mut() {
            h.pixels.extend(rows.iter().flat_map(|r| r.px).map(|s| s.0));
            return Ok(());
        }
        let mut buf = Vec::new();
        for row in rows {
            let bytes = match row.encoded {
                Some(b) => b,
                None => {
                    buf.clear();
                    encode_row(row.px, &mut buf);
                    &buf
                }
            };
            self.out.write_all(bytes).map_err(|e| write_error(&e))?;
        }
        Ok(())
    }

    /// One scanline already in RGBE (salvaged by `-r`).
    pub fn encoded_row(&mut self, pixels: &[[u8; 4]]) -> Result<()> {
        let mut buf = Vec::with_capacity(pixels.len() * 4 + 4);
        write_scanline(&mut buf, pixels);
        self.out.write_all(&buf).map_err(|e| write_error(&e))
    }

    pub fn flush(&mut self) -> Result<()> {
        self.out.flush().map_err(|e| write_error(&e))
    }

    /// A picture with no pixels: its resolution line says so.
    pub fn finish_empty(mut self) -> Result<()> {
        if self.held.is_some() {
            return Err(Error::user("empty output picture"));
        }
        writeln!(self.out, "-Y {:8} +X {:8}", 0, 0).map_err(|e| write_error(&e))?;
        self.flush()
    }

    pub fn finish(mut self) -> Result<()> {
        if let Some(h) = self.held.take() {
            let bytes = match h.format {
                PictureFormat::Exr => encode_exr(&h)?,
                _ => encode_png(&h)?,
            };
            self.out.write_all(&bytes).map_err(|e| write_error(&e))?;
        }
        self.flush()
    }
}

/// Append a scanline of samples as RGBE, run-length encoded as rpict
/// writes it (the sampler's [`crate::rpict::sample::Encoder`]).
pub fn encode_row(row: &[Sample], out: &mut Vec<u8>) {
    write_scanline_f32(out, row.iter().map(|s| &s.0));
}

/// OpenEXR, 32-bit float RGB; the Radiance header's command line and the
/// view are kept as text attributes, the pixel aspect as the standard one.
fn encode_exr(h: &Held) -> Result<Vec<u8>> {
    use exr::prelude::*;
    let (w, pixels) = (h.width, &h.pixels);
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let p = pixels[y * w + x];
        (p[0], p[1], p[2])
    });
    let mut layer = Layer::new((h.width, h.height), LayerAttributes::default(), Encoding::SMALL_LOSSLESS, channels);
    layer.attributes.software_name = Text::new_or_none(crate::VERSION);
    let text = |s: &str| Text::new_or_none(s.trim());
    if let Some(v) = text(&h.view) {
        layer.attributes.other.insert(Text::from("radiance_view"), AttributeValue::Text(v));
    }
    let header: String = h.header.lines().filter(|l| !l.starts_with("FORMAT=")).collect::<Vec<_>>().join("\n");
    if let Some(t) = Text::new_or_none(&header) {
        layer.attributes.other.insert(Text::from("radiance_header"), AttributeValue::Text(t));
    }
    let mut image = Image::from_layer(layer);
    image.attributes.pixel_aspect = h.pixel_aspect as f32;
    let mut buf = std::io::Cursor::new(Vec::new());
    image
        .write()
        .to_buffered(&mut buf)
        .map_err(|e| crate::Error::system(format!("cannot write EXR picture: {e}")))?;
    Ok(buf.into_inner())
}

/// Radiance's photopic weights, for the automatic exposure.
fn luminance(p: &[f32; 3]) -> f64 {
    0.265074126 * p[0] as f64 + 0.670114631 * p[1] as f64 + 0.064811243 * p[2] as f64
}

/// The PNG exposure: given, or one that puts the picture's average
/// luminance at 0.5 (as `pfilt -1` normalises by default).
pub fn png_exposure(pixels: &[[f32; 3]], given: Option<f64>) -> f64 {
    if let Some(e) = given {
        return e;
    }
    let sum: f64 = pixels.iter().map(luminance).filter(|l| l.is_finite() && *l > 0.0).sum();
    if sum <= 0.0 { 1.0 } else { 0.5 * pixels.len() as f64 / sum }
}

/// The sRGB transfer curve of a linear value in [0, 1].
pub fn srgb(v: f64) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let e = if v <= 0.0031308 { 12.92 * v } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 };
    (e * 255.0).round() as u8
}

/// 8-bit sRGB PNG after the exposure.
fn encode_png(h: &Held) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let e = png_exposure(&h.pixels, h.exposure);
    let bytes: Vec<u8> = h.pixels.iter().flat_map(|p| p.map(|c| srgb(c as f64 * e))).collect();
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&bytes, h.width as u32, h.height as u32, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::system(format!("cannot write PNG picture: {e}")))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_curve_and_exposure() {
        assert_eq!(srgb(0.0), 0);
        assert_eq!(srgb(1.0), 255);
        assert_eq!(srgb(2.0), 255);
        assert_eq!(srgb(0.5), 188);
        assert_eq!(srgb(0.001), 3);
        let px = [[1.0f32; 3], [3.0; 3]];
        assert!((png_exposure(&px, None) - 0.25).abs() < 1e-6);
        assert_eq!(png_exposure(&px, Some(2.0)), 2.0);
        assert_eq!(png_exposure(&[[0.0; 3]], None), 1.0);
    }
}
