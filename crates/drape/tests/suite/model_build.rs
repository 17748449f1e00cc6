//! Building models: masses, stiffness rules, validation errors.

use drape::SpringKind;
use drape::*;

#[test]
fn lumped_masses_add_up_to_the_scene_mass() {
    let mut spec = ClothSpec::grid(GridSpec::new(1.3, 0.7, 13, 9));
    spec.mass = MassSpec::Total(0.37);
    let m = ModelBuilder::new().cloth(spec).build().unwrap();
    assert!((m.total_mass() - 0.37).abs() < 1e-5, "{}", m.total_mass());

    let mut spec = ClothSpec::grid(GridSpec::new(2.0, 1.5, 7, 11));
    spec.mass = MassSpec::AreaDensity(0.25);
    let m = ModelBuilder::new().cloth(spec).build().unwrap();
    assert!((m.total_mass() - 0.25 * 3.0).abs() < 1e-5, "{}", m.total_mass());
    // Corner vertices of a grid touch one or two triangles, interior ones six.
    assert!(m.mass()[0] < m.mass()[7 + 1]);
}

#[test]
fn mesh_cloth_masses_follow_triangle_areas() {
    // A right triangle of area 0.5 and an equilateral one, sharing no vertex.
    let s3 = 3f32.sqrt();
    let positions = vec![
        Vec3::ZERO, Vec3::X, Vec3::Y,
        Vec3::new(5.0, 0.0, 0.0), Vec3::new(6.0, 0.0, 0.0), Vec3::new(5.5, s3 / 2.0, 0.0),
    ];
    let mut spec = ClothSpec::mesh(positions, vec![[0, 1, 2], [3, 4, 5]]);
    spec.mass = MassSpec::AreaDensity(2.0);
    let m = ModelBuilder::new().cloth(spec).build().unwrap();
    let total = 2.0 * (0.5 + s3 / 4.0);
    assert!((m.total_mass() - total).abs() < 1e-5);
    assert!((m.mass()[0] - 2.0 * 0.5 / 3.0).abs() < 1e-6);
    assert_eq!(m.springs().count(SpringKind::Bend), 0);
}

/// Hangs a curtain (whole top row pinned) under gravity with heavy drag until
/// it is static, and returns the mean vertical strain of the curtain.
fn hanging_strain(nx: u32, ny: u32, stiffness: Stiffness, shear: Stiffness) -> f32 {
    let mut grid = GridSpec::new(1.0, 1.0, nx, ny);
    grid.origin = Vec3::new(-0.5, 0.0, 0.0);
    grid.v = Vec3::NEG_Y;
    let mut spec = ClothSpec::grid(grid);
    spec.mass = MassSpec::AreaDensity(0.2);
    spec.stiffness = StiffnessSet { structural: stiffness, shear, bend: stiffness };
    let top: Vec<[u32; 2]> = (0..nx).map(|i| [i, 0]).collect();
    spec.pins = vec![PinSpec::fixed(PinSelector::GridCoords(top))];
    let model = ModelBuilder::new()
        .forces(ForceParams { drag: 40.0, ..ForceParams::default() })
        .cloth(spec)
        .build()
        .unwrap();
    let mut s = State::new(&model);
    let mut sol = Solver::new(&model, SolverSettings::default());
    let dt = 2.5e-4 * 16.0 / nx.max(ny) as f32;
    while s.time < 0.6 {
        sol.step(&model, &mut s, &Control::NONE, dt).unwrap();
    }
    assert!(s.kinetic_energy(&model) < 1e-8, "not settled: KE {}", s.kinetic_energy(&model));
    // Mean drop of the bottom row, relative to the rest height.
    let bottom = (ny - 1) * nx;
    let drop: f32 = (0..nx).map(|i| -1.0 - s.positions[(bottom + i) as usize].y).sum::<f32>() / nx as f32;
    drop
}

/// The material (modulus) stiffness keeps the stretch the same when the
/// resolution changes.
#[test]
fn modulus_stiffness_stretch_is_resolution_independent() {
    let y = Stiffness::Modulus(200.0);
    let coarse = hanging_strain(16, 16, y, y);
    let fine = hanging_strain(64, 64, y, y);
    assert!(coarse > 1e-3, "the cloth should stretch measurably ({coarse})");
    assert!((fine / coarse - 1.0).abs() < 0.05, "16² {coarse} vs 64² {fine}");
}

/// On non-square cells the modulus rule keeps structural and bend springs
/// consistent, where one k for every spring does not. (Shear diagonals of
/// non-square cells are anisotropic under either rule, so they are left out.)
#[test]
fn modulus_stiffness_handles_non_square_cells() {
    // Same 48 rows, so only the cell shape differs: 48 columns (square
    // cells) against 16 columns (cells three times wider than tall).
    let (y, none) = (Stiffness::Modulus(200.0), Stiffness::PerSpring(0.0));
    let square = hanging_strain(48, 48, y, none);
    let wide_cells = hanging_strain(16, 48, y, none);
    assert!((wide_cells / square - 1.0).abs() < 0.05, "48² {square} vs 16×48 {wide_cells}");
    let k = Stiffness::PerSpring(100.0);
    let square = hanging_strain(48, 48, k, none);
    let wide_cells = hanging_strain(16, 48, k, none);
    assert!((wide_cells / square - 1.0).abs() > 0.5, "per-spring k: 48² {square} vs 16×48 {wide_cells}");
}

#[test]
fn invalid_descriptions_name_the_field() {
    let bad = |spec: ClothSpec| ModelBuilder::new().cloth(spec).build().unwrap_err();
    let mut s = ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4));
    s.mass = MassSpec::Total(-1.0);
    let e = bad(s);
    assert_eq!(e.field(), "cloth[0].mass");
    assert!(e.to_string().contains("expected") || e.to_string().contains("positive"), "{e}");

    let e = bad(ClothSpec::grid(GridSpec::new(1.0, 1.0, 1, 4)));
    assert_eq!(e.field(), "cloth[0].grid.nx");

    let e = bad(ClothSpec::grid(GridSpec::new(f32::NAN, 1.0, 4, 4)));
    assert_eq!(e.field(), "cloth[0].grid.width");

    let e = bad(ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4)).with_pins(vec![PinSpec::fixed(PinSelector::Vertices(vec![16]))]));
    assert_eq!(e.field(), "cloth[0].pin[0].vertices");
    assert!(e.to_string().contains("out of range"), "{e}");

    let e = bad(ClothSpec::mesh(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![]));
    assert!(e.to_string().contains("no triangles"), "{e}");
    let e = bad(ClothSpec::mesh(vec![Vec3::ZERO, Vec3::X, Vec3::new(0.0, f32::INFINITY, 0.0)], vec![[0, 1, 2]]));
    assert!(e.to_string().contains("non-finite"), "{e}");

    let e = ModelBuilder::new()
        .forces(ForceParams { drag: -1.0, ..ForceParams::default() })
        .cloth(ClothSpec::grid(GridSpec::new(1.0, 1.0, 4, 4)))
        .build()
        .unwrap_err();
    assert_eq!(e.field(), "forces.drag");
}
