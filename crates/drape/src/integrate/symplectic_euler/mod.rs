//! Symplectic (semi-implicit) Euler, fused: v' = v + a(x, v)·dt,
//! x' = x + v'·dt, each vertex advanced and its contacts resolved as soon as
//! its force is known, in one parallel pass over the cloth ([`sink`]).

mod sink;

use super::{Advanced, Registration, Step, TimeStepper};
use crate::forces::{ForceLayout, Forces, Inputs};
use crate::guard::Checked;
use crate::model::Model;
use crate::state::State;
use glam::Vec3;
use sink::AdvanceSink;

pub(super) const REGISTRATION: Registration = Registration { name: "symplectic-euler", aliases: &["semi-implicit-euler"], implicit: false, build: |m, _| Box::new(SymplecticEuler::new(m)) };

#[derive(Debug, Clone)]
struct SymplecticEuler {
    forces: Forces,
    /// The new velocities, swapped into the state.
    v_next: Vec<Vec3>,
}

impl SymplecticEuler {
    fn new(model: &Model) -> Self {
        SymplecticEuler { forces: Forces::new(model), v_next: vec![Vec3::ZERO; model.vertex_count()] }
    }
}

impl TimeStepper for SymplecticEuler {
    /// The new state is written into `start` and the spare velocity buffer,
    /// then swapped in, so `start` ends up holding the start-of-step
    /// positions without a copy. On the way the pass checks that every new
    /// value is finite and, given a stretch limit, every spring of the
    /// start-of-step positions.
    fn advance(&mut self, step: &Step, state: &mut State, start: &mut Vec<Vec3>) -> Advanced {
        let n = state.positions.len();
        start.resize(n, Vec3::ZERO);
        self.v_next.resize(n, Vec3::ZERO);
        let at = Inputs { x: &state.positions, v: &state.velocities, inv_mass: step.inv_mass, stretch2: step.max_stretch.map(|m| m * m) };
        let sink = AdvanceSink { dt: step.dt, inv_mass: step.inv_mass, contacts: step.contacts };
        let tally = self.forces.run(step.model, at, &sink, start, &mut self.v_next);
        std::mem::swap(&mut state.positions, start);
        std::mem::swap(&mut state.velocities, &mut self.v_next);
        Advanced { contacts: Some(tally.contacts), checked: Some(Checked { non_finite: tally.non_finite, overstretched_at_start: tally.overstretched }), ..Advanced::default() }
    }
    fn layout(&self) -> &ForceLayout {
        self.forces.layout()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Random cuts of a grid cloth into 1 … 4 bands, bands of a single row
    /// included, give exactly the gather's forces, and the fused step with a
    /// sphere gives the bits and contact statistics of one band.
    #[test]
    fn any_cut_gives_the_same_bits() {
        use crate::collide::{Collider, ContactQuery, Pose, Response, Shape};
        use crate::forces::{ForceLayout, Forces, Inputs};
        use crate::*;
        let spec = ClothSpec::grid(GridSpec::new(1.0, 0.9, 37, 23)).with_pins(vec![PinSpec::fixed(PinSelector::Corners(vec![Corner::I0J0]))]);
        let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.1, -0.2, 0.0)), Response::Friction(0.4), "collider[0]").unwrap();
        let model = ModelBuilder::new().cloth(spec).collider(ball).build().unwrap();
        let n = model.vertex_count();
        let mut r = crate::testing::Xorshift32::new(0x2545_f491);
        let mut rnd = move || r.next_u32();
        let x: Vec<Vec3> = model.rest_positions.iter().map(|p| *p + 0.002 * Vec3::new(rnd() as f32, rnd() as f32, rnd() as f32) / u32::MAX as f32).collect();
        let v: Vec<Vec3> = (0..n).map(|i| Vec3::new((i % 5) as f32, -60.0, 0.0)).collect();
        let at = Inputs { x: &x, v: &v, inv_mass: &model.inv_mass, stretch2: None };
        let mut gather = vec![Vec3::ZERO; n];
        Forces::with_layout(ForceLayout::gather_only(&model)).compute(&model, at, &mut gather);
        let dt = 1e-3;
        let contacts = ContactQuery::new(&model, &Control::NONE, 0.0, dt as f64, 4);
        let sink = AdvanceSink { dt, inv_mass: &model.inv_mass, contacts: contacts.as_ref() };
        let fused = |forces: &mut Forces| {
            let (mut xo, mut vo) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
            let tally = forces.run(&model, Inputs { stretch2: Some(100.0), ..at }, &sink, &mut xo, &mut vo);
            (xo, vo, tally)
        };
        let one_band = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| fused(&mut Forces::new(&model)));
        assert!(one_band.2.contacts.contacts > 20, "the step should hit the ball: {:?}", one_band.2.contacts);
        let ny = 23;
        for bands in 1..=4usize {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(bands).build().unwrap();
            pool.install(|| {
                for trial in 0..25 {
                    let mut starts = vec![0];
                    while starts.len() < bands {
                        let s = 1 + rnd() as usize % (ny - 1);
                        if !starts.contains(&s) {
                            starts.push(s);
                        }
                    }
                    starts.sort_unstable();
                    starts.push(ny);
                    let mut forces = Forces::new(&model);
                    forces.cut_bands(ny, &starts);
                    let mut f = vec![Vec3::ZERO; n];
                    forces.compute(&model, at, &mut f);
                    assert!(f.iter().zip(&gather).all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits)), "cut {starts:?}: forces differ from the gather's");
                    forces.cut_bands(ny, &starts);
                    let got = fused(&mut forces);
                    assert_eq!(got, one_band, "cut {starts:?} (trial {trial}): the fused step differs from one band's");
                }
            });
        }
    }

    /// The fused step over a mesh cloth in blocks (the spring gathers, the
    /// block sphere response) gives the bits of the gather vertex by vertex
    /// followed by the per-vertex response, on 1 and 2 threads.
    #[test]
    fn mesh_cloth_blocks_give_the_bits_of_the_vertex_by_vertex_step() {
        use crate::collide::{Collider, ContactQuery, Pose, Response, Shape};
        use crate::forces::{ForceLayout, Forces, Inputs};
        use crate::*;
        let grid = ModelBuilder::new().cloth(ClothSpec::grid(GridSpec::new(1.0, 0.9, 37, 23))).build().unwrap();
        let mesh = ClothSpec::mesh(grid.rest_positions.clone(), grid.triangles.clone()).with_pins(vec![PinSpec::fixed(PinSelector::Vertices(vec![0, 36]))]);
        let ball = Collider::fixed("ball", Shape::Sphere { radius: 0.3 }, Pose::at(Vec3::new(0.1, -0.2, 0.0)), Response::Friction(0.4), "collider[0]").unwrap();
        let floor = Collider::fixed("floor", Shape::Plane, Pose::at(Vec3::new(0.0, -0.15, 0.0)), Response::Slide, "collider[1]").unwrap();
        let model = ModelBuilder::new().cloth(mesh).collider(ball).collider(floor).build().unwrap();
        let n = model.vertex_count();
        let x: Vec<Vec3> = model.rest_positions.iter().enumerate().map(|(i, p)| *p + Vec3::new(0.0, -0.001 * (i % 7) as f32, 0.0)).collect();
        let v: Vec<Vec3> = (0..n).map(|i| Vec3::new((i % 5) as f32 - 2.0, -200.0, 0.0)).collect();
        let at = Inputs { x: &x, v: &v, inv_mass: &model.inv_mass, stretch2: Some(100.0) };
        let dt = 1e-3;
        let contacts = ContactQuery::new(&model, &Control::NONE, 0.0, dt as f64, 4);
        let sink = AdvanceSink { dt, inv_mass: &model.inv_mass, contacts: contacts.as_ref() };
        let fused = |layout: ForceLayout| {
            let (mut xo, mut vo) = (vec![Vec3::ZERO; n], vec![Vec3::ZERO; n]);
            let tally = Forces::with_layout(layout).run(&model, at, &sink, &mut xo, &mut vo);
            (xo.iter().chain(&vo).flat_map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>(), tally)
        };
        let want = fused(ForceLayout::gather_only(&model));
        assert!(want.1.contacts.contacts > 100, "the step should hit the ball and the floor: {:?}", want.1.contacts);
        for threads in [1, 2] {
            let got = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(|| fused(ForceLayout::new(&model)));
            assert_eq!(got, want, "{threads} threads");
        }
    }
}
