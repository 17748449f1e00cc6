//! Two recorded runs side by side, with labels: the with/without comparisons.

use super::FilmSettings;
use super::writer::{Frame, run_bounds};
use crate::compare::{CompareStyle, side_by_side};
use crate::encode::{AnimationWriter, OutputKind, save_png};
use crate::error::RenderError;
use crate::offscreen::Renderer;
use crate::scene::SceneView;
use drape::Model;
use std::path::{Path, PathBuf};

/// One side of a comparison: a model, its recorded frames and its label.
pub type Side<'a> = (&'a Model, &'a [Frame], &'a str);

/// Renders two runs next to each other into `path` (`.png`, `.gif` or
/// `.mp4`). Each side is `settings.size`; the file is two sides wide plus a
/// gap, and a label band taller (see [`CompareStyle`]). Both sides share one
/// camera, framed on both runs, so they can be compared; the shorter run
/// holds its last frame. A `.png` shows `settings.frame` (default the last).
pub fn write_comparison(path: &Path, a: Side, b: Side, settings: &FilmSettings, progress: &mut dyn FnMut(usize, usize)) -> Result<PathBuf, RenderError> {
    let kind = OutputKind::from_path(path)?;
    let n = a.1.len().max(b.1.len());
    if a.1.is_empty() || b.1.is_empty() {
        return Err(RenderError::write(path, "both runs need at least one frame"));
    }
    let indices: Vec<usize> = match (kind, settings.frame) {
        (OutputKind::Png, Some(k)) if k >= n => return Err(RenderError::FrameIndex { index: k, frames: n }),
        (OutputKind::Png, Some(k)) => vec![k],
        (OutputKind::Png, None) => vec![n - 1],
        _ => (0..n).collect(),
    };
    let (w, h) = settings.size;
    let mut r = Renderer::new_offscreen(w, h, settings.msaa)?;
    let stage = run_bounds(a.0, a.1).union(&run_bounds(b.0, b.1));
    let camera = settings.camera.resolve(&stage, w as f32 / h as f32);
    let style = CompareStyle::default();
    let (cw, ch) = style.size((w, h), (w, h));
    let mut anim = match kind {
        OutputKind::Png => None,
        _ => Some(AnimationWriter::create_with(path, cw, ch, &settings.encoder)?),
    };
    let mut draw = |side: &Side, i: usize| {
        let f = &side.1[i.min(side.1.len() - 1)];
        let mut scene = SceneView::of_model(side.0, &f.positions, f.time, camera);
        scene.options = settings.options.clone();
        scene.stage = Some(stage);
        r.render(&scene)
    };
    for (done, &i) in indices.iter().enumerate() {
        let (left, right) = (draw(&a, i)?, draw(&b, i)?);
        let img = side_by_side(&left, &right, [a.2, b.2], &style);
        match anim.as_mut() {
            Some(w) => w.push(&img)?,
            None => save_png(path, &img)?,
        }
        progress(done + 1, indices.len());
    }
    if let Some(w) = anim {
        w.finish()?;
    }
    Ok(path.to_path_buf())
}
