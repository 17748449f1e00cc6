//! The quick stretch test of the blow-up guard (grid cloths in the stencil's
//! layout, other springs one by one) answers exactly as the spring-by-spring
//! search: its oracle.

use drape::*;

#[test]
fn the_quick_stretch_test_agrees_with_the_spring_by_spring_search() {
    // A stencil grid, a grid too small for the stencil, and a second stencil grid.
    let mut small = GridSpec::new(0.3, 0.3, 4, 4);
    small.origin = Vec3::new(2.0, 0.0, 0.0);
    let mut other = GridSpec::new(0.5, 0.8, 9, 13);
    other.origin = Vec3::new(-2.0, 0.0, 0.0);
    let model = ModelBuilder::new()
        .cloth(ClothSpec::grid(GridSpec::new(1.0, 0.7, 21, 17)))
        .cloth(ClothSpec::grid(small))
        .cloth(ClothSpec::grid(other))
        .build()
        .unwrap();
    assert_eq!(drape::testing::stencil_count(&model), 2, "two cloths take the stencil's path");
    let limit = 1.5;
    let n = model.vertex_count();
    let mut seed = 0x2545_f491_u64;
    let mut next = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 33) as usize
    };
    let (mut over, mut fine) = (0, 0);
    for trial in 0..400 {
        let mut x = model.rest_positions().to_vec();
        // Every vertex nudged a little; a few moved far, sometimes to NaN or infinity.
        for (i, p) in x.iter_mut().enumerate() {
            *p += Vec3::splat(((i * 7 + trial) % 11) as f32 * 1e-4);
        }
        for _ in 0..(trial % 3) {
            let v = next() % n;
            let d = [0.01, 0.03, 0.05, 0.2][next() % 4];
            // Along one axis (stretching one family of springs most) or all three.
            x[v] += [Vec3::X, Vec3::Y, Vec3::Z, Vec3::new(1.0, -1.0, 0.5)][next() % 4] * d;
        }
        if trial % 37 == 0 {
            x[next() % n].y = [f32::NAN, f32::INFINITY][trial % 2];
        }
        let quick = drape::testing::any_overstretched(&model, &x, limit);
        let exact = drape::testing::first_overstretched(&model, &x, limit).is_some();
        assert_eq!(quick, exact, "trial {trial}");
        if exact { over += 1 } else { fine += 1 }
    }
    assert!(over > 50 && fine > 50, "both answers tried: {over} overstretched, {fine} not");
}
