use super::*;

fn sample() -> Checkpoint {
    let p = vec![Vec3::new(0.1, -2.0, 3.5), Vec3::new(f32::MIN_POSITIVE, 0.0, -0.0)];
    Checkpoint {
        drape_version: "0.1.0".into(),
        source: SceneSource { name: "s".into(), label: "s.toml".into(), text: "[[cloth]]\nmesh = \"m.obj\"\n".into(), files: vec![("m.obj".into(), "v 0 0 0\n".into())] },
        model_fingerprint: 0x0123_4567_89ab_cdef,
        run: RunSettings { frames: 100, format: Format::Glb, checkpoint_every: 10, check_intersections: true },
        frame: 50,
        state: State { positions: p.clone(), velocities: vec![Vec3::X, Vec3::new(1e-30, 5.0, -7.0)], time: 50.0 / 30.0, step: 4000 },
        kept_frames: vec![p.clone(), p],
        totals: Some(RunTotals {
            max_strain: 0.25,
            max_contacts: 7,
            max_penetration: 3.5e-3,
            max_still_inside: 0,
            max_marble_pairs: 12,
            max_intersections: 3,
            max_intersections_frame: 41,
            max_crossings: 2,
            max_crossings_frame: 44,
            solve: drape::SolveStats { steps: 400, iterations: 12_345, max_iterations: 61, max_residual: 9.5e-4, unconverged: 1, contacts: 33 },
            guaranteed: drape::contact::GuaranteeStats {
                pushed_pairs: 5,
                pushed_triangles: 6,
                rounds: 3,
                limited: 8,
                unsaved: 2,
                first_unsaved: Some(drape::contact::Unsaved::Collider { vertex: 1, collider: 0 }),
            },
            first_unsaved_time: 0.7,
            maxima_from: 4,
            counted_from: 10,
        }),
    }
}

/// Bytes of the run totals in the current version: the seven of version 2
/// (five of 4 bytes, two of 8), then two of 8, five of 4 and one of 8 (the
/// solves), five of 4, 1 + 4 + 4 and 8 (guaranteed contact), two of 4.
const TOTALS_BYTES: usize = 36 + 16 + 28 + 20 + 9 + 8 + 8;

fn bytes(c: &Checkpoint) -> Vec<u8> {
    let mut b = Vec::new();
    c.write(&mut b).unwrap();
    b
}

#[test]
fn a_checkpoint_reads_back_bit_for_bit() {
    let c = sample();
    let b = bytes(&c);
    assert_eq!(&b[..8], MAGIC);
    assert_eq!(u32::from_le_bytes(b[8..12].try_into().unwrap()), VERSION);
    assert_eq!(u64::from_le_bytes(b[12..20].try_into().unwrap()) as usize, b.len() - 28, "header, payload, checksum");
    let back = Checkpoint::read(&b).unwrap();
    assert_eq!(back, c);
    // -0.0 == 0.0 in `PartialEq`: compare bits too.
    assert_eq!(back.state.positions[1].z.to_bits(), (-0.0f32).to_bits());
}

#[test]
fn every_truncation_is_an_error() {
    let b = bytes(&sample());
    for n in 0..b.len() {
        let e = Checkpoint::read(&b[..n]).unwrap_err();
        assert!(matches!(e, CheckpointError::NotACheckpoint | CheckpointError::Truncated { .. }), "{n} bytes: {e}");
    }
    let mut longer = b.clone();
    longer.push(0);
    assert_eq!(Checkpoint::read(&longer).unwrap_err(), CheckpointError::Invalid("1 bytes follow the checksum".into()));
}

#[test]
fn every_flipped_byte_is_an_error() {
    let b = bytes(&sample());
    for i in 0..b.len() {
        let mut c = b.clone();
        c[i] ^= 0x20;
        assert!(Checkpoint::read(&c).is_err(), "byte {i} flipped");
    }
    let mut c = b.clone();
    let last = c.len() - 9;
    c[last] ^= 1;
    assert_eq!(Checkpoint::read(&c).unwrap_err(), CheckpointError::Corrupt);
}

#[test]
fn other_versions_and_other_files_are_named() {
    let mut b = bytes(&sample());
    b[8..12].copy_from_slice(&(VERSION + 1).to_le_bytes());
    let e = Checkpoint::read(&b).unwrap_err();
    assert_eq!(e, CheckpointError::Version { found: VERSION + 1 });
    assert!(e.to_string().starts_with(&format!("checkpoint format version {}, but this drape (", VERSION + 1)), "{e}");
    assert!(e.to_string().contains(&format!("reads versions 1 to {VERSION}")), "{e}");
    assert_eq!(Checkpoint::read(b"v 0 0 0\nf 1 2 3\n").unwrap_err(), CheckpointError::NotACheckpoint);
}

#[test]
fn a_corrupt_count_is_refused_without_allocating_it() {
    // A valid checksum over a payload whose vertex count claims 2^60 vertices.
    let mut e = Encoder::new(Vec::new());
    for s in ["0.1.0", "s", "s.toml", ""] {
        e.str(s).unwrap();
    }
    e.u64(0).unwrap();
    e.u64(0).unwrap();
    e.bytes(&[100, 0, 0, 0, 0, 10, 0, 0, 0, 0, 0, 0, 0, 0]).unwrap();
    e.f64(0.0).unwrap();
    e.u64(0).unwrap();
    e.u64(1 << 60).unwrap();
    let (len, sum) = (e.len, e.hash.finish());
    let mut b = MAGIC.to_vec();
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&len.to_le_bytes());
    b.extend_from_slice(&e_bytes(e));
    b.extend_from_slice(&sum.to_le_bytes());
    assert_eq!(Checkpoint::read(&b).unwrap_err(), CheckpointError::Truncated { what: "the state" });
}

fn e_bytes(e: Encoder<Vec<u8>>) -> Vec<u8> {
    e.into_inner()
}

/// Found by the `checkpoint_read` fuzz target (artifact
/// `crash-1619d0716cc92d0624f16c03d1822b78b2675402`): a flag byte of 255 was
/// read as `true` and written back as 1, so the file did not survive a
/// read-write round trip. Flags are 0 or 1, anything else is invalid.
#[test]
fn fuzz_checkpoint_read_flag_byte_other_than_0_or_1_is_invalid() {
    let c = sample();
    let b = bytes(&c);
    // The flag is the byte before the 4-byte frame index that precedes time,
    // step and count, the state, the kept frames and the run totals.
    let n = c.state.positions.len();
    let tail = 4 + 8 + 8 + 8 + 24 * n + 8 + 12 * n * c.kept_frames.len() + TOTALS_BYTES + 8;
    let at = b.len() - tail - 1;
    assert_eq!(b[at], 1, "the flag of the sample is set");
    let mut payload = b[20..b.len() - 8].to_vec();
    payload[at - 20] = 255;
    let mut framed = b[..20].to_vec();
    framed.extend_from_slice(&payload);
    let mut h = Fnv::new();
    h.write(&payload);
    framed.extend_from_slice(&h.finish().to_le_bytes());
    assert_eq!(Checkpoint::read(&framed).unwrap_err(), CheckpointError::Invalid("the self-intersection flag is 255, not 0 or 1".into()));
}

/// The payload of `b` under a header of `version` with `cut` bytes fewer
/// at its end, checksummed again.
fn relabelled(b: &[u8], version: u32, cut: usize) -> Vec<u8> {
    let payload = &b[20..b.len() - 8 - cut];
    let mut out = MAGIC.to_vec();
    out.extend_from_slice(&version.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let mut h = Fnv::new();
    h.write(payload);
    out.extend_from_slice(&h.finish().to_le_bytes());
    out
}

/// A checkpoint without run totals (what drape wrote before they existed) is
/// version 1, reads back with none, and writes back to the same bytes; one
/// with them is the current version and all its totals survive the trip; a
/// version 2 file has the first seven only, and the rest count from its frame.
#[test]
fn version_1_has_no_run_totals_version_2_some_and_version_3_all() {
    let mut old = sample();
    old.totals = None;
    let b = bytes(&old);
    assert_eq!(u32::from_le_bytes(b[8..12].try_into().unwrap()), 1);
    let back = Checkpoint::read(&b).unwrap();
    assert_eq!(back, old);
    assert_eq!(bytes(&back), b);
    let new = sample();
    let b3 = bytes(&new);
    assert_eq!(u32::from_le_bytes(b3[8..12].try_into().unwrap()), VERSION);
    assert_eq!(b3.len(), b.len() + TOTALS_BYTES);
    assert_eq!(Checkpoint::read(&b3).unwrap().totals, new.totals);
    let v2 = Checkpoint::read(&relabelled(&b3, 2, TOTALS_BYTES - 36)).unwrap().totals.unwrap();
    let t = new.totals.unwrap();
    let kept = RunTotals { counted_from: new.frame, ..RunTotals::default() };
    assert_eq!(
        v2,
        RunTotals {
            max_strain: t.max_strain,
            max_contacts: t.max_contacts,
            max_penetration: t.max_penetration,
            max_marble_pairs: t.max_marble_pairs,
            max_intersections: t.max_intersections,
            max_intersections_frame: t.max_intersections_frame,
            ..kept
        }
    );
    // A version-1 payload under a version-2 header lacks the totals.
    assert_eq!(Checkpoint::read(&relabelled(&b, 2, 0)).unwrap_err(), CheckpointError::Truncated { what: "the run totals" });
}

/// An unmet condition of an unknown kind, or totals counted from past the
/// checkpoint's frame, are refused.
#[test]
fn run_totals_of_an_unknown_kind_or_from_a_later_frame_are_refused() {
    let c = sample();
    let b = bytes(&c);
    // The kind byte lies before two u32, an f64 and the two u32 at the end.
    let mut bad = b.clone();
    let at = b.len() - 8 - 8 - 8 - 8 - 1;
    assert_eq!(bad[at], 2, "the sample's kind: a vertex and a collider");
    bad[at] = 7;
    let e = Checkpoint::read(&relabelled(&bad, VERSION, 0)).unwrap_err();
    assert_eq!(e, CheckpointError::Invalid("the run totals name an unmet condition of kind 7, not 0, 1 or 2".into()));
    // No condition, but vertices: it would not write back the same bytes.
    bad[at] = 0;
    let e = Checkpoint::read(&relabelled(&bad, VERSION, 0)).unwrap_err();
    assert_eq!(e, CheckpointError::Invalid("the run totals name no unmet condition but vertices 1 and 0".into()));
    for (maxima_from, counted_from) in [(0, c.frame + 1), (11, 10)] {
        let mut late = c.clone();
        late.totals = late.totals.map(|t| RunTotals { maxima_from, counted_from, ..t });
        assert!(matches!(Checkpoint::read(&bytes(&late)).unwrap_err(), CheckpointError::Invalid(ref m) if m.contains("past each other or the checkpoint's frame")), "{maxima_from} {counted_from}");
    }
}

#[test]
fn non_finite_run_totals_are_refused() {
    for (strain, depth, residual, time) in [(f32::NAN, 0.0, 0.0, 0.0), (0.1, f32::INFINITY, 0.0, 0.0), (0.1, -1e-3, 0.0, 0.0), (0.1, 0.0, f32::NAN, 0.0), (0.1, 0.0, 0.0, f64::INFINITY)] {
        let mut c = sample();
        c.totals = c.totals.map(|t| RunTotals { max_strain: strain, max_penetration: depth, solve: drape::SolveStats { max_residual: residual, ..t.solve }, first_unsaved_time: time, ..t });
        let e = Checkpoint::read(&bytes(&c)).unwrap_err();
        assert!(matches!(e, CheckpointError::Invalid(ref m) if m.starts_with("the run totals")), "{strain} {depth} {residual} {time}: {e}");
    }
}

#[test]
fn a_checkpoint_is_due_every_so_many_frames_and_at_the_last() {
    let run = RunSettings { frames: 50, format: Format::Obj, checkpoint_every: 20, check_intersections: false };
    let due: Vec<u32> = (1..=50).filter(|&f| run.checkpoint_due(f)).collect();
    assert_eq!(due, [20, 40, 50]);
    assert!(!(1..=50).any(|f| RunSettings { checkpoint_every: 0, ..run }.checkpoint_due(f)), "never without an interval");
}
