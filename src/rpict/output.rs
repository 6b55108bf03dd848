//! Where rpict's rows go: a Radiance picture streamed band by band (to
//! standard output or an exclusively created file).

use std::fs::File;
use std::io::{self, Write};

use crate::io::picture::{rgbe_f32, write_scanline, Resolution};
use crate::rpict::options::PictureFormat;
use crate::rpict::sample::Sample;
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

/// Writes one frame.
pub struct FrameWriter {
    out: Destination,
}

fn write_error(e: &io::Error) -> Error {
    Error::io("write error in render", e)
}

impl FrameWriter {
    /// Open the destination (`-o` files are created exclusively, as rpict
    /// does) and write the header.
    pub fn open(format: PictureFormat, path: Option<&str>, header: String, _frame: &Frame) -> Result<FrameWriter> {
        if format != PictureFormat::Hdr {
            return Err(Error::unsupported("only Radiance (.hdr) picture output is built"));
        }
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
        let mut w = FrameWriter { out };
        w.out.write_all(header.as_bytes()).map_err(|e| write_error(&e))?;
        Ok(w)
    }

    /// The resolution line.
    pub fn begin(&mut self, res: Resolution) -> Result<()> {
        writeln!(self.out, "{}", res.line()).map_err(|e| write_error(&e))
    }

    /// Rows, top of the picture first (encoded in parallel).
    pub fn rows(&mut self, rows: &[Vec<Sample>]) -> Result<()> {
        use rayon::prelude::*;
        let encoded: Vec<Vec<u8>> = rows
            .par_iter()
            .map(|row| {
                let pixels: Vec<[u8; 4]> = row.iter().map(|s| rgbe_f32(s.0)).collect();
                let mut buf = Vec::with_capacity(pixels.len() * 4 + 4);
                write_scanline(&mut buf, &pixels);
                buf
            })
            .collect();
        for buf in encoded {
            self.out.write_all(&buf).map_err(|e| write_error(&e))?;
        }
        Ok(())
    }

    pub fn flush(&mut self) -> Result<()> {
        self.out.flush().map_err(|e| write_error(&e))
    }

    /// A picture with no pixels: its resolution line says so.
    pub fn finish_empty(mut self) -> Result<()> {
        writeln!(self.out, "-Y {:8} +X {:8}", 0, 0).map_err(|e| write_error(&e))?;
        self.flush()
    }

    pub fn finish(mut self) -> Result<()> {
        self.flush()
    }
}
