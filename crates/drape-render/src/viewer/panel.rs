//! The viewer's egui panel: rates and counts, play controls, and the toggles.

use super::simulation::{Controls, FrameStats};
use drape::collide::Response;

/// What the panel shows and remembers between frames.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelState {
    pub playing: bool,
    pub wireframe: bool,
    /// Solver steps per second of wall-clock time, over the last second.
    pub steps_per_second: f64,
    /// Frames drawn per second of wall-clock time.
    pub frames_per_second: f64,
    pub last: FrameStats,
    /// The last simulation error (the simulation pauses on it).
    pub error: Option<String>,
    /// Friction coefficient offered when "friction" is chosen (dimensionless).
    pub mu: f32,
    pub adapter: String,
}

/// What the user asked for in the panel this frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PanelAction {
    TogglePlay,
    Step,
    Reset,
    Controls(Controls),
}

/// The panel's choice of collider response.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    Scene,
    Stick,
    Slide,
    Friction,
}

fn choice(r: Option<Response>) -> Choice {
    match r {
        None => Choice::Scene,
        Some(Response::Stick) => Choice::Stick,
        Some(Response::Slide) => Choice::Slide,
        Some(Response::Friction(_)) => Choice::Friction,
    }
}

/// Draws the panel; returns the actions chosen.
pub fn show(ctx: &egui::Context, s: &mut PanelState, controls: Controls) -> Vec<PanelAction> {
    let mut actions = Vec::new();
    egui::Window::new("drape").default_pos([8.0, 8.0]).resizable(false).show(ctx, |ui| {
        ui.style_mut().override_text_style = Some(egui::TextStyle::Small);
        ui.monospace(format!("t {:.3} s · {:.0} steps/s · {:.1} fps", s.last.time, s.steps_per_second, s.frames_per_second));
        ui.monospace(format!("contacts {} · marble overlaps {}", s.last.contacts, s.last.marble_overlaps));
        if let Some(e) = &s.error {
            ui.colored_label(egui::Color32::from_rgb(200, 40, 40), e);
        }
        ui.separator();
        ui.horizontal(|ui| {
            if ui.button(if s.playing { "Pause" } else { "Play" }).clicked() {
                actions.push(PanelAction::TogglePlay);
            }
            if ui.button("Step").clicked() {
                actions.push(PanelAction::Step);
            }
            if ui.button("Reset").clicked() {
                actions.push(PanelAction::Reset);
            }
        });
        ui.checkbox(&mut s.wireframe, "wireframe (W)");
        let mut c = controls;
        ui.checkbox(&mut c.self_collision, "cloth–cloth collisions");
        let mut pick = choice(c.response);
        ui.horizontal(|ui| {
            ui.label("response");
            ui.radio_value(&mut pick, Choice::Scene, "scene's");
            ui.radio_value(&mut pick, Choice::Stick, "stick");
            ui.radio_value(&mut pick, Choice::Slide, "slide");
            ui.radio_value(&mut pick, Choice::Friction, "friction");
        });
        if pick == Choice::Friction {
            ui.add(egui::Slider::new(&mut s.mu, 0.01..=2.0).text("μ"));
        }
        c.response = match pick {
            Choice::Scene => None,
            Choice::Stick => Some(Response::Stick),
            Choice::Slide => Some(Response::Slide),
            Choice::Friction => Some(Response::Friction(s.mu)),
        };
        if c != controls {
            actions.push(PanelAction::Controls(c));
        }
        ui.separator();
        ui.small("drag cloth: pull · drag: orbit · right: pan · wheel: zoom");
        ui.small("space play · S step · R reset · W wire · F frame");
        ui.small(&s.adapter);
    });
    actions
}
