//! `drape init NAME [PATH]`: writes a built-in scene as an editable file.

use crate::Failure;
use anyhow::{anyhow, bail};
use drape_io::OutputDir;
use drape_io::builtin;
use std::io::Write;
use std::path::{Path, PathBuf};

pub fn init(name: &str, path: Option<PathBuf>, force: bool) -> Result<(), Failure> {
    let scene = builtin::find(name)
        .ok_or_else(|| Failure::Input(anyhow!("unknown built-in scene `{name}` (built-in scenes: {})", builtin::names())))?;
    let file_name = format!("{name}.toml");
    let target = match path {
        None => PathBuf::from(&file_name),
        Some(p) if p.is_dir() => p.join(&file_name),
        Some(p) => p,
    };
    let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("."));
    let toml_name = target.file_name().ok_or_else(|| Failure::Input(anyhow!("{}: not a file name", target.display())))?.to_string_lossy().into_owned();
    // Every file first checked, then written: no half-initialised scene.
    let mut files: Vec<(PathBuf, &str)> = vec![(PathBuf::from(&toml_name), scene.text)];
    files.extend(scene.files.iter().map(|(p, t)| (PathBuf::from(p), *t)));
    if let Some((p, _)) = files.iter().find(|(p, _)| !force && dir.join(p).exists()) {
        return Err(Failure::Input(anyhow!("{}: already exists (use --force to overwrite)", dir.join(p).display())));
    }
    let result = (|| -> anyhow::Result<()> {
        let mut written = Vec::new();
        for (rel, text) in &files {
            let full = dir.join(rel);
            let sub = full.parent().map(Path::to_path_buf).unwrap_or_else(|| dir.clone());
            let mut out = OutputDir::prepare(&sub)?;
            let fname = full.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            if let Err(e) = out.write(&fname, |w| w.write_all(text.as_bytes())) {
                out.abort();
                for mut o in written {
                    OutputDir::abort(&mut o);
                }
                bail!(e);
            }
            written.push(out);
        }
        Ok(())
    })();
    result.map_err(Failure::Input)?;
    println!("wrote {}", target.display());
    Ok(())
}
