//! `drape`: runs cloth scenes and writes animation caches.
//!
//! Exit codes: 0 success, 2 bad input (arguments, scene, mesh, output
//! folder, checkpoint, a run past the disk or memory guard rails), 1 a
//! simulation that failed (the blow-up guard stopped it) or output that could
//! not be written mid-run (in both failure cases the files the run wrote are
//! removed), 130 a run interrupted by SIGINT or SIGTERM (its frames so far
//! and a checkpoint are kept; `drape resume DIR` continues it).

mod budget;
#[cfg(feature = "render")]
mod camera;
mod check;
mod init;
mod interrupt;
#[cfg(feature = "render")]
mod picture;
mod profile_report;
mod progress;
#[cfg(feature = "render")]
mod render;
#[cfg(feature = "render")]
mod render_progress;
mod report;
mod resume;
mod run;
#[cfg(feature = "render")]
mod run_film;
mod session;
mod torus;
#[cfg(feature = "render")]
mod view;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Mass-spring cloth simulator: runs a scene file (or a built-in scene) and
/// writes the animation as OBJ or PLY frames or one GLB.
#[derive(Parser)]
#[command(name = "drape", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate a scene and write its frames.
    ///
    /// Frame 0 is the initial state; frames 1..=N follow at the scene's
    /// frame rate, each computed in `substeps` solver steps. Progress goes to
    /// stderr (a bar on a terminal, plain lines otherwise), a summary to
    /// stdout. Nothing is written unless the scene is valid and the output
    /// folder writable; if the simulation blows up, the files already written
    /// are removed and the exit code is 1.
    Run(run::RunArgs),
    /// Continue a run from the checkpoint in its output folder.
    ///
    /// The checkpoint (DIR/checkpoint.drape, written by `drape run
    /// --checkpoint-every N` and by an interrupted run) holds the scene and
    /// the full simulation state, so nothing else is needed; the frames
    /// written are bit-identical to those of a run that was never stopped.
    /// Exit codes as for `run`.
    Resume(resume::ResumeArgs),
    #[cfg(feature = "render")]
    /// Render a scene's run into a picture (.png), an animation (.gif) or a
    /// video (.mp4, through ffmpeg), or two scenes side by side (--compare).
    ///
    /// Needs a Vulkan driver; without a GPU, Mesa's software one works
    /// (Debian/Ubuntu: apt-get install mesa-vulkan-drivers).
    Render(render::RenderArgs),
    #[cfg(feature = "render")]
    /// Open a window on the scene's live simulation: drag the cloth to pull
    /// it, drag elsewhere to orbit, right-drag to pan, wheel to zoom; space
    /// play/pause, S one frame, R reset, W wireframe, F frame, Q quit.
    View(view::ViewArgs),
    /// List the built-in scenes with a one-line description.
    Scenes,
    /// Write a built-in scene as an editable TOML file (and any mesh it uses).
    Init {
        /// Name of the built-in scene (see `drape scenes`).
        name: String,
        /// Where to write it: a file path, or an existing folder to write
        /// NAME.toml into. Default: NAME.toml in the current folder.
        path: Option<PathBuf>,
        /// Overwrite existing files.
        #[arg(long)]
        force: bool,
    },
    /// Inspect an OBJ mesh, or a scene's cloth as it starts: vertices,
    /// triangles, non-finite values, pairs of triangles (sharing no vertex)
    /// that intersect, and for a scene the cloth edges passing into a
    /// collider and vertices inside one. Exit code 1 when it finds any, 2
    /// when the file is unusable (a scene with guaranteed contact whose
    /// start crosses does not load: its first crossing is named).
    Check {
        /// An OBJ file, a scene file, or a built-in scene's name.
        file: String,
    },
    /// Write the torus mesh used by the mesh-drape scene.
    #[command(hide = true)]
    TorusObj(torus::TorusArgs),
}

/// How a command failed, which sets the exit code.
pub enum Failure {
    /// Bad arguments, scene, mesh or output folder: exit code 2.
    Input(anyhow::Error),
    /// The simulation (or writing its output) failed: exit code 1.
    Run(anyhow::Error),
    /// SIGINT or SIGTERM stopped the run after a checkpoint: exit code 130.
    Interrupted(String),
}

impl Failure {
    pub fn input(e: impl Into<anyhow::Error>) -> Failure {
        Failure::Input(e.into())
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run::run(args),
        Command::Resume(args) => resume::resume(args),
        #[cfg(feature = "render")]
        Command::Render(args) => render::render(args),
        #[cfg(feature = "render")]
        Command::View(args) => view::view(args),
        Command::Scenes => {
            for b in drape_io::builtin::BUILTINS {
                println!("{:<24} {}", b.name, b.description());
            }
            Ok(())
        }
        Command::Init { name, path, force } => init::init(&name, path, force),
        Command::Check { file } => check::check(&file),
        Command::TorusObj(args) => torus::torus_obj(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
        Err(Failure::Run(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
        Err(Failure::Interrupted(message)) => {
            eprintln!("{message}");
            ExitCode::from(interrupt::EXIT_INTERRUPTED)
        }
    }
}
