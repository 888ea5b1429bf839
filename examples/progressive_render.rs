//! A progressive render watched pass by pass: [`RenderOptions::render_with`] calls back after
//! every pass with the mean so far and its error estimate, and the render stops by itself
//! once the estimate reaches a target ([`RenderOptions::until`]), or after a pass count at
//! the most.
//!
//! ```text
//! cargo run --release --example progressive_render -- [TARGET] [OUT]
//! ```
//!
//! `TARGET` is the relative error to stop at (default `0.1`); `OUT` the image (default
//! `progressive_render.exr`). The scene is the physically based seed scene at 160 × 120.
//! Prints one line a pass, then why the render stopped.

use caustic::integrator::passes::StopReason;
use caustic::io::scene::toml as scene_toml;
use caustic::render::RenderOptions;
use std::path::{Path, PathBuf};

/// The most passes it renders, if the target is not reached before.
const MAX_PASSES: u32 = 256;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let target: f64 = match args.next() {
        Some(t) => t.parse().map_err(|e| format!("TARGET {t:?}: {e}"))?,
        None => 0.1,
    };
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "progressive_render.exr".into()),
    );

    let builtin = caustic::scenes::find("seed-spheres-pbr").expect("a built-in scene");
    let mut scene = scene_toml::parse(builtin.source, Path::new(builtin.name))?;
    scene.camera.width = 160;
    scene.camera.height = 120;

    // `until` stops at the target, trusted from `min_passes` on (the estimate comes from the
    // spread of the passes, which a few passes tell poorly); `passes` bounds the run.
    let rendered = RenderOptions::new()
        .until(target)
        .min_passes(8)
        .passes(MAX_PASSES)
        .render_with(&scene, |update| {
            let error = update
                .error_estimate
                .map_or("-".to_string(), |e| format!("{:.2} %", 100.0 * e));
            println!(
                "pass {:>3}: {:>6.1} ms, radius {}, error estimate {error}",
                update.range.end,
                update.pass_ms,
                update
                    .pass
                    .radius
                    .map_or("-".to_string(), |r| format!("{r:.4}")),
            );
        })?;

    caustic::io::image::write_image(&rendered.image(), &out, 0.0)?;
    let why = match rendered.stop() {
        StopReason::ErrorTarget => format!("reached the target {:.2} %", 100.0 * target),
        StopReason::Completed => format!("ran all {MAX_PASSES} passes"),
        StopReason::Time => "ran out of time".to_string(),
        StopReason::Interrupted => "was interrupted".to_string(),
    };
    println!(
        "{}: {} passes, error estimate {:.2} %: {why}",
        out.display(),
        rendered.passes(),
        100.0 * rendered.error_estimate().unwrap_or(f64::NAN),
    );
    Ok(())
}
