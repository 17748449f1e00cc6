//! Films of a short simulated run: frame counts, frame selection, comparisons, bad input.

use crate::common;

use common::renderer;
use drape::{Solver, SolverSettings, State};
use drape_render::RenderError;
use drape_render::compare::CompareStyle;
use drape_render::film::{FilmSettings, FilmWriter, Frame, write_comparison, write_film};
use image::AnimationDecoder;
use std::path::PathBuf;

/// Five frames (the initial state and four at 30 fps) of a small cloth falling onto the ball.
fn run() -> (drape::Model, Vec<Frame>) {
    let model = drape_render::demo::drape_on_sphere(10);
    let mut state = State::new(&model);
    let mut solver = Solver::new(&model, SolverSettings::default());
    let mut frames = vec![Frame { time: 0.0, positions: state.positions.clone() }];
    for _ in 0..4 {
        solver.frame(&model, &mut state, &drape::Control::NONE, drape::Clock::new(1.0 / 30.0, 40)).unwrap();
        frames.push(Frame { time: state.time, positions: state.positions.clone() });
    }
    (model, frames)
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("drape-film-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn small() -> FilmSettings {
    FilmSettings { size: (64, 48), ..FilmSettings::default() }
}

#[test]
fn a_gif_film_has_one_frame_per_recorded_frame() {
    if renderer(8, 8).is_none() {
        return;
    }
    let (model, frames) = run();
    let d = dir("gif");
    let path = d.join("run.gif");
    let mut calls = Vec::new();
    write_film(&path, &model, &frames, &small(), &mut |i, n| calls.push((i, n))).unwrap();
    assert_eq!(calls.last(), Some(&(5, 5)));
    let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap())).unwrap();
    let decoded = dec.into_frames().collect_frames().unwrap();
    assert_eq!(decoded.len(), 5);
    assert!(decoded.iter().all(|f| f.buffer().dimensions() == (64, 48)));
    // The cloth falls: the first and last pictures differ.
    assert_ne!(decoded[0].buffer(), decoded[4].buffer());
}

#[test]
fn a_png_film_shows_the_chosen_frame_and_refuses_one_past_the_end() {
    if renderer(8, 8).is_none() {
        return;
    }
    let (model, frames) = run();
    let d = dir("png");
    let first = d.join("first.png");
    let last = d.join("last.png");
    write_film(&first, &model, &frames, &FilmSettings { frame: Some(0), ..small() }, &mut |_, _| {}).unwrap();
    write_film(&last, &model, &frames, &small(), &mut |_, _| {}).unwrap();
    let (a, b) = (image::open(&first).unwrap().to_rgba8(), image::open(&last).unwrap().to_rgba8());
    assert_eq!(a.dimensions(), (64, 48));
    assert_ne!(a, b, "frame 0 and the last frame are different moments");
    let past = d.join("past.png");
    let e = write_film(&past, &model, &frames, &FilmSettings { frame: Some(9), ..small() }, &mut |_, _| {}).unwrap_err();
    assert_eq!(e.to_string(), "frame 9 is past the end: the run has 5 frames (0 to 4)");
    assert!(!past.exists());
    // Streaming: the frame index can only be checked at the end, with the same error.
    let mut w = FilmWriter::create(&past, &FilmSettings { frame: Some(5), ..small() }, None).unwrap();
    for f in &frames {
        w.push(&model, f.time, &f.positions).unwrap();
    }
    assert!(matches!(w.finish(&model), Err(RenderError::FrameIndex { index: 5, frames: 5 })));
    assert!(!past.exists());
}

#[test]
fn bad_film_requests_are_refused_before_anything_is_written() {
    let (model, frames) = run();
    let d = dir("bad");
    let e = write_film(&d.join("run.webm"), &model, &frames, &small(), &mut |_, _| {}).unwrap_err();
    assert!(matches!(e, RenderError::UnknownExtension { .. }), "{e}");
    let e = write_film(&d.join("run.gif"), &model, &frames, &FilmSettings { size: (0, 48), ..small() }, &mut |_, _| {}).unwrap_err();
    assert!(matches!(e, RenderError::Size { .. }), "{e}");
    if renderer(8, 8).is_some() {
        let mut w = FilmWriter::create(&d.join("x.gif"), &small(), None).unwrap();
        let e = w.push(&model, 0.0, &frames[0].positions[1..]).unwrap_err();
        assert!(e.to_string().contains("frame 0 has 99 positions for a model of 100 vertices"), "{e}");
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0);
}

#[test]
fn a_comparison_puts_both_runs_under_their_labels() {
    if renderer(8, 8).is_none() {
        return;
    }
    let (model, frames) = run();
    let d = dir("cmp");
    let path = d.join("cmp.png");
    // The same run against its first frame held still: the right side is the initial state.
    write_comparison(&path, (&model, &frames, "falling"), (&model, &frames[..1], "held"), &small(), &mut |_, _| {}).unwrap();
    let img = image::open(&path).unwrap().to_rgba8();
    let style = CompareStyle::default();
    assert_eq!(img.dimensions(), (64 * 2 + style.gap, 48 + style.band()));
    let half = |x0: u32| image::imageops::crop_imm(&img, x0, style.band(), 64, 48).to_image();
    assert_ne!(half(0), half(64 + style.gap), "the last frame differs from the initial state");
    let gif = d.join("cmp.gif");
    write_comparison(&gif, (&model, &frames, "a"), (&model, &frames[..2], "b"), &small(), &mut |_, _| {}).unwrap();
    let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(std::fs::File::open(&gif).unwrap())).unwrap();
    assert_eq!(dec.into_frames().count(), 5, "as long as the longer run");
}
