//! The output folder of one run: creates it, checks that it can be written,
//! writes files atomically, and removes what the run wrote if it fails.

use crate::error::ExportError;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// The output folder of one run and the files written into it so far.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    /// Folders this run created, outermost first.
    created_dirs: Vec<PathBuf>,
    /// Files this run wrote (renamed into place), in order.
    written: Vec<PathBuf>,
}

impl OutputDir {
    /// Creates `dir` (and missing parents) and checks that a file can be
    /// created in it, before any frame is simulated. On failure nothing is
    /// left behind.
    pub fn prepare(dir: &Path) -> Result<OutputDir, ExportError> {
        let mut missing: Vec<PathBuf> = dir.ancestors().filter(|a| !a.as_os_str().is_empty() && !a.exists()).map(Path::to_path_buf).collect();
        missing.reverse();
        let mut out = OutputDir { dir: dir.to_path_buf(), created_dirs: Vec::new(), written: Vec::new() };
        for d in missing {
            if let Err(e) = fs::create_dir(&d) {
                out.abort();
                return Err(ExportError::io(dir, "cannot create the output folder", e));
            }
            out.created_dirs.push(d);
        }
        if !dir.is_dir() {
            out.abort();
            let e = io::Error::new(io::ErrorKind::NotADirectory, "it exists and is not a folder");
            return Err(ExportError::io(dir, "cannot use as the output folder", e));
        }
        let probe = dir.join(format!(".drape-write-test-{}", std::process::id()));
        let result = File::create(&probe).and_then(|mut f| f.write_all(b"drape"));
        let _ = fs::remove_file(&probe);
        if let Err(e) = result {
            out.abort();
            return Err(ExportError::io(dir, "cannot write into the output folder", e));
        }
        Ok(out)
    }

    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Files written so far.
    pub fn written(&self) -> &[PathBuf] {
        &self.written
    }

    /// Writes `name` in the folder: the content goes to a temporary file in the
    /// same folder, which is flushed to disk and renamed, so the file is either
    /// absent, its previous version, or complete.
    pub fn write(&mut self, name: &str, content: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>) -> Result<PathBuf, ExportError> {
        let target = self.dir.join(name);
        let temp = self.dir.join(format!(".{name}.{}.tmp", std::process::id()));
        let result = (|| {
            let mut w = BufWriter::new(File::create(&temp)?);
            content(&mut w)?;
            let file = w.into_inner().map_err(|e| e.into_error())?;
            file.sync_all()?;
            fs::rename(&temp, &target)
        })();
        if let Err(e) = result {
            let _ = fs::remove_file(&temp);
            return Err(ExportError::io(&target, "cannot write", e));
        }
        self.written.push(target.clone());
        Ok(target)
    }

    /// Removes the temporary files (`.NAME.PID.tmp`) that a drape process
    /// killed mid-write left behind; those of processes still running are
    /// kept. Returns how many were removed. Only where `/proc` tells which
    /// processes run (Linux); elsewhere nothing is removed.
    pub fn remove_stale_temporaries(&self) -> usize {
        if !Path::new("/proc/self").exists() {
            return 0;
        }
        let Ok(entries) = fs::read_dir(&self.dir) else { return 0 };
        let mut removed = 0;
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            let Some(pid) = temporary_pid(&name) else { continue };
            if !Path::new(&format!("/proc/{pid}")).exists() && fs::remove_file(e.path()).is_ok() {
                removed += 1;
            }
        }
        removed
    }

    /// Removes `name` from the folder if it is there (a file an earlier run
    /// left, which this run must not be mistaken for).
    pub fn remove_earlier(&self, name: &str) -> Result<(), ExportError> {
        let path = self.dir.join(name);
        match fs::remove_file(&path) {
            Err(e) if e.kind() != io::ErrorKind::NotFound => Err(ExportError::io(&path, "cannot remove", e)),
            _ => Ok(()),
        }
    }

    /// Removes every file this run wrote, then the folders it created if they
    /// are empty. Returns how many files were removed.
    pub fn abort(&mut self) -> usize {
        let mut removed = 0;
        for f in self.written.drain(..).rev() {
            if fs::remove_file(&f).is_ok() {
                removed += 1;
            }
        }
        for d in self.created_dirs.drain(..).rev() {
            // Fails, and keeps the folder, if something else was put in it.
            let _ = fs::remove_dir(&d);
        }
        removed
    }
}

/// The process id in the name of one of [`OutputDir::write`]'s temporary files.
fn temporary_pid(name: &str) -> Option<u32> {
    let stem = name.strip_prefix('.')?.strip_suffix(".tmp")?;
    stem.rsplit_once('.')?.1.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporaries_of_dead_processes_are_removed_and_others_kept() {
        assert_eq!(temporary_pid(".frame_0003.obj.4242.tmp"), Some(4242));
        assert_eq!(temporary_pid("frame_0003.obj"), None);
        assert_eq!(temporary_pid(".hidden.tmp"), None);
        let dir = scratch("stale");
        let out = OutputDir::prepare(&dir).unwrap();
        // A pid above the kernel's maximum (2^22) is never running.
        let dead = dir.join(".frame_0001.obj.99999999.tmp");
        let alive = dir.join(format!(".frame_0002.obj.{}.tmp", std::process::id()));
        for f in [&dead, &alive, &dir.join("frame_0000.obj")] {
            fs::write(f, b"x").unwrap();
        }
        if Path::new("/proc/self").exists() {
            assert_eq!(out.remove_stale_temporaries(), 1);
            assert!(!dead.exists() && alive.exists());
        }
        out.remove_earlier("frame_0000.obj").unwrap();
        out.remove_earlier("frame_0000.obj").unwrap();
        assert!(!dir.join("frame_0000.obj").exists());
        fs::remove_dir_all(&dir).unwrap();
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("drape-io-test-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn abort_removes_written_files_and_created_folders() {
        let root = scratch("abort");
        let dir = root.join("a/b");
        let mut out = OutputDir::prepare(&dir).unwrap();
        assert!(dir.is_dir());
        out.write("x.txt", |w| w.write_all(b"hello")).unwrap();
        assert_eq!(fs::read(dir.join("x.txt")).unwrap(), b"hello");
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "no temporary file is left");
        assert_eq!(out.abort(), 1);
        assert!(!root.exists(), "folders created by the run are removed");
    }

    #[test]
    fn a_failed_write_leaves_neither_the_file_nor_a_temporary() {
        let dir = scratch("fail");
        let mut out = OutputDir::prepare(&dir).unwrap();
        let e = out.write("y.txt", |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("disk full"))
        });
        assert!(e.unwrap_err().to_string().contains("disk full"));
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        out.abort();
    }

    #[test]
    fn a_folder_under_a_regular_file_is_refused_and_nothing_is_created() {
        let root = scratch("file");
        fs::create_dir_all(&root).unwrap();
        let file = root.join("plain");
        fs::write(&file, b"x").unwrap();
        let e = OutputDir::prepare(&file.join("sub/deeper")).unwrap_err().to_string();
        assert!(e.contains("cannot create the output folder"), "{e}");
        let e = OutputDir::prepare(&file).unwrap_err().to_string();
        assert!(e.contains("not a folder"), "{e}");
        assert_eq!(fs::read_dir(&root).unwrap().count(), 1);
        fs::remove_dir_all(&root).unwrap();
    }
}
