//! The `caustic` command line.

use anyhow::Context;
use caustic::film::LayerKind;
use caustic::integrator::passes::{Accumulator, StopReason};
use caustic::io::image::ImageFormat;
use caustic::io::part::PartHeader;
use caustic::io::scene::{LoadError, LoadOptions, load_scene_with, toml as scene_toml};
use caustic::progress::Progress;
use caustic::render::RenderOptions;
use caustic::scene::{Integrator, Scene};
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Exit code of a render stopped by SIGINT or SIGTERM that wrote the image of the passes it
/// had finished (a second signal exits at once with 128 + the signal's number, writing
/// nothing).
const EXIT_INTERRUPTED: u8 = 3;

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
    /// Combine the parts of a render (`render --pass-range`) into the image of all passes.
    Merge(MergeArgs),
}

#[derive(clap::Args)]
struct MergeArgs {
    /// The parts (.exr files written by `caustic render --pass-range`), in any order.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// The merged image: .exr (itself a part of passes 0..N, with every layer), .pfm or .png.
    #[arg(short, long)]
    output: PathBuf,
    /// Also write the per-pixel standard error of the merged image (.exr or .pfm).
    #[arg(long, value_name = "FILE")]
    error_image: Option<PathBuf>,
    /// Exposure in stops applied before writing a PNG.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    exposure: f32,
    /// Print the summary as one JSON object instead of text.
    #[arg(long)]
    json: bool,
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

/// Settings that override a scene's own. Some apply to one or two integrators only:
/// [`INTEGRATOR_FLAGS`] says which, and a flag given to another is one warning.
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
    /// Caustic photons emitted by all lights together (overrides the scene; whitted and
    /// photon-mapping: the progressive integrator takes --photons-per-pass).
    #[arg(long)]
    photons: Option<u64>,
    /// Seed of every random choice (overrides the scene).
    #[arg(long)]
    seed: Option<u64>,
    /// Photons per caustic estimate, the k of the k-nearest search (overrides the scene;
    /// whitted and photon-mapping).
    #[arg(long)]
    gather_count: Option<u32>,
    /// Largest caustic gather radius, world units (overrides the scene; whitted and
    /// photon-mapping).
    #[arg(long)]
    gather_radius: Option<f32>,
    /// Photon-mapping integrator: use the global photon map for indirect light (overrides
    /// the scene).
    #[arg(long)]
    global_map: Option<bool>,
    /// Photon-mapping integrator: photons for the global map (overrides the scene).
    #[arg(long)]
    global_photons: Option<u64>,
    /// Photon-mapping integrator: final-gather rays per camera sample (overrides the
    /// scene).
    #[arg(long)]
    final_gather_rays: Option<u32>,
    /// The camera pass: `progressive`, `vcm`, `photon-mapping` or `whitted` (overrides the
    /// scene).
    #[arg(long, value_parser = ["progressive", "vcm", "photon-mapping", "whitted"])]
    integrator: Option<String>,
    /// Combined integrator (`vcm`): the techniques to weigh, comma-separated from `pt`
    /// (camera paths that hit a light), `nee` (next-event estimation), `lt` (light tracing),
    /// `bpt` (connections), `vm` (merging), or `all` (overrides the scene).
    #[arg(long)]
    techniques: Option<String>,
    /// Progressive integrator: caustic photons emitted per pass (overrides the scene).
    #[arg(long)]
    photons_per_pass: Option<u64>,
    /// Progressive integrator: the first pass's caustic radius in world units (overrides
    /// the scene's, or the automatic choice).
    #[arg(long)]
    initial_radius: Option<f32>,
    /// Passes of the whole run (overrides the scene's `passes`; default: one per sample per
    /// pixel for `progressive`, 1 for the others, whose pass is a whole render). With --time
    /// or --until: the most passes to run.
    #[arg(long)]
    passes: Option<u32>,
    /// Progressive integrator: take caustic paths from the caustic photon map (`false`: path
    /// tracing alone; overrides the scene).
    #[arg(long)]
    caustic_map: Option<bool>,
    /// Spectral rendering: four wavelengths a path and a photon, so that dispersive glass
    /// splits light into its colours (docs/spectral.md; the whitted and vcm integrators, and
    /// vcm in place of progressive unless --integrator names it; sets the scene's `spectral`).
    #[arg(long)]
    spectral: bool,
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
    /// Render even if the estimated peak memory exceeds what the process may use.
    #[arg(long)]
    force: bool,
    /// Render as many whole passes as fit into SECONDS (at least one).
    #[arg(long, value_name = "SECONDS")]
    time: Option<f64>,
    /// Render until the estimated relative error of the image is at most E (e.g. 0.02),
    /// trusting the estimate from 8 passes on.
    #[arg(long, value_name = "E")]
    until: Option<f64>,
    /// Render exactly passes A to B-1 of the run of --passes, as a part for `caustic merge`
    /// (the output must be .exr).
    #[arg(long, value_name = "A..B", value_parser = parse_pass_range)]
    pass_range: Option<Range<u32>>,
    /// Render layers to write into the output EXR beside the image: a comma-separated list
    /// of direct, caustic, indirect, specular, emission, volume, albedo, normal, depth,
    /// position, variance, or `all` (progressive integrator; see docs/layers.md). Overrides the scene's
    /// `[render] layers`; `none` writes none.
    #[arg(long, value_delimiter = ',', value_name = "LAYERS")]
    layers: Option<Vec<String>>,
    /// Also write the per-pixel standard error of the image (.exr or .pfm; needs 2 passes).
    #[arg(long, value_name = "FILE")]
    error_image: Option<PathBuf>,
    /// Rewrite the output (atomically) every SECONDS while rendering, between passes, and at
    /// the end.
    #[arg(long, value_name = "SECONDS")]
    checkpoint: Option<f64>,
    /// Show the render live in the tev viewer listening at HOST:PORT (default
    /// 127.0.0.1:14158); if tev is not there, a warning and the render goes on.
    #[arg(long, value_name = "HOST:PORT", num_args = 0..=1,
          default_missing_value = caustic::io::tev::DEFAULT_ADDRESS,
          value_parser = caustic::io::tev::parse_address)]
    tev: Option<String>,
}

/// `A..B` with `A < B`.
fn parse_pass_range(text: &str) -> Result<Range<u32>, String> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("expected A..B (for example 0..16), found {text:?}"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("expected A..B with whole numbers A and B, found {text:?}"))
    };
    let (a, b) = (parse(a)?, parse(b)?);
    if a >= b {
        return Err(format!(
            "the range {a}..{b} holds no pass: A must be less than B"
        ));
    }
    Ok(a..b)
}

/// Seconds given on the command line as a duration (`zero_ok`: 0 allowed).
fn seconds(name: &str, value: f64, zero_ok: bool) -> Result<Duration, Failure> {
    let valid = value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0));
    match valid
        .then(|| Duration::try_from_secs_f64(value).ok())
        .flatten()
    {
        Some(d) => Ok(d),
        None => Err(Failure::Input(anyhow::anyhow!(
            "--{name} must be a number of seconds {}, found {value}",
            if zero_ok {
                "of at least 0"
            } else {
                "greater than 0"
            }
        ))),
    }
}

/// What a successful command tells the shell.
enum Outcome {
    /// Exit code 0.
    Done,
    /// Stopped by a signal with the image of the passes done written: [`EXIT_INTERRUPTED`].
    Interrupted,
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
    let done = |r: Result<(), Failure>| r.map(|()| Outcome::Done);
    let result = match cli.command {
        Command::Render(args) => render(args),
        Command::Merge(args) => done(merge(args)),
        Command::Bench(args) => done(bench(args)),
        Command::Compare(args) => done(compare(args)),
        Command::Scenes => {
            for s in caustic::scenes::BUILTIN {
                println!("{:<16} {}", s.name, s.summary);
            }
            Ok(Outcome::Done)
        }
    };
    match result {
        Ok(Outcome::Done) => ExitCode::SUCCESS,
        Ok(Outcome::Interrupted) => ExitCode::from(EXIT_INTERRUPTED),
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

/// Checks that `path` names a writable image of an accepted format in an existing folder.
fn check_output_path(
    path: &Path,
    what: &str,
    formats: &[ImageFormat],
) -> Result<ImageFormat, Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    caustic::io::output::check_output(path, &[]).map_err(|e| input(e.into()))?;
    let format = ImageFormat::from_path(path).map_err(|e| input(e.into()))?;
    if !formats.contains(&format) {
        let names: Vec<&str> = formats
            .iter()
            .map(|f| match f {
                ImageFormat::Png => ".png",
                ImageFormat::Exr => ".exr",
                ImageFormat::Pfm => ".pfm",
            })
            .collect();
        return Err(input(anyhow::anyhow!(
            "{}: {what} must be {}",
            path.display(),
            names.join(" or ")
        )));
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !folder.is_dir() {
        return Err(input(anyhow::anyhow!(
            "{}: the output folder {} does not exist",
            path.display(),
            folder.display()
        )));
    }
    Ok(format)
}

/// Checks the layers a render will write against the output and the integrator: from
/// `--layers` (`from_flag`) or the scene's `[render] layers`.
fn check_layers(
    scene: &Scene,
    scene_path: &str,
    output: &Path,
    from_flag: bool,
) -> Result<(), Failure> {
    if scene.settings.layers.is_empty() {
        return Ok(());
    }
    let asked = if from_flag {
        "--layers".to_string()
    } else {
        format!("{scene_path}: render.layers (--layers none leaves them out)")
    };
    let input = |message: String| Failure::Input(anyhow::anyhow!(message));
    if !output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("exr"))
    {
        return Err(input(format!(
            "{}: {asked} needs an .exr output (a PNG or PFM holds the image only)",
            output.display()
        )));
    }
    if !matches!(
        scene.settings.integrator,
        Integrator::Progressive | Integrator::Vcm
    ) {
        return Err(input(format!(
            "{asked}: only the progressive and vcm integrators render layers (use --integrator progressive)"
        )));
    }
    Ok(())
}

/// Refuses a scene with participating media (or null surfaces) under another integrator
/// than `vcm`, which alone follows light through media (`--integrator` may have chosen one).
fn check_media(scene: &Scene, scene_path: &str) -> Result<(), Failure> {
    if scene.has_media() && scene.settings.integrator != Integrator::Vcm {
        return Err(Failure::Input(anyhow::anyhow!(
            "{scene_path}: the scene has participating media (or null surfaces), which only \
             the vcm integrator renders (use --integrator vcm)"
        )));
    }
    Ok(())
}

/// Where a render's images go, and what their headers record.
struct Outputs {
    output: PathBuf,
    error_image: Option<PathBuf>,
    exposure: f32,
    /// Write the pass statistics too (a part for `caustic merge`).
    part: bool,
    /// The header of the render, whose range and estimate each write updates.
    header: PartHeader,
    /// Whether to add the variance layer.
    variance: bool,
}

impl Outputs {
    /// Writes the image of the passes accumulated so far (`range` of a run of `planned`).
    fn write(&self, acc: &Accumulator, range: Range<u32>, planned: u32) -> Result<(), Failure> {
        let internal = |e: caustic::io::image::ImageError| Failure::Internal(e.into());
        let header = PartHeader {
            range,
            planned,
            error_estimate: acc.relative_error(None),
            ..self.header.clone()
        };
        if self.part {
            caustic::io::part::write_part(&self.output, &header, &acc.statistics())
                .map_err(internal)?;
        } else {
            let mut layers = acc.layers();
            if self.variance {
                layers.push(acc.variance_layer());
            }
            caustic::io::image::write_layers(
                &acc.image(),
                &layers,
                &header.attributes(),
                &self.output,
                self.exposure,
            )
            .map_err(internal)?;
        }
        if let (Some(path), Some(se)) = (&self.error_image, acc.standard_error()) {
            caustic::io::image::write_image(&se, path, 0.0).map_err(internal)?;
        }
        Ok(())
    }
}

/// On SIGINT or SIGTERM: the first sets `cancel` (the render finishes or drops the pass in
/// flight and the passes done are written); a second removes any half-written temporary file
/// among `temporaries` and exits at once with 128 + the signal's number.
#[cfg(unix)]
fn on_signals(cancel: Arc<AtomicBool>, temporaries: Vec<PathBuf>) -> Result<(), Failure> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
        .context("installing the signal handlers")
        .map_err(Failure::Internal)?;
    std::thread::Builder::new()
        .name("signals".into())
        .spawn(move || {
            for (seen, signal) in signals.forever().enumerate() {
                let name = if signal == SIGINT { "SIGINT" } else { "SIGTERM" };
                if seen == 0 {
                    cancel.store(true, Ordering::SeqCst);
                    eprintln!(
                        "caustic: {name}: stopping after the pass in flight, then writing the passes done (again to stop at once, writing nothing)"
                    );
                } else {
                    for t in &temporaries {
                        let _ = std::fs::remove_file(t);
                    }
                    eprintln!("caustic: {name} again: stopped at once; nothing written");
                    std::process::exit(128 + signal);
                }
            }
        })
        .context("starting the signal thread")
        .map_err(Failure::Internal)?;
    Ok(())
}

#[cfg(not(unix))]
fn on_signals(_cancel: Arc<AtomicBool>, _temporaries: Vec<PathBuf>) -> Result<(), Failure> {
    Ok(())
}

fn render(args: RenderArgs) -> Result<Outcome, Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    // Check the options and the output before spending time on loading and rendering.
    let part = args.pass_range.is_some();
    check_render_outputs(&args, part)?;
    let checkpoint = args
        .checkpoint
        .map(|s| seconds("checkpoint", s, true))
        .transpose()?;
    let cancel = Arc::new(AtomicBool::new(false));
    let mut options = RenderOptions {
        passes: args.overrides.passes,
        pass_range: args.pass_range.clone(),
        time: args.time.map(|s| seconds("time", s, false)).transpose()?,
        until: args.until,
        cancel: Some(cancel.clone()),
        ..RenderOptions::default()
    };
    let option_error = |e: caustic::render::OptionsError| {
        // The library names options without dashes; the command line with.
        input(anyhow::anyhow!("--{e}"))
    };
    options.validate().map_err(option_error)?;
    if args.overrides.passes == Some(1) && args.error_image.is_some() {
        return Err(input(anyhow::anyhow!(
            "--error-image needs at least 2 passes: the error comes from their spread"
        )));
    }

    let temporaries = std::iter::once(&args.output)
        .chain(&args.error_image)
        .filter_map(|p| caustic::io::image::temporary_path(p))
        .collect();
    on_signals(cancel.clone(), temporaries)?;

    let scene = load_render_scene(&args)?;
    options.threads = Some(match args.threads {
        Some(0) => return Err(input(anyhow::anyhow!("--threads must be at least 1"))),
        Some(t) => t,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    });
    let (schedule, planned) = options.schedule(&scene).map_err(option_error)?;
    // Before the first photon: refuse a render that cannot fit (docs/reliability.md).
    let limit = caustic::memory::MemoryLimit::current();
    let passes = schedule.end.map(|end| end.saturating_sub(schedule.start));
    let memory = caustic::memory::check_run(&scene, passes, limit.filter(|_| !args.force))
        .map_err(|e| input(anyhow::anyhow!("{}: {e}", args.scene)))?;
    let memory = serde_json::json!({ "estimate": memory, "limit": limit });
    let outputs = Outputs {
        output: args.output.clone(),
        error_image: args.error_image.clone(),
        exposure: args.exposure,
        part,
        header: PartHeader::new(&args.scene, &scene, 0..1, planned.unwrap_or(1), None),
        variance: scene.settings.layers.contains(&LayerKind::Variance),
    };
    options.progress = if std::io::stderr().is_terminal() && !args.json {
        Progress::terminal()
    } else {
        Progress::hidden()
    };

    // The live view: connected now (a refused connection warns before the render starts),
    // sent the image of the passes so far after every pass.
    let mut live = args.tev.as_deref().map(|address| {
        let name = args
            .output
            .file_name()
            .unwrap_or_default()
            .to_string_lossy();
        caustic::io::tev::LiveView::connect(address, &name)
    });
    // Checkpoints between passes; a failed one is reported and the render goes on (the final
    // write reports the same problem as an error).
    let mut last_write = Instant::now();
    let mut checkpoint_error: Option<String> = None;
    let rendered = options
        .render_with(&scene, |update| {
            if let Some(view) = live.as_mut() {
                view.show(&update.accumulator.image());
            }
            let Some(every) = checkpoint else { return };
            if last_write.elapsed() < every {
                return;
            }
            let planned = update.range.end.max(outputs.header.planned);
            if let Err(Failure::Internal(e) | Failure::Input(e)) =
                outputs.write(update.accumulator, update.range.clone(), planned)
                && checkpoint_error.is_none()
            {
                eprintln!("warning: checkpoint not written: {e:#}");
                checkpoint_error = Some(e.to_string());
            }
            last_write = Instant::now();
        })
        .map_err(|e| match e {
            caustic::render::RenderError::Options(o) => option_error(o),
            other => Failure::Internal(other.into()),
        })?;
    let outcome = &rendered.outcome;
    outputs.write(
        &outcome.accumulator,
        outcome.range.clone(),
        rendered.planned,
    )?;
    render_end(&args, &rendered, memory)
}

/// Checks `render`'s output paths before anything is loaded: their formats (a part, with
/// --pass-range, is an EXR), and that the error image is another file.
fn check_render_outputs(args: &RenderArgs, part: bool) -> Result<(), Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    use ImageFormat::{Exr, Pfm, Png};
    if part {
        check_output_path(&args.output, "the output of --pass-range (a part)", &[Exr])?;
    } else {
        check_output_path(&args.output, "the output", &[Png, Exr, Pfm])?;
    }
    if let Some(path) = &args.error_image {
        check_output_path(path, "--error-image", &[Exr, Pfm])?;
        if path == &args.output {
            return Err(input(anyhow::anyhow!(
                "{}: --error-image and the output are the same file",
                path.display()
            )));
        }
    }
    Ok(())
}

/// Loads `render`'s scene with its parameters and the command line's overrides and layers,
/// checks that no output overwrites an input, and warns of each flag the render ignores.
fn load_render_scene(args: &RenderArgs) -> Result<Scene, Failure> {
    let input = |e: anyhow::Error| Failure::Input(e);
    let mut load_options = LoadOptions::default();
    for d in &args.define {
        load_options
            .define(d)
            .map_err(|e| input(anyhow::anyhow!(e)))?;
    }
    let mut scene = load(&args.scene, &load_options).map_err(|e| input(e.into()))?;
    let scene_file = Path::new(&args.scene)
        .is_file()
        .then(|| Path::new(&args.scene));
    let inputs = caustic::io::output::input_files(&scene, scene_file);
    for path in std::iter::once(&args.output).chain(&args.error_image) {
        caustic::io::output::check_output(path, &inputs).map_err(|e| input(e.into()))?;
    }
    args.overrides.apply(&mut scene)?;
    if let Some(names) = &args.layers {
        scene.settings.layers = if names == &["none"] {
            Vec::new()
        } else {
            LayerKind::from_names(names.iter().map(String::as_str))
                .map_err(|e| input(anyhow::anyhow!("--layers: {e}")))?
        };
    }
    check_layers(&scene, &args.scene, &args.output, args.layers.is_some())?;
    check_media(&scene, &args.scene)?;
    for w in args.overrides.inapplicable(&scene, &[]) {
        eprintln!("warning: {w}");
    }
    if args.overrides.integrator.is_none()
        && let Some(note) = scene.spectral_integrator()
    {
        eprintln!("note: {note}");
    }
    scene
        .check_spectral()
        .map_err(|e| input(anyhow::anyhow!(e)))?;
    if let Some(w) = scene.dispersion_warning() {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

/// The end of a render once its image is written: the warning of an error image not written,
/// the summary, and the interruption's report.
fn render_end(
    args: &RenderArgs,
    rendered: &caustic::render::PassRender,
    memory: serde_json::Value,
) -> Result<Outcome, Failure> {
    let outcome = &rendered.outcome;
    let interrupted = outcome.stop == StopReason::Interrupted;
    if args.error_image.is_some() && outcome.accumulator.passes() < 2 {
        eprintln!(
            "warning: {}: not written: the error image needs at least 2 passes, the render has 1",
            args.error_image
                .as_ref()
                .map_or(String::new(), |p| p.display().to_string())
        );
    }
    print_render_summary(args, rendered, memory)?;
    if interrupted {
        eprintln!(
            "caustic: interrupted: wrote {} with the {} passes done ({}..{} of {})",
            args.output.display(),
            outcome.range.len(),
            outcome.range.start,
            outcome.range.end,
            rendered.planned
        );
        return Ok(Outcome::Interrupted);
    }
    Ok(Outcome::Done)
}

fn print_render_summary(
    args: &RenderArgs,
    rendered: &caustic::render::PassRender,
    memory: serde_json::Value,
) -> Result<(), Failure> {
    let outcome = &rendered.outcome;
    let stats = &outcome.stats;
    let passes = outcome.pass_ms.len();
    let mean_pass_ms = outcome.pass_ms.iter().sum::<f64>() / passes.max(1) as f64;
    if args.json {
        let json = serde_json::json!({
            "scene": args.scene,
            "output": args.output,
            "error_image": args.error_image,
            "passes": passes,
            "pass_range": [outcome.range.start, outcome.range.end],
            "passes_planned": rendered.planned,
            "stopped": outcome.stop,
            "error_estimate": rendered.error_estimate(),
            "bias_estimate": rendered.bias_estimate(),
            "radius": outcome.radius,
            "times": {
                "total_ms": outcome.total_ms,
                "pass_mean_ms": mean_pass_ms,
                "pass_last_ms": outcome.pass_ms.last(),
                "photon_tracing_ms": stats.times.photon_tracing_ms,
                "tree_build_ms": stats.times.tree_build_ms,
                "camera_pass_ms": stats.times.camera_pass_ms,
            },
            "stats": stats,
            "memory": memory,
        });
        println!("{json}");
        return Ok(());
    }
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
    println!(
        "photon tracing {:.1} ms, tree build {:.1} ms, camera pass {:.1} ms, total {:.1} ms",
        t.photon_tracing_ms, t.tree_build_ms, t.camera_pass_ms, t.total_ms
    );
    let estimate = match (rendered.error_estimate(), rendered.bias_estimate()) {
        (Some(e), Some(b)) => format!(
            "error estimate {:.2} % (merging bias {:.2} %)",
            100.0 * e,
            100.0 * b
        ),
        (Some(e), None) => format!("error estimate {:.2} %", 100.0 * e),
        (None, _) => "no error estimate (one pass)".to_string(),
    };
    let stopped = match outcome.stop {
        StopReason::Completed => "all passes done",
        StopReason::Time => "time budget reached",
        StopReason::ErrorTarget => "error target reached",
        StopReason::Interrupted => "interrupted",
    };
    println!(
        "{passes} passes ({}..{} of {}), {mean_pass_ms:.1} ms each, {estimate}; {stopped}",
        outcome.range.start, outcome.range.end, rendered.planned
    );
    Ok(())
}

fn merge(args: MergeArgs) -> Result<(), Failure> {
    use ImageFormat::{Exr, Pfm, Png};
    let input = |e: anyhow::Error| Failure::Input(e);
    let start = Instant::now();
    let format = check_output_path(&args.output, "the merged image", &[Png, Exr, Pfm])?;
    caustic::merge::check_output(&args.parts, &args.output).map_err(|e| input(e.into()))?;
    if let Some(path) = &args.error_image {
        check_output_path(path, "--error-image", &[Exr, Pfm])?;
        caustic::merge::check_output(&args.parts, path).map_err(|e| input(e.into()))?;
        if path == &args.output {
            return Err(input(anyhow::anyhow!(
                "{}: --error-image and the output are the same file",
                path.display()
            )));
        }
    }
    let merged = caustic::merge::merge(&args.parts).map_err(|e| input(e.into()))?;
    let acc = &merged.accumulator;
    let internal = |e: caustic::io::image::ImageError| Failure::Internal(e.into());
    if format == Exr {
        caustic::io::part::write_part(&args.output, &merged.header, &acc.statistics())
            .map_err(internal)?;
    } else {
        caustic::io::image::write_image(&acc.image(), &args.output, args.exposure)
            .map_err(internal)?;
    }
    if let Some(path) = &args.error_image {
        match acc.standard_error() {
            Some(se) => caustic::io::image::write_image(&se, path, 0.0).map_err(internal)?,
            None => eprintln!(
                "warning: {}: not written: the error image needs at least 2 passes, the parts hold 1",
                path.display()
            ),
        }
    }
    let range = &merged.header.range;
    let total_ms = start.elapsed().as_secs_f64() * 1e3;
    if args.json {
        let json = serde_json::json!({
            "output": args.output,
            "parts": args.parts.len(),
            "passes": range.len(),
            "pass_range": [range.start, range.end],
            "scene": merged.header.scene,
            "error_estimate": merged.header.error_estimate,
            "times": { "total_ms": total_ms },
        });
        println!("{json}");
    } else {
        let estimate = match merged.header.error_estimate {
            Some(e) => format!("error estimate {:.2} %", 100.0 * e),
            None => "no error estimate (one pass)".to_string(),
        };
        println!(
            "{}: {} parts, passes {}..{} of {}, {estimate}, {total_ms:.0} ms",
            args.output.display(),
            args.parts.len(),
            range.start,
            range.end,
            merged.header.scene
        );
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
            // clap allows only the names of `Integrator::NAMES`.
            scene.settings.integrator = Integrator::from_name(name).unwrap_or_default();
        }
        if let Some(list) = &self.techniques {
            scene.settings.techniques = caustic::scene::Techniques::parse(list)
                .map_err(|e| Failure::Input(anyhow::anyhow!("--techniques: {e}")))?;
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
        if self.spectral {
            scene.settings.spectral = true;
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

/// A flag that only some integrators read: which, and what it sets there (for the warning).
struct SpecificFlag {
    /// The long name, without its dashes.
    name: &'static str,
    /// The integrators that read it.
    readers: &'static [Integrator],
    /// What it would affect, as the warning says it.
    affects: &'static str,
}

/// The flags of `render` (and `bench`) that only some integrators read; every other flag
/// applies to all three (the image size; samples per pixel, the progressive integrator's
/// default number of passes; the seed; the pass machinery of --passes, --time, --until and
/// --pass-range; the outputs). Read from the code:
/// - whitted and photon-mapping trace one caustic map of `photons` a pass (`render::render_once`)
///   and estimate from it with the `gather_count` nearest photons within `gather_radius`
///   (`integrator::whitted`, `integrator::photon`); the progressive integrator traces
///   `photons_per_pass` photons each pass and gathers within its own shrinking radius, from
///   `initial_radius`, only with `caustic_map` (`integrator::progressive`);
/// - only photon-mapping builds a global map (`global_map`, `global_photons`) and gathers from
///   it with `final_gather_rays` (`integrator::photon`);
/// - `--layers` is not here: layers under another integrator than progressive are an error
///   (`check_layers`), and `--layers none` asks for what every integrator does.
const INTEGRATOR_FLAGS: &[SpecificFlag] = {
    use Integrator::{PhotonMapping, Progressive, Vcm, Whitted};
    const ONE_MAP: &[Integrator] = &[Whitted, PhotonMapping];
    &[
        SpecificFlag {
            name: "photons",
            readers: ONE_MAP,
            affects: "the caustic photons of the one photon map of whitted and photon-mapping; \
                      a progressive pass takes --photons-per-pass",
        },
        SpecificFlag {
            name: "gather-count",
            readers: ONE_MAP,
            affects: "the nearest photons of a caustic estimate of whitted and photon-mapping; \
                      the progressive integrator gathers all photons within its radius",
        },
        SpecificFlag {
            name: "gather-radius",
            readers: ONE_MAP,
            affects: "the largest caustic gather radius of whitted and photon-mapping; \
                      the progressive radius starts at --initial-radius",
        },
        SpecificFlag {
            name: "global-map",
            readers: &[PhotonMapping],
            affects: "photon-mapping's global photon map for indirect light",
        },
        SpecificFlag {
            name: "global-photons",
            readers: &[PhotonMapping],
            affects: "the photons of photon-mapping's global map",
        },
        SpecificFlag {
            name: "final-gather-rays",
            readers: &[PhotonMapping],
            affects: "photon-mapping's final gather from its global map",
        },
        SpecificFlag {
            name: "photons-per-pass",
            readers: &[Progressive, Vcm],
            affects: "the caustic photons of a progressive pass (the light paths of a vcm \
                      pass); whitted and photon-mapping take --photons",
        },
        SpecificFlag {
            name: "initial-radius",
            readers: &[Progressive, Vcm],
            affects: "the first pass's caustic radius of the progressive integrator; whitted \
                      and photon-mapping take --gather-radius",
        },
        SpecificFlag {
            name: "caustic-map",
            readers: &[Progressive],
            affects: "whether the progressive integrator takes caustic paths from a photon map",
        },
        SpecificFlag {
            name: "techniques",
            readers: &[Vcm],
            affects: "the techniques the vcm integrator weighs",
        },
    ]
};

/// The flags that a render of the right integrator still ignores when a map it feeds is off:
/// photon-mapping without its global map, the progressive integrator without its caustic map
/// (no photons a pass, `integrator::progressive::photons_per_pass`).
const MAP_FLAGS: &[(&str, Integrator)] = &[
    ("global-photons", Integrator::PhotonMapping),
    ("final-gather-rays", Integrator::PhotonMapping),
    ("photons-per-pass", Integrator::Progressive),
];

impl Overrides {
    /// The flags of [`INTEGRATOR_FLAGS`] given on the command line (without their dashes).
    fn integrator_specific(&self) -> Vec<&'static str> {
        let given = [
            ("photons", self.photons.is_some()),
            ("gather-count", self.gather_count.is_some()),
            ("gather-radius", self.gather_radius.is_some()),
            ("global-map", self.global_map.is_some()),
            ("global-photons", self.global_photons.is_some()),
            ("final-gather-rays", self.final_gather_rays.is_some()),
            ("photons-per-pass", self.photons_per_pass.is_some()),
            ("initial-radius", self.initial_radius.is_some()),
            ("caustic-map", self.caustic_map.is_some()),
            ("techniques", self.techniques.is_some()),
        ];
        given.into_iter().filter(|g| g.1).map(|g| g.0).collect()
    }

    /// One warning (without its `warning: `) for each flag given that the render of `scene`
    /// (with the overrides applied) does not read. `ignore` names flags read anyway (by
    /// `bench`'s lookup measure).
    fn inapplicable(&self, scene: &Scene, ignore: &[&str]) -> Vec<String> {
        let given: Vec<&str> = (self.integrator_specific().into_iter())
            .filter(|f| !ignore.contains(f))
            .collect();
        let chosen = if self.integrator.is_some() {
            "chosen by --integrator"
        } else {
            "chosen by the scene"
        };
        inapplicable_flags(
            &given,
            &scene.settings,
            chosen,
            self.global_map.is_some(),
            self.caustic_map.is_some(),
        )
    }
}

/// One warning for each flag among `given` (names without dashes) that a render with
/// `settings` does not read: one of another integrator (`chosen` says where the integrator
/// came from), or one that feeds a map that is off (`global_map_flag`, `caustic_map_flag`:
/// whether the flag turned it off, rather than the scene).
fn inapplicable_flags(
    given: &[&str],
    settings: &caustic::scene::RenderSettings,
    chosen: &str,
    global_map_flag: bool,
    caustic_map_flag: bool,
) -> Vec<String> {
    let integrator = settings.integrator;
    let name = integrator.name();
    let mut warnings = Vec::new();
    for flag in INTEGRATOR_FLAGS {
        if !given.contains(&flag.name) {
            continue;
        }
        if !flag.readers.contains(&integrator) {
            warnings.push(format!(
                "--{} does not apply to the {name} integrator ({chosen}): it sets {}; ignored",
                flag.name, flag.affects
            ));
            continue;
        }
        let off = match MAP_FLAGS.iter().find(|m| m.0 == flag.name) {
            Some((_, Integrator::PhotonMapping)) if !settings.global_map => {
                Some(("global", "--global-map false", global_map_flag))
            }
            Some((_, Integrator::Progressive))
                if integrator == Integrator::Progressive && !settings.caustic_map =>
            {
                Some(("caustic", "--caustic-map false", caustic_map_flag))
            }
            _ => None,
        };
        if let Some((map, turned_off, by_flag)) = off {
            let by = if by_flag { turned_off } else { "the scene" };
            warnings.push(format!(
                "--{} does not apply without the {map} map, which {by} turns off: it sets {}; \
                 ignored",
                flag.name, flag.affects
            ));
        }
    }
    warnings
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
        scene
            .check_spectral()
            .map_err(|e| Failure::Input(anyhow::anyhow!("{name}: {e}")))?;
        // The lookup measure (`bench::lookup_rate`) reads these under every integrator.
        let lookups = ["photons", "gather-count", "gather-radius"];
        for w in args.overrides.inapplicable(&scene, &lookups) {
            eprintln!("warning: {name}: {w}");
        }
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
    let image = caustic::io::image::read_image(&args.image).map_err(|e| input(e.into()))?;
    let reference = caustic::io::image::read_image(&args.reference).map_err(|e| input(e.into()))?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use caustic::scene::RenderSettings;
    use clap::CommandFactory;

    #[test]
    fn every_integrator_specific_flag_is_a_flag_of_render_and_bench() {
        let cli = Cli::command();
        for command in ["render", "bench"] {
            let command = cli.find_subcommand(command).unwrap();
            for flag in INTEGRATOR_FLAGS {
                assert!(
                    command
                        .get_arguments()
                        .any(|a| a.get_long() == Some(flag.name)),
                    "--{}",
                    flag.name
                );
                assert!(!flag.readers.is_empty() && flag.readers.len() < 3);
            }
        }
        for (flag, reader) in MAP_FLAGS {
            let entry = INTEGRATOR_FLAGS.iter().find(|f| f.name == *flag).unwrap();
            assert!(entry.readers.contains(reader), "--{flag}");
        }
    }

    fn settings(integrator: Integrator) -> RenderSettings {
        RenderSettings {
            integrator,
            ..RenderSettings::default()
        }
    }

    #[test]
    fn a_flag_warns_under_an_integrator_that_does_not_read_it_only() {
        let given = ["global-photons", "photons"];
        let progressive = settings(Integrator::Progressive);
        let warnings =
            inapplicable_flags(&given, &progressive, "chosen by the scene", false, false);
        assert_eq!(
            warnings,
            [
                "--photons does not apply to the progressive integrator (chosen by the scene): it sets \
                 the caustic photons of the one photon map of whitted and photon-mapping; a \
                 progressive pass takes --photons-per-pass; ignored",
                "--global-photons does not apply to the progressive integrator (chosen by the scene): it \
                 sets the photons of photon-mapping's global map; ignored",
            ]
        );
        let photon_mapping = settings(Integrator::PhotonMapping);
        assert!(inapplicable_flags(&given, &photon_mapping, "", false, false).is_empty());
        let warnings =
            inapplicable_flags(&given, &settings(Integrator::Whitted), "x", false, false);
        assert_eq!(warnings.len(), 1);
        assert!(warnings[0].starts_with("--global-photons does not apply to the whitted"));
    }

    #[test]
    fn a_flag_of_a_map_that_is_off_warns() {
        let given = ["global-photons", "final-gather-rays", "photons-per-pass"];
        let mut pm = settings(Integrator::PhotonMapping);
        pm.global_map = false;
        let warnings = inapplicable_flags(&given, &pm, "", true, false);
        assert_eq!(warnings.len(), 3, "{warnings:?}");
        assert!(warnings[0].starts_with(
            "--global-photons does not apply without the global map, which --global-map false \
             turns off"
        ));
        assert!(warnings[1].starts_with("--final-gather-rays does not apply without the global"));
        assert!(warnings[2].starts_with("--photons-per-pass does not apply to the photon-mapping"));
        let mut progressive = settings(Integrator::Progressive);
        progressive.caustic_map = false;
        let warnings = inapplicable_flags(&["photons-per-pass"], &progressive, "", false, false);
        // The combined integrator has no caustic map to turn off: its light paths stay.
        let mut vcm = settings(Integrator::Vcm);
        vcm.caustic_map = false;
        assert!(inapplicable_flags(&["photons-per-pass"], &vcm, "", false, false).is_empty());
        assert_eq!(
            warnings,
            [
                "--photons-per-pass does not apply without the caustic map, which the scene turns \
              off: it sets the caustic photons of a progressive pass (the light paths of a vcm \
              pass); whitted and photon-mapping take --photons; ignored"
            ]
        );
    }
}
