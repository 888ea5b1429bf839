//! Renders a scene file (or a built-in scene) to an image, as `caustic render` does.
//!
//! ```text
//! cargo run --release --example render_scene -- [SCENE] [OUT]
//! ```
//!
//! `SCENE` is a caustic TOML file, a Mitsuba 3 XML file or the name of a built-in scene
//! (default `seed-spheres`); `OUT` the image, its format picked by its extension (default
//! `render_scene.png`).

use caustic::io::scene::{load_scene, toml as scene_toml};
use caustic::progress::Progress;
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "seed-spheres".into());
    let out = PathBuf::from(args.next().unwrap_or_else(|| "render_scene.png".into()));

    // A file if there is one of that name, else a built-in scene; errors name the file, line,
    // column and field.
    let scene = match caustic::scenes::find(&name) {
        Some(builtin) if !Path::new(&name).exists() => {
            scene_toml::parse(builtin.source, Path::new(builtin.name))?
        }
        _ => load_scene(Path::new(&name))?,
    };

    // Renders on rayon's global pool (one thread per core); `Progress::terminal()` would show
    // a bar per phase.
    let rendered = caustic::render::render(&scene, &Progress::hidden());
    caustic::io::image::write_image(&rendered.image, &out, 0.0)?;

    let stats = &rendered.stats;
    println!(
        "{}: {}x{}, {} photons stored of {} emitted, {:.0} ms",
        out.display(),
        stats.width,
        stats.height,
        stats.photons_stored,
        stats.photons_emitted,
        stats.times.total_ms
    );
    Ok(())
}
