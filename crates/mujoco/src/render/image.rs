//! Rendered frames and the files they are written to: PNG (through the
//! `png` crate mujoco-rs's renderer uses) and animated GIF (the `gif`
//! crate, a palette quantized per frame).

use crate::MujocoError;
use mujoco_rs::renderer::png;
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

/// An RGB image, 8 bits per channel, rows from the top.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Frame {
    /// The image of `width` × `height` pixels with `rgb` (3 bytes per pixel,
    /// row after row from the top).
    ///
    /// # Errors
    /// [`MujocoError::Invalid`] for a zero size, [`MujocoError::Dimension`]
    /// when `rgb` does not hold `3 width height` bytes.
    pub fn new(width: usize, height: usize, rgb: Vec<u8>) -> Result<Self, MujocoError> {
        for (what, value) in [("width", width), ("height", height)] {
            if value == 0 {
                return Err(MujocoError::Invalid {
                    what,
                    index: 0,
                    value: 0.0,
                    rule: "must be > 0",
                });
            }
        }
        if rgb.len() != 3 * width * height {
            return Err(MujocoError::Dimension {
                what: "rgb",
                expected: 3 * width * height,
                got: rgb.len(),
            });
        }
        Ok(Self { width, height, rgb })
    }

    /// Width (pixels).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height (pixels).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixels: 3 bytes (R, G, B) each, row after row from the top.
    pub fn rgb(&self) -> &[u8] {
        &self.rgb
    }

    /// The image at half the size (each pixel the mean of a 2 × 2 block; an
    /// odd last row or column is dropped). A 1-pixel side stays 1.
    #[must_use]
    pub fn half(&self) -> Self {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut rgb = Vec::with_capacity(3 * w * h);
        for y in 0..h {
            for x in 0..w {
                for c in 0..3 {
                    let mut sum = 0u32;
                    let mut count = 0u32;
                    for (dy, dx) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                        let (sy, sx) = (2 * y + dy, 2 * x + dx);
                        if sy < self.height && sx < self.width {
                            sum += u32::from(self.rgb[3 * (sy * self.width + sx) + c]);
                            count += 1;
                        }
                    }
                    rgb.push(((sum + count / 2) / count) as u8);
                }
            }
        }
        Self {
            width: w,
            height: h,
            rgb,
        }
    }
}

/// [`MujocoError::Render`] for a failure to write `path`.
fn write_error(path: &Path, e: impl std::fmt::Display) -> MujocoError {
    MujocoError::Render {
        message: format!("writing {}: {e}", path.display()),
    }
}

/// Writes `frame` to `path` as an 8-bit RGB PNG.
///
/// # Errors
/// [`MujocoError::Render`] naming the file when it cannot be created or
/// written.
pub fn write_png(frame: &Frame, path: &Path) -> Result<(), MujocoError> {
    let file = File::create(path).map_err(|e| write_error(path, e))?;
    let size = |v: usize| u32::try_from(v).map_err(|e| write_error(path, e));
    let mut encoder = png::Encoder::new(
        BufWriter::new(file),
        size(frame.width)?,
        size(frame.height)?,
    );
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::High);
    let mut writer = encoder.write_header().map_err(|e| write_error(path, e))?;
    writer
        .write_image_data(&frame.rgb)
        .map_err(|e| write_error(path, e))?;
    writer.finish().map_err(|e| write_error(path, e))
}

/// Writes `frames` to `path` as an animated GIF that loops, `delay_cs`
/// hundredths of a second per frame (4 for 25 frames per second).
///
/// # Errors
/// [`MujocoError::Invalid`] for no frames, a delay of zero, or frames of
/// different sizes or above 65535 pixels a side; [`MujocoError::Render`]
/// naming the file when it cannot be written.
pub fn write_gif(frames: &[Frame], delay_cs: u16, path: &Path) -> Result<(), MujocoError> {
    let invalid = |what, value: f64, rule| MujocoError::Invalid {
        what,
        index: 0,
        value,
        rule,
    };
    let first = frames
        .first()
        .ok_or_else(|| invalid("frames", 0.0, "a GIF needs at least one frame"))?;
    if delay_cs == 0 {
        return Err(invalid("delay", 0.0, "must be > 0 hundredths of a second"));
    }
    let (w, h) = (first.width, first.height);
    if let Some(k) = frames.iter().position(|f| (f.width, f.height) != (w, h)) {
        return Err(MujocoError::Invalid {
            what: "frames",
            index: k,
            value: frames[k].width as f64,
            rule: "every frame must have the first frame's size",
        });
    }
    let side = |v: usize| {
        u16::try_from(v).map_err(|_| invalid("frame size", v as f64, "at most 65535 pixels a side"))
    };
    let (w, h) = (side(w)?, side(h)?);
    let file = File::create(path).map_err(|e| write_error(path, e))?;
    let mut encoder =
        gif::Encoder::new(BufWriter::new(file), w, h, &[]).map_err(|e| write_error(path, e))?;
    encoder
        .set_repeat(gif::Repeat::Infinite)
        .map_err(|e| write_error(path, e))?;
    for frame in frames {
        let mut image = gif::Frame::from_rgb_speed(w, h, &frame.rgb, 10);
        image.delay = delay_cs;
        encoder
            .write_frame(&image)
            .map_err(|e| write_error(path, e))?;
    }
    Ok(())
}
