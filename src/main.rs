//! The `caustic` command line.

use anyhow::Context;
use caustic::io::{LoadError, LoadOptions, load_scene_with, scene_toml};
use caustic::progress::Progress;
use caustic::scene::Scene;
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "caustic",
    version,
    about = "Renders transparent objects and their caustics"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to an image.
    Render(RenderArgs),
    /// List the built-in scenes.
    Scenes,
    /// Render scenes repeatedly and print the median time of each phase.
    Bench(BenchArgs),
    /// Compare a rendered OpenEXR image with a reference one.
    Compare(CompareArgs),
}

#[derive(clap::Args)]
struct CompareArgs {
    /// The image to judge (.exr).
    image: PathBuf,
    /// The reference (.exr), of the same size.
    reference: PathBuf,
    /// Leave out the pixels that see glass or mirrors directly in this scene (as a particle
    /// tracer's reference cannot show them).
    #[arg(long)]
    scene: Option<String>,
    /// Reference luminance below which a pixel is left out of the per-pixel relative error
    /// (default: 1 % of the reference's 99th percentile).
    #[arg(long)]
    threshold: Option<f32>,
    /// Also compare the means over this pixel rectangle, `x0,y0,x1,y1` (x1 and y1 excluded),
    /// leaving out masked pixels: e.g. the region of a caustic.
    #[arg(long, value_delimiter = ',', value_name = "X0,Y0,X1,Y1")]
    region: Option<Vec<u32>>,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct BenchArgs {
    /// Scene files or built-in scene names (default: every built-in scene).
    scenes: Vec<String>,
    /// Measured runs per scene and thread count (after one warm-up run).
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Thread counts to measure, comma separated.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    threads: Vec<usize>,
    #[command(flatten)]
    overrides: Overrides,
    /// Print the results as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Settings that override a scene's own.
#[derive(clap::Args)]
struct Overrides {
    /// Image width in pixels (overrides the scene).
    #[arg(long)]
    width: Option<u32>,
    /// Image height in pixels (overrides the scene).
    #[arg(long)]
    height: Option<u32>,
    /// Samples per pixel (overrides the scene).
    #[arg(long)]
    spp: Option<u32>,
    /// Caustic photons emitted by all lights together (overrides the scene).
    #[arg(long)]
    photons: Option<u64>,
    /// Seed of every random choice (overrides the scene).
    #[arg(long)]
    seed: Option<u64>,
    /// Photons per caustic estimate, the k of the k-nearest search (overrides the scene).
    #[arg(long)]
    gather_count: Option<u32>,
    /// Largest caustic gather radius, world units (overrides the scene).
    #[arg(long)]
    gather_radius: Option<f32>,
    /// Physically based mode: use the global photon map for indirect light (overrides the
    /// scene).
    #[arg(long)]
    global_map: Option<bool>,
    /// Physically based mode: photons for the global map (overrides the scene).
    #[arg(long)]
    global_photons: Option<u64>,
    /// Physically based mode: final-gather rays per camera sample (overrides the scene).
    #[arg(long)]
    final_gather_rays: Option<u32>,
    /// The camera pass: `progressive`, `photon-mapping` or `whitted` (overrides the scene).
    #[arg(long, value_parser = ["progressive", "photon-mapping", "whitted"])]
    integrator: Option<String>,
    /// Progressive mode: caustic photons emitted per pass (overrides the scene).
    #[arg(long)]
    photons_per_pass: Option<u64>,
    /// Progressive mode: the first pass's caustic radius in world units (overrides the
    /// scene's, or the automatic choice).
    #[arg(long)]
    initial_radius: Option<f32>,
    /// Progressive mode: passes to render (overrides the scene).
    #[arg(long)]
    passes: Option<u32>,
    /// Progressive mode: take caustic paths from the caustic photon map (`false`: path tracing
    /// alone; overrides the scene).
    #[arg(long)]
    caustic_map: Option<bool>,
}

#[derive(clap::Args)]
struct RenderArgs {
    /// A scene file (caustic's .toml or Mitsuba 3 .xml), or the name of a built-in scene (see
    /// `caustic scenes`).
    scene: String,
    /// Output image; the extension picks the format: .png (sRGB, 8-bit), .exr or .pfm (linear,
    /// 32-bit float).
    #[arg(short, long, default_value = "out.png")]
    output: PathBuf,
    /// A parameter of a Mitsuba scene, `-D name=value` (as `mitsuba -D`): substituted for
    /// `$name`, overriding the scene's `<default>`. Repeatable.
    #[arg(short = 'D', value_name = "NAME=VALUE")]
    define: Vec<String>,
    #[command(flatten)]
    overrides: Overrides,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Exposure in stops applied before writing a PNG.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
    /// Print the statistics as one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

/// A failure and the exit code it maps to.
enum Failure {
    /// Bad input: exit code 2.
    Input(anyhow::Error),
    /// Something went wrong inside: exit code 1.
    Internal(anyhow::Error),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Bench(args) => bench(args),
        Command::Compare(args) => compare(args),
        Command::Scenes => {
            for s in caustic::scenes::BUILTIN {
                println!("{:<16} {}", s.name, s.summary);
            }
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
        Err(Failure::Internal(e)) => {
            eprintln!("internal error: {e:#}");
            ExitCode::from(1)
        }
    }
}

/// Loads a scene file or a built-in scene, printing the reader's warnings.
fn load(name: &str, options: &LoadOptions) -> Result<Scene, LoadError> {
    let load_scene = |path: &Path| {
        let loaded = load_scene_with(path, options)?;
        for w in &loaded.warnings {
            eprintln!("warning: {w}");
        }
        Ok(loaded.scene)
    };
    let path = Path::new(name);
    if path.exists() {
        return load_scene(path);
    }
    if let Some(builtin) = caustic::scenes::find(name) {
        let file = PathBuf::from(format!("<built-in {}>", builtin.name));
        return Ok(scene_toml::parse(builtin.source, &file)?);
    }
    if path.extension().is_some() {
        return load_scene(path);
    }
    Err(LoadError::NotFound(name.to_string()))
}

fn render(args: RenderArgs) -> Result<(), Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    // Check the output format and folder before spending time on the render.
    caustic::io::image::ImageFormat::from_path(&args.output).map_err(|e| input(e.into()))?;
    let folder = match args.output.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        return Err(input(anyhow::anyhow!(
            "{}: the output folder {} does not exist",
            args.output.display(),
            folder.display()
        )));
    }
    let mut options = LoadOptions::default();
    for d in &args.define {
        options.define(d).map_err(|e| input(anyhow::anyhow!(e)))?;
    }
    let mut scene = load(&args.scene, &options).map_err(|e| input(e.into()))?;
    args.overrides.apply(&mut scene)?;
    let threads = match args.threads {
        Some(0) => return Err(input(anyhow::anyhow!("--threads must be at least 1"))),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let pool = thread_pool(threads)?;
    let progress = if std::io::stderr().is_terminal() && !args.json {
        Progress::terminal()
    } else {
        Progress::hidden()
    };
    let rendered = pool.install(|| caustic::render::render(&scene, &progress));
    caustic::io::image::write_image(&rendered.image, &args.output, args.exposure)
        .map_err(|e| Failure::Internal(e.into()))?;
    let stats = &rendered.stats;
    if args.json {
        let json = serde_json::json!({
            "scene": args.scene,
            "output": args.output,
            "stats": stats,
        });
        println!("{json}");
    } else {
        let t = &stats.times;
        println!(
            "{}: {}x{} at {} spp, {} photons emitted, {} stored, {} threads",
            args.output.display(),
            stats.width,
            stats.height,
            stats.samples_per_pixel,
            stats.photons_emitted,
            stats.photons_stored,
            stats.threads
        );
        if let (Some(passes), Some(r1), Some(r)) =
            (stats.passes, stats.initial_radius, stats.radius)
        {
            println!(
                "{passes} passes in {:.1} ms, caustic radius {r1:.4} to {r:.4}",
                t.total_ms
            );
        } else {
            println!(
                "photon tracing {:.1} ms, tree build {:.1} ms, camera pass {:.1} ms, total {:.1} ms",
                t.photon_tracing_ms, t.tree_build_ms, t.camera_pass_ms, t.total_ms
            );
        }
    }
    Ok(())
}

impl Overrides {
    /// Applies the overrides given on the command line to `scene`.
    fn apply(&self, scene: &mut Scene) -> Result<(), Failure> {
        let in_range = |name: &str, v: Option<u32>, max: u32| match v {
            Some(v) if v == 0 || v > max => Err(Failure::Input(anyhow::anyhow!(
                "--{name} must be between 1 and {max}, found {v}"
            ))),
            other => Ok(other),
        };
        if let Some(w) = in_range("width", self.width, scene_toml::MAX_IMAGE_SIZE)? {
            scene.camera.width = w;
        }
        if let Some(h) = in_range("height", self.height, scene_toml::MAX_IMAGE_SIZE)? {
            scene.camera.height = h;
        }
        if let Some(spp) = in_range("spp", self.spp, scene_toml::MAX_SAMPLES_PER_PIXEL)? {
            scene.settings.samples_per_pixel = spp;
        }
        let photon_count = |name: &str, v: Option<u64>| match v {
            Some(p) if p > scene_toml::MAX_PHOTONS => Err(Failure::Input(anyhow::anyhow!(
                "--{name} must be at most {}, found {p}",
                scene_toml::MAX_PHOTONS
            ))),
            other => Ok(other),
        };
        if let Some(p) = photon_count("photons", self.photons)? {
            scene.settings.photons = p;
        }
        if let Some(s) = self.seed {
            scene.settings.seed = s;
        }
        if let Some(k) = in_range(
            "gather-count",
            self.gather_count,
            scene_toml::MAX_GATHER_COUNT,
        )? {
            scene.settings.gather_count = k as usize;
        }
        if let Some(r) = self.gather_radius {
            if !(r > 0.0 && r.is_finite()) {
                return Err(Failure::Input(anyhow::anyhow!(
                    "--gather-radius must be a positive number, found {r}"
                )));
            }
            scene.settings.gather_radius = r;
        }
        if let Some(g) = self.global_map {
            scene.settings.global_map = g;
        }
        if let Some(p) = photon_count("global-photons", self.global_photons)? {
            scene.settings.global_photons = p;
        }
        if let Some(name) = &self.integrator {
            scene.settings.integrator = match name.as_str() {
                "progressive" => caustic::scene::Integrator::Progressive,
                "photon-mapping" => caustic::scene::Integrator::PhotonMapping,
                _ => caustic::scene::Integrator::Whitted,
            };
        }
        if let Some(p) = photon_count("photons-per-pass", self.photons_per_pass)? {
            scene.settings.photons_per_pass = Some(p);
        }
        if let Some(r) = self.initial_radius {
            if !(r > 0.0 && r.is_finite()) {
                return Err(Failure::Input(anyhow::anyhow!(
                    "--initial-radius must be a positive number, found {r}"
                )));
            }
            scene.settings.initial_radius = Some(r);
        }
        if let Some(c) = self.caustic_map {
            scene.settings.caustic_map = c;
        }
        if let Some(p) = in_range("passes", self.passes, scene_toml::MAX_PASSES)? {
            scene.settings.passes = Some(p);
        }
        if let Some(r) = in_range(
            "final-gather-rays",
            self.final_gather_rays,
            scene_toml::MAX_FINAL_GATHER_RAYS,
        )? {
            scene.settings.final_gather_rays = r;
        }
        Ok(())
    }
}

fn thread_pool(threads: usize) -> Result<rayon::ThreadPool, Failure> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")
        .map_err(Failure::Internal)
}

fn bench(args: BenchArgs) -> Result<(), Failure> {
    let names: Vec<String> = if args.scenes.is_empty() {
        caustic::scenes::BUILTIN
            .iter()
            .map(|s| s.name.to_string())
            .collect()
    } else {
        args.scenes.clone()
    };
    if args.threads.contains(&0) {
        return Err(Failure::Input(anyhow::anyhow!(
            "--threads must be at least 1"
        )));
    }
    let mut rows = Vec::new();
    for name in &names {
        let mut scene =
            load(name, &LoadOptions::default()).map_err(|e| Failure::Input(e.into()))?;
        args.overrides.apply(&mut scene)?;
        for &threads in &args.threads {
            let pool = thread_pool(threads)?;
            let row = pool.install(|| caustic::bench::bench_scene(name, &scene, args.runs));
            if !args.json {
                eprintln!(
                    "{name}: {threads} thread(s), median total {:.1} ms",
                    row.median.total_ms
                );
            }
            rows.push(row);
        }
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&rows).map_err(|e| Failure::Internal(e.into()))?
        );
    } else {
        print!("{}", caustic::bench::format_table(&rows));
    }
    Ok(())
}

fn compare(args: CompareArgs) -> Result<(), Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    let image = caustic::io::image::read_exr(&args.image).map_err(|e| input(e.into()))?;
    let reference = caustic::io::image::read_exr(&args.reference).map_err(|e| input(e.into()))?;
    if (image.width, image.height) != (reference.width, reference.height) {
        return Err(input(anyhow::anyhow!(
            "{} is {}x{} but {} is {}x{}",
            args.image.display(),
            image.width,
            image.height,
            args.reference.display(),
            reference.width,
            reference.height
        )));
    }
    let mask = match &args.scene {
        Some(name) => {
            let mut scene = load(name, &LoadOptions::default()).map_err(|e| input(e.into()))?;
            scene.camera.width = image.width;
            scene.camera.height = image.height;
            Some(caustic::compare::specular_mask(&scene, 4))
        }
        None => None,
    };
    let threshold = args.threshold.unwrap_or_else(|| {
        let mut lum: Vec<f32> = reference
            .pixels
            .iter()
            .map(|p| caustic::color::luminance(*p))
            .filter(|l| *l > 0.0)
            .collect();
        lum.sort_by(f32::total_cmp);
        0.01 * lum.get(lum.len() * 99 / 100).copied().unwrap_or(0.0)
    });
    let c = caustic::compare::compare(&image, &reference, mask.as_deref(), threshold);
    let region_ratio = match args.region.as_deref() {
        Some(&[x0, y0, x1, y1]) if x0 < x1 && y0 < y1 => {
            let r = (x0, y0, x1, y1);
            let ours = caustic::compare::region_mean(&image, mask.as_deref(), r);
            let theirs = caustic::compare::region_mean(&reference, mask.as_deref(), r);
            Some(ours / theirs)
        }
        Some(_) => {
            return Err(input(anyhow::anyhow!(
                "--region takes x0,y0,x1,y1 with x0 < x1 and y0 < y1"
            )));
        }
        None => None,
    };
    if args.json {
        let mut json = serde_json::to_value(&c).map_err(|e| Failure::Internal(e.into()))?;
        if let Some(r) = region_ratio {
            json["region_mean_ratio"] = serde_json::json!(r);
        }
        println!("{json}");
    } else {
        if let Some(r) = region_ratio {
            println!("region mean ratio {r:.4}");
        }
        println!(
            "{} pixels compared: mean ratio {:.4}, relative RMSE {:.4} (sqrt(mean((a-b)^2))/mean(b)); per pixel {:.4} ({:.4} robust), {:.4} energy-weighted, {:.4} over 4x4 blocks",
            c.pixels,
            c.mean_ratio,
            c.relative_rmse,
            c.rel_rmse,
            c.rel_rmse_robust,
            c.energy_rel_rmse,
            c.block_rel_rmse
        );
    }
    Ok(())
}
