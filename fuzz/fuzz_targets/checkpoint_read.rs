//! Checkpoint bytes → checkpoint. A file on disk is untrusted: never a
//! panic, never an allocation the file's size does not pay for, and what
//! reads back writes back to the very same bytes (a version-2 file as the
//! current version, which reads back the same checkpoint). Each input is tried as a
//! whole file, and as a payload given a valid header and checksum, so that
//! mutations get past the checksum into the decoder.
#![no_main]

use drape_io::checkpoint::{Checkpoint, Fnv, MAGIC, VERSION};
use libfuzzer_sys::fuzz_target;

fn round_trip(bytes: &[u8]) {
    if let Ok(c) = Checkpoint::read(bytes) {
        let mut again = Vec::new();
        c.write(&mut again).expect("writing to memory");
        if bytes[8..12] == 2u32.to_le_bytes() {
            assert!(Checkpoint::read(&again).as_ref() == Ok(&c), "an upgraded checkpoint reads back the same");
        } else {
            assert!(again == bytes, "a checkpoint that reads back writes back the same bytes");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    round_trip(data);
    let mut framed = MAGIC.to_vec();
    framed.extend_from_slice(&VERSION.to_le_bytes());
    framed.extend_from_slice(&(data.len() as u64).to_le_bytes());
    framed.extend_from_slice(data);
    let mut h = Fnv::new();
    h.write(data);
    framed.extend_from_slice(&h.finish().to_le_bytes());
    round_trip(&framed);
});
