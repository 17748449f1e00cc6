//! What the mouse is doing: orbiting, panning or pulling a vertex.

use super::orbit::Orbit;
use super::pick::{pick_vertex, ray_plane};
use super::simulation::{Grab, Simulation};
use glam::{Vec2, Vec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Drag {
    None,
    Orbit,
    Pan,
    /// Pulling `vertex` within the plane through `anchor` facing the camera.
    Pull { vertex: u32, anchor: Vec3 },
}

pub struct Mouse {
    pub position: Vec2,
    pub drag: Drag,
}

impl Mouse {
    pub fn new() -> Mouse {
        Mouse { position: Vec2::ZERO, drag: Drag::None }
    }

    /// Left button down: grab the cloth under the cursor, or orbit.
    pub fn press_left(&mut self, orbit: &Orbit, size: (u32, u32), sim: &mut dyn Simulation) {
        let cam = orbit.camera();
        let (o, d) = cam.ray(self.position, size.0, size.1);
        let scene = sim.scene();
        let hit = pick_vertex(o, d, scene.positions, scene.triangles);
        drop(scene);
        self.drag = match hit {
            Some((vertex, point)) if sim.can_grab(vertex) => {
                sim.set_grab(Some(Grab { vertex, target: point }));
                Drag::Pull { vertex, anchor: point }
            }
            _ => Drag::Orbit,
        };
    }

    pub fn press_pan(&mut self) {
        self.drag = Drag::Pan;
    }

    pub fn release(&mut self, sim: &mut dyn Simulation) {
        if matches!(self.drag, Drag::Pull { .. }) {
            sim.set_grab(None);
        }
        self.drag = Drag::None;
    }

    /// The cursor moved to `to` (physical pixels).
    pub fn moved(&mut self, to: Vec2, orbit: &mut Orbit, size: (u32, u32), sim: &mut dyn Simulation) {
        let delta = to - self.position;
        self.position = to;
        match self.drag {
            Drag::None => {}
            Drag::Orbit => orbit.rotate(delta),
            Drag::Pan => orbit.pan(delta, size.1 as f32),
            Drag::Pull { vertex, anchor } => {
                let cam = orbit.camera();
                let (o, d) = cam.ray(to, size.0, size.1);
                let facing = (cam.eye - cam.target).normalize_or_zero();
                if let Some(target) = ray_plane(o, d, anchor, facing) {
                    sim.set_grab(Some(Grab { vertex, target }));
                }
            }
        }
    }
}
