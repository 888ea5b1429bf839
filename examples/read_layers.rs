//! Render layers through the library: renders the physically based seed scene with every
//! layer, writes them into one multi-layer OpenEXR file (the beauty as `R`, `G`, `B`, each
//! layer as `NAME.R`/`.G`/`.B`, `depth.Y`), reads the file back, and prints each layer's mean
//! — and that the five light layers add up to the image.
//!
//! ```text
//! cargo run --release --example read_layers -- [OUT]
//! ```
//!
//! `OUT` is the EXR file (default `read_layers.exr`).

use caustic::film::{LayerKind, LayerPixels};
use caustic::io::image::{read_exr_layers, write_layers};
use caustic::io::scene::toml as scene_toml;
use caustic::render::RenderOptions;
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "read_layers.exr".into()),
    );

    let builtin = caustic::scenes::find("seed-spheres-pbr").expect("a built-in scene");
    let mut scene = scene_toml::parse(builtin.source, Path::new(builtin.name))?;
    scene.camera.width = 160;
    scene.camera.height = 120;
    // What `--layers all` and `[render] layers = "all"` ask for; the progressive integrator
    // (the scene's) renders them.
    scene.settings.layers = LayerKind::from_names(["all"])?;

    let rendered = RenderOptions::new().passes(8).render(&scene)?;
    write_layers(&rendered.image(), &rendered.layers(), &[], &out, 0.0)?;

    let read = read_exr_layers(&out)?;
    let mean = |values: &mut dyn Iterator<Item = f32>, count: usize| {
        values.map(f64::from).sum::<f64>() / count as f64
    };
    let pixels = read.image.pixels.len();
    let image_mean = [0, 1, 2].map(|c| mean(&mut read.image.pixels.iter().map(|p| p[c]), pixels));
    println!("{}: {} layers", out.display(), read.layers.len());
    println!("  {:<9} {}", "image", show(&image_mean));
    let mut light = [0.0; 3];
    for layer in &read.layers {
        let means: Vec<f64> = match &layer.pixels {
            LayerPixels::Rgb(p) => (0..3)
                .map(|c| mean(&mut p.iter().map(|p| p[c]), pixels))
                .collect(),
            LayerPixels::Y(v) => vec![mean(&mut v.iter().copied(), pixels)],
        };
        let channels = layer.pixels.channel_suffixes().join("");
        println!("  {:<9} {} ({channels})", layer.name, show(&means));
        if LayerKind::from_name(&layer.name).is_some_and(LayerKind::is_light) {
            for (sum, m) in light.iter_mut().zip(&means) {
                *sum += m;
            }
        }
    }
    println!("  light layers summed: {}", show(&light));
    let off = light
        .iter()
        .zip(&image_mean)
        .map(|(l, i)| (l - i).abs() / i.abs().max(1e-12))
        .fold(0.0, f64::max);
    if off > 1e-5 {
        return Err(format!("the light layers miss the image by {off:e} of its mean").into());
    }
    Ok(())
}

/// Means as a message shows them.
fn show(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:.5}"))
        .collect::<Vec<_>>()
        .join(" ")
}
