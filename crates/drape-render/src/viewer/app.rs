//! The winit application: window events, the frame loop, the screenshot.

use super::ViewerOptions;
use super::input::{Drag, Mouse};
use super::orbit::Orbit;
use super::panel::{self, PanelAction, PanelState};
use super::simulation::Simulation;
use super::window::{Drawn, WindowGpu};
use crate::encode::save_png;
use crate::error::RenderError;
use crate::scene::{Bounds, Camera};
use glam::Vec2;
use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

pub fn run(sim: Box<dyn Simulation>, options: ViewerOptions) -> Result<(), RenderError> {
    let event_loop = EventLoop::new().map_err(|e| {
        RenderError::Window(format!("cannot open a window ({e}); is a display available (DISPLAY or WAYLAND_DISPLAY)? Without one, run under `xvfb-run` (Debian package `xvfb`)"))
    })?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App::new(sim, options);
    event_loop.run_app(&mut app).map_err(|e| RenderError::Window(e.to_string()))?;
    match app.failure {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Live {
    gpu: WindowGpu,
    egui_state: egui_winit::State,
}

struct App {
    sim: Box<dyn Simulation>,
    options: ViewerOptions,
    live: Option<Live>,
    egui: egui::Context,
    orbit: Option<Orbit>,
    stage: Bounds,
    mouse: Mouse,
    panel: PanelState,
    frames_drawn: u32,
    /// (when, solver steps) of recent frames, for the rates.
    recent: VecDeque<(Instant, u32)>,
    failure: Option<RenderError>,
}

impl App {
    fn new(sim: Box<dyn Simulation>, options: ViewerOptions) -> App {
        let panel = PanelState {
            playing: options.play || options.screenshot.is_some(),
            wireframe: options.render.wireframe,
            steps_per_second: 0.0,
            frames_per_second: 0.0,
            last: Default::default(),
            error: None,
            mu: 0.5,
            adapter: String::new(),
        };
        let mut stage = Bounds::EMPTY;
        {
            let s = sim.scene();
            stage = stage.union(&s.bounds());
        }
        App { sim, options, live: None, egui: egui::Context::default(), orbit: None, stage, mouse: Mouse::new(), panel, frames_drawn: 0, recent: VecDeque::new(), failure: None }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: RenderError) {
        self.failure = Some(e);
        event_loop.exit();
    }

    fn frame_camera(&mut self, size: (u32, u32)) {
        let aspect = size.0 as f32 / size.1.max(1) as f32;
        let cam: Camera = self.options.camera.resolve(&self.stage, aspect);
        self.orbit = Some(Orbit::from_camera(&cam));
    }

    fn advance(&mut self) {
        match self.sim.advance() {
            Ok(stats) => {
                self.panel.last = stats;
                self.recent.push_back((Instant::now(), stats.steps));
                let s = self.sim.scene();
                let mut b = Bounds::EMPTY;
                b.include_points(s.positions);
                self.stage = self.stage.union(&b);
            }
            Err(e) => {
                self.panel.error = Some(e);
                self.panel.playing = false;
            }
        }
    }

    fn update_rates(&mut self) {
        let now = Instant::now();
        while self.recent.front().is_some_and(|(t, _)| now.duration_since(*t) > Duration::from_secs(1)) {
            self.recent.pop_front();
        }
        if let (Some((first, _)), Some((last, _))) = (self.recent.front(), self.recent.back()) {
            let span = last.duration_since(*first).as_secs_f64();
            if span > 0.0 {
                let steps: u32 = self.recent.iter().skip(1).map(|(_, s)| s).sum();
                self.panel.steps_per_second = steps as f64 / span;
                self.panel.frames_per_second = (self.recent.len() - 1) as f64 / span;
            }
        }
    }

    fn apply(&mut self, action: PanelAction) {
        match action {
            PanelAction::TogglePlay => self.panel.playing = !self.panel.playing,
            PanelAction::Step => {
                self.panel.playing = false;
                self.advance();
            }
            PanelAction::Reset => {
                self.sim.reset();
                self.panel.error = None;
                self.panel.last = Default::default();
            }
            PanelAction::Controls(c) => {
                if let Err(e) = self.sim.set_controls(c) {
                    self.panel.error = Some(e);
                }
            }
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        if self.panel.playing {
            self.advance();
        }
        self.update_rates();
        let (Some(live), Some(orbit)) = (self.live.as_mut(), self.orbit) else { return };
        let raw = live.egui_state.take_egui_input(&live.gpu.window);
        let controls = self.sim.controls();
        let mut actions = Vec::new();
        let out = self.egui.run_pass(raw, |ctx| actions = panel::show(ctx, &mut self.panel, controls));
        live.egui_state.handle_platform_output(&live.gpu.window, out.platform_output.clone());
        for a in actions {
            self.apply(a);
        }
        let mut scene = self.sim.scene();
        scene.camera = orbit.camera();
        scene.options = self.options.render.clone();
        scene.options.wireframe = self.panel.wireframe;
        scene.stage = Some(self.stage);
        let shot = self.options.screenshot.clone().filter(|s| self.frames_drawn + 1 >= s.frames);
        let Some(live) = self.live.as_mut() else { return };
        match live.gpu.draw(&scene, out, &self.egui, shot.is_some()) {
            Ok(Drawn::Shown(picture)) => {
                self.frames_drawn += 1;
                if let (Some(s), Some(img)) = (shot, picture) {
                    if let Err(e) = save_png(&s.path, &img) {
                        self.failure = Some(e);
                    }
                    event_loop.exit();
                }
            }
            Ok(Drawn::Skipped) => {}
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, key: &Key) {
        match key {
            Key::Named(NamedKey::Space) => self.apply(PanelAction::TogglePlay),
            Key::Named(NamedKey::ArrowRight) => self.apply(PanelAction::Step),
            Key::Named(NamedKey::Escape) => event_loop.exit(),
            Key::Character(c) => match c.to_ascii_lowercase().as_str() {
                "s" | "." => self.apply(PanelAction::Step),
                "r" => self.apply(PanelAction::Reset),
                "w" => self.panel.wireframe = !self.panel.wireframe,
                "f" => {
                    if let Some(l) = &self.live {
                        let size = l.gpu.size();
                        self.options.camera = crate::scene::CameraSpec::Auto;
                        self.frame_camera(size);
                    }
                }
                "q" => event_loop.exit(),
                _ => {}
            },
            _ => {}
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.live.is_some() {
            return;
        }
        let (w, h) = self.options.size;
        let attrs = Window::default_attributes().with_title(self.options.title.clone()).with_inner_size(winit::dpi::LogicalSize::new(w, h));
        let window = match event_loop.create_window(attrs) {
            Ok(w) => Arc::new(w),
            Err(e) => return self.fail(event_loop, RenderError::Window(format!("cannot open a window: {e}"))),
        };
        let gpu = match WindowGpu::new(window.clone(), self.options.msaa) {
            Ok(g) => g,
            Err(e) => return self.fail(event_loop, e),
        };
        self.panel.adapter = gpu.gpu.adapter_name();
        let egui_state = egui_winit::State::new(
            self.egui.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            window.theme(),
            Some(gpu.max_texture_side()),
        );
        let size = gpu.size();
        self.live = Some(Live { gpu, egui_state });
        self.frame_camera(size);
        window.request_redraw();
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(live) = self.live.as_mut() else { return };
        let consumed = live.egui_state.on_window_event(&live.gpu.window, &event).consumed;
        let size = live.gpu.size();
        match &event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(s) => live.gpu.resize(s.width, s.height),
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            WindowEvent::CursorMoved { position, .. } => {
                let to = Vec2::new(position.x as f32, position.y as f32);
                if let Some(orbit) = self.orbit.as_mut() {
                    self.mouse.moved(to, orbit, size, self.sim.as_mut());
                }
            }
            WindowEvent::MouseInput { state, button, .. } => match (state, button) {
                (ElementState::Pressed, _) if consumed || self.egui.egui_wants_pointer_input() => {}
                (ElementState::Pressed, MouseButton::Left) => {
                    if let Some(orbit) = &self.orbit {
                        self.mouse.press_left(orbit, size, self.sim.as_mut());
                    }
                }
                (ElementState::Pressed, MouseButton::Right | MouseButton::Middle) => self.mouse.press_pan(),
                (ElementState::Released, _) => self.mouse.release(self.sim.as_mut()),
                _ => {}
            },
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
                if let Some(o) = self.orbit.as_mut() {
                    o.zoom(steps);
                }
            }
            // Keys wait while a vertex is held, so a reset cannot pull the cloth out of the hand.
            WindowEvent::KeyboardInput { event, .. } if !consumed && event.state == ElementState::Pressed && !matches!(self.mouse.drag, Drag::Pull { .. }) => {
                let key = event.logical_key.clone();
                self.key(event_loop, &key);
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(l) = &self.live {
            l.gpu.window.request_redraw();
        }
    }
}
