//! Reading the text files drape takes as input (scenes, meshes), with errors
//! that say what the file is when it is not text: a folder, a device, or a
//! binary file (with the line and column of its first byte that is not UTF-8).

use std::io;
use std::path::Path;

/// Reads a whole UTF-8 text file. A folder, anything that is not a regular
/// file, and bytes that are not UTF-8 give an `io::Error` whose message says
/// so (for bytes: where the first one is).
pub fn read_text(path: &Path) -> io::Result<String> {
    let meta = std::fs::metadata(path)?;
    if meta.is_dir() {
        return Err(io::Error::new(io::ErrorKind::IsADirectory, "it is a folder, not a file"));
    }
    if !meta.is_file() {
        return Err(io::Error::new(io::ErrorKind::InvalidInput, "it is not a regular file (a device, a pipe or a socket)"));
    }
    let bytes = std::fs::read(path)?;
    String::from_utf8(bytes).map_err(|e| not_utf8(e.as_bytes(), e.utf8_error().valid_up_to()))
}

/// The error for bytes that are valid UTF-8 up to `valid`.
fn not_utf8(bytes: &[u8], valid: usize) -> io::Error {
    // The prefix is valid UTF-8 by definition of `valid_up_to`.
    let before = std::str::from_utf8(&bytes[..valid]).unwrap_or_default();
    let line = before.matches('\n').count() + 1;
    let column = before[before.rfind('\n').map_or(0, |i| i + 1)..].chars().count() + 1;
    let byte = bytes.get(valid).copied().unwrap_or_default();
    io::Error::new(
        io::ErrorKind::InvalidData,
        format!("not UTF-8 text: byte 0x{byte:02x} at line {line}, column {column} is not valid (a binary file?)"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folders_devices_and_binary_files_are_named_as_such() {
        let dir = std::env::temp_dir().join(format!("drape-io-text-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        assert_eq!(read_text(&dir).unwrap_err().to_string(), "it is a folder, not a file");
        if Path::new("/dev/null").exists() {
            assert!(read_text(Path::new("/dev/null")).unwrap_err().to_string().contains("not a regular file"));
        }
        let bin = dir.join("b.bin");
        std::fs::write(&bin, b"ab\ncd\xffe").unwrap();
        let e = read_text(&bin).unwrap_err();
        assert_eq!(e.to_string(), "not UTF-8 text: byte 0xff at line 2, column 3 is not valid (a binary file?)");
        std::fs::write(&bin, "é\n").unwrap();
        assert_eq!(read_text(&bin).unwrap(), "é\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
