//! One picture as a PNG.

use super::{commit, partial_path};
use crate::error::RenderError;
use image::RgbaImage;
use std::path::Path;

/// Writes `picture` to `path` (written whole or not at all).
pub fn save_png(path: &Path, picture: &RgbaImage) -> Result<(), RenderError> {
    let partial = partial_path(path);
    let result = picture.save_with_format(&partial, image::ImageFormat::Png);
    if let Err(e) = result {
        let _ = std::fs::remove_file(&partial);
        return Err(RenderError::write(path, e));
    }
    commit(&partial, path)
}
