//! What a bitmap texture costs a render, at the sizes real scenes ship (512² to 8k²).
//!
//!     cargo bench --bench textures [-- --sizes 512,2048,8192 --runs 9 --spp 4]
//!
//! Writes JPEG textures of each size into a temporary folder (none is committed: an 8k² JPEG
//! is tens of megabytes), and two Mitsuba 3 scenes in the style of its documentation's
//! `bsdf_diffuse_textured.xml` and `bsdf_diffuse_plain.xml`: a diffuse plane under an area
//! light and a constant environment, seen by a path tracer, the reflectance a `bitmap` in the
//! first and an `rgb` in the second. Each scene is loaded once (the texture decoded once) and
//! rendered on one thread, 160 × 120 pixels, the two scenes by turns (so that both see the same
//! load from the rest of the machine); the figures are median render times over the runs, as
//! time on a CPU (the render thread's, which others' processes do not add to) and on the wall
//! clock, the load (decoding) reported apart. The target of issue 18: the textured render within
//! 1.5× of the untextured one at every size.

use caustic::io::scene::{LoadOptions, load_scene_with};
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::Scene;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The scene, with `$reflectance` standing for the plane's reflectance element.
const SCENE: &str = r#"<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.5, 4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="SPP"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/>
            <integer name="height" value="120"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="0.8"/><rotate x="1" angle="90"/><translate y="3"/>
        </transform>
        <emitter type="area"><rgb name="radiance" value="20"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse">REFLECTANCE</bsdf>
    </shape>
</scene>
"#;

const PLAIN: &str = r#"<rgb name="reflectance" value="0.5, 0.4, 0.3"/>"#;

fn textured(file: &Path) -> String {
    format!(
        r#"<texture type="bitmap" name="reflectance"><string name="filename" value="{}"/></texture>"#,
        file.display()
    )
}

/// A size² JPEG of smooth colour waves with a fine grain, so that neighbouring lookups read
/// different texels and the file is not trivially compressible.
fn write_texture(dir: &Path, size: u32) -> PathBuf {
    let path = dir.join(format!("texture_{size}.jpg"));
    let mut hash = 0x9e37_79b9u32;
    let image = image::RgbImage::from_fn(size, size, |x, y| {
        hash = hash.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        let grain = (hash >> 27) as f32;
        let (u, v) = (x as f32 / size as f32, y as f32 / size as f32);
        let wave =
            |f: f32, p: f32| 0.5 + 0.5 * (f * std::f32::consts::TAU * (u + 0.7 * v) + p).sin();
        let c = |f, p| (40.0 + 180.0 * wave(f, p) + grain) as u8;
        image::Rgb([c(3.0, 0.0), c(5.0, 1.0), c(7.0, 2.0)])
    });
    image.save(&path).expect("the texture is written");
    path
}

struct Args {
    sizes: Vec<u32>,
    runs: usize,
    spp: u32,
}

fn args() -> Args {
    let mut out = Args {
        sizes: vec![512, 2048, 4096, 8192],
        runs: 9,
        spp: 4,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = || it.next().unwrap_or_else(|| panic!("{a} takes a value"));
        match a.as_str() {
            "--sizes" => {
                out.sizes = value()
                    .split(',')
                    .map(|s| s.parse().expect("sizes are integers"))
                    .collect()
            }
            "--runs" => out.runs = value().parse().expect("runs is an integer"),
            "--spp" => out.spp = value().parse().expect("spp is an integer"),
            // cargo bench passes --bench.
            _ => {}
        }
    }
    out
}

/// The scene whose reflectance element is `reflectance`, written to `name.xml` and loaded
/// (the texture decoded), with the milliseconds the load took.
fn load(dir: &Path, name: &str, reflectance: &str, args: &Args) -> (Scene, f64) {
    let file = dir.join(format!("{name}.xml"));
    let text = SCENE
        .replace("REFLECTANCE", reflectance)
        .replace("SPP", &args.spp.to_string());
    std::fs::write(&file, text).expect("the scene is written");
    let start = Instant::now();
    let scene = load_scene_with(&file, &LoadOptions::default())
        .expect("the scene loads")
        .scene;
    (scene, start.elapsed().as_secs_f64() * 1e3)
}

/// Nanoseconds the calling thread has run on a CPU (the first field of Linux's
/// `/proc/thread-self/schedstat`), or `None` where that is not available.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// One render's wall-clock and on-CPU milliseconds, or their medians over the runs.
#[derive(Clone, Copy)]
struct Times {
    wall: f64,
    cpu: Option<f64>,
}

impl Times {
    /// The medians of `runs`, each figure apart.
    fn median(runs: &[Times]) -> Times {
        let median = |mut v: Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        Times {
            wall: median(runs.iter().map(|t| t.wall).collect()),
            cpu: runs
                .iter()
                .map(|t| t.cpu)
                .collect::<Option<Vec<_>>>()
                .map(median),
        }
    }
}

/// Median render times of `plain` and `textured`, rendered by turns on one thread, so that
/// both see the same load from whatever else the machine runs. The on-CPU time of the
/// rendering thread is what the comparison uses where it is available: on a shared machine
/// the wall clock also counts the time others' processes held the core.
fn race(plain: &Scene, textured: &Scene, args: &Args) -> (Times, Times) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("one worker thread");
    let time = |scene: &Scene| {
        pool.install(|| {
            let (start, cpu) = (Instant::now(), thread_cpu_ns());
            std::hint::black_box(render(scene, &Progress::hidden()));
            Times {
                cpu: cpu.zip(thread_cpu_ns()).map(|(a, b)| (b - a) as f64 / 1e6),
                wall: start.elapsed().as_secs_f64() * 1e3,
            }
        })
    };
    let (a, b): (Vec<Times>, Vec<Times>) = (0..args.runs.max(1))
        .map(|_| (time(plain), time(textured)))
        .unzip();
    (Times::median(&a), Times::median(&b))
}

fn main() {
    let args = args();
    let dir = std::env::temp_dir().join(format!("caustic-texture-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let loadavg = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "160x120, {} spp, 1 thread, median of {} renders; load average before: {}",
        args.spp,
        args.runs,
        loadavg.trim()
    );
    let (plain, _) = load(&dir, "plain", PLAIN, &args);
    println!(
        "| texture | JPEG | load (decode) | untextured: CPU (wall) | textured: CPU (wall) | \
         textured / untextured, CPU (wall) |"
    );
    println!("|---|---|---|---|---|---|");
    let ms = |t: Times| match t.cpu {
        Some(cpu) => format!("{cpu:.1} ms ({:.1} ms)", t.wall),
        None => format!("– ({:.1} ms)", t.wall),
    };
    for &size in &args.sizes {
        let texture = write_texture(&dir, size);
        let bytes = std::fs::metadata(&texture).map_or(0, |m| m.len());
        let (scene, load_ms) = load(
            &dir,
            &format!("textured_{size}"),
            &textured(&texture),
            &args,
        );
        let (untextured, time) = race(&plain, &scene, &args);
        let cpu_ratio = untextured
            .cpu
            .zip(time.cpu)
            .map_or("–".to_string(), |(a, b)| format!("{:.2}×", b / a));
        println!(
            "| {size}² | {:.1} MB | {load_ms:.0} ms | {} | {} | {cpu_ratio} ({:.2}×) |",
            bytes as f64 / 1e6,
            ms(untextured),
            ms(time),
            time.wall / untextured.wall
        );
        drop(scene);
        let _ = std::fs::remove_file(&texture);
    }
    let loadavg = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("load average after: {}", loadavg.trim());
    let _ = std::fs::remove_dir_all(&dir);
}
