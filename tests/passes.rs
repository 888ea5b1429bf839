//! Renders in passes, end to end through the command line and the library: parts and their
//! merge, the checks that refuse parts of different renders, thread-count independence, the
//! time budget and error target, signals and checkpoints.

use crate::support::{SMALL, caustic, caustic_succeeds};
use caustic::io::image::{read_exr_header, read_exr_layers};
use caustic::io::part::{PartHeader, read_part};
use caustic::render::RenderOptions;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    crate::support::fresh_dir(&format!("passes-{name}"))
}

/// `caustic render seed-spheres-pbr SMALL -o OUT EXTRA`, which must succeed.
fn render(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["render", "seed-spheres-pbr", "-o", out.to_str().unwrap()];
    args.extend_from_slice(SMALL);
    args.extend_from_slice(extra);
    caustic_succeeds(&args)
}

fn merge(out: &Path, parts: &[PathBuf]) -> Output {
    let mut args = vec!["merge".to_string()];
    args.extend(parts.iter().map(|p| p.to_str().unwrap().to_string()));
    args.extend(["-o".into(), out.to_str().unwrap().into()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    caustic(&args)
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

#[track_caller]
fn assert_close(a: f32, b: f32, what: &str) {
    assert!(
        (a - b).abs() <= 2e-6 * a.abs().max(b.abs()) + 1e-12,
        "{what}: {a} against {b}"
    );
}

#[test]
fn merging_any_split_of_the_passes_gives_the_single_run() {
    let dir = scratch("splits");
    let whole = dir.join("whole.exr");
    render(&whole, &["--passes", "6", "--pass-range", "0..6"]);
    let (_, reference) = read_part(&whole).unwrap();
    // The plain render of the same passes is the same image.
    let plain = dir.join("plain.exr");
    render(&plain, &["--passes", "6"]);
    assert_eq!(read_exr_layers(&plain).unwrap().image, reference.mean);

    let splits: [&[(u32, u32)]; 4] = [
        &[(0, 3), (3, 6)],
        &[(0, 1), (1, 6)],
        &[(4, 6), (0, 2), (2, 4)],
        &[(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 6)],
    ];
    for (s, split) in splits.iter().enumerate() {
        let parts: Vec<PathBuf> = split
            .iter()
            .map(|&(a, b)| {
                let part = dir.join(format!("split{s}-{a}-{b}.exr"));
                render(
                    &part,
                    &["--passes", "6", "--pass-range", &format!("{a}..{b}")],
                );
                part
            })
            .collect();
        let merged = dir.join(format!("merged{s}.exr"));
        let o = merge(&merged, &parts);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (header, stats) = read_part(&merged).unwrap();
        assert_eq!((header.range, header.planned), (0..6, 6));
        assert_eq!(stats.passes, 6);
        for (i, (a, b)) in stats
            .mean
            .pixels
            .iter()
            .zip(&reference.mean.pixels)
            .enumerate()
        {
            for c in 0..3 {
                assert_close(a[c], b[c], &format!("split {split:?}, pixel {i}"));
                assert_close(
                    stats.sqdev[i][c],
                    reference.sqdev[i][c],
                    &format!("split {split:?}, sqdev of pixel {i}"),
                );
            }
        }
        let (ea, eb) = (header.error_estimate.unwrap(), {
            let (h, _) = read_part(&whole).unwrap();
            h.error_estimate.unwrap()
        });
        assert!((ea - eb).abs() <= 1e-6 * eb, "{ea} against {eb}");
    }
}

/// Renders a part of `scene` (a path or built-in name) to `dir/name.exr`.
fn part(dir: &Path, name: &str, scene: &str, range: &str, extra: &[&str]) -> PathBuf {
    let out = dir.join(format!("{name}.exr"));
    let mut args = vec!["render", scene, "-o", out.to_str().unwrap()];
    args.extend_from_slice(SMALL);
    args.extend_from_slice(&["--passes", "6", "--pass-range", range]);
    args.extend_from_slice(extra);
    let o = caustic(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

#[track_caller]
fn assert_refused(dir: &Path, parts: &[PathBuf], words: &[&str]) {
    let out = dir.join("merged.exr");
    let o = merge(&out, parts);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "stderr: {stderr}");
    crate::common::assert_says(&stderr, words);
    assert!(!out.exists(), "a merged image was written");
}

#[test]
fn parts_of_different_renders_overlapping_or_missing_are_refused_naming_the_files() {
    let dir = scratch("refused");
    let a = part(&dir, "a", "seed-spheres-pbr", "0..3", &[]);
    let b = part(&dir, "b", "seed-spheres-pbr", "3..6", &[]);
    let name = |p: &PathBuf| p.display().to_string();

    // Another scene: the seed scene with its light moved.
    let source = caustic::scenes::find("seed-spheres-pbr").unwrap().source;
    let moved = crate::support::write_in(
        &dir,
        "moved.toml",
        source.replace("position = [0.0, 19.0, 0.0]", "position = [0.0, 18.0, 0.0]"),
    );
    assert_ne!(std::fs::read_to_string(&moved).unwrap(), source);
    let other_scene = part(&dir, "other-scene", moved.to_str().unwrap(), "3..6", &[]);
    assert_refused(
        &dir,
        &[a.clone(), other_scene.clone()],
        &[&name(&a), &name(&other_scene), "different scenes"],
    );

    // Beside `a`, a part of the same scene (file, range, options) and why it does not fit.
    let others: [(&str, &str, &[&str], &str); 3] = [
        (
            "other-settings",
            "3..6",
            &["--gather-count", "20"],
            "different settings",
        ),
        (
            "other-seed",
            "3..6",
            &["--seed", "1"],
            "different seeds (0 and 1)",
        ),
        ("overlapping", "2..6", &[], "overlap"),
    ];
    for (file, range, extra, why) in others {
        let other = part(&dir, file, "seed-spheres-pbr", range, extra);
        assert_refused(
            &dir,
            &[a.clone(), other.clone()],
            &[&name(&a), &name(&other), why],
        );
    }
    assert_refused(
        &dir,
        &[a.clone(), a.clone(), b.clone()],
        &[&name(&a), "overlap"],
    );

    let late = part(&dir, "late", "seed-spheres-pbr", "4..6", &[]);
    assert_refused(
        &dir,
        &[late.clone(), a.clone()],
        &["passes 3..4 are missing", &name(&a), &name(&late)],
    );
    assert_refused(
        &dir,
        std::slice::from_ref(&a),
        &["passes 3..6 are missing", "plans 6 passes", &name(&a)],
    );
    assert_refused(
        &dir,
        std::slice::from_ref(&b),
        &["passes 0..3 are missing", &name(&b)],
    );

    // An image that is not a part, and an output that is an input.
    let plain = dir.join("plain.exr");
    render(&plain, &["--passes", "2"]);
    assert_refused(
        &dir,
        &[a.clone(), plain.clone()],
        &[&name(&plain), "not a part", "--pass-range"],
    );
    let before = std::fs::read(&b).unwrap();
    let o = merge(&b, &[a.clone(), b.clone()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("overwrite an input"));
    assert_eq!(
        std::fs::read(&b).unwrap(),
        before,
        "the input part was changed"
    );

    // And the good pair merges.
    let good = dir.join("good.exr");
    assert!(merge(&good, &[b, a]).status.success());
}

#[test]
fn images_are_bit_identical_on_one_and_two_threads() {
    let dir = scratch("threads");
    let mut images = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.join(format!("t{threads}.exr"));
        let err = dir.join(format!("e{threads}.exr"));
        render(
            &out,
            &[
                "--passes",
                "3",
                "--pass-range",
                "0..3",
                "--threads",
                threads,
                "--error-image",
                err.to_str().unwrap(),
            ],
        );
        let (_, stats) = read_part(&out).unwrap();
        images.push((stats, read_exr_layers(&err).unwrap().image));
    }
    assert_eq!(images[0], images[1]);
    // And through the library.
    let (one, two) = crate::common::two_passes_on_one_and_two_threads(&small_scene());
    assert_eq!(
        one.outcome.accumulator.statistics(),
        two.outcome.accumulator.statistics()
    );
}

fn small_scene() -> caustic::scene::Scene {
    let source = caustic::scenes::find("seed-spheres-pbr").unwrap().source;
    let mut scene =
        caustic::io::scene::toml::parse(source, Path::new("seed-spheres-pbr.toml")).unwrap();
    scene.camera.width = 32;
    scene.camera.height = 24;
    scene.settings.samples_per_pixel = 1;
    scene.settings.photons = 3000;
    scene.settings.global_photons = 1500;
    scene.settings.final_gather_rays = 1;
    scene
}

#[test]
fn a_time_budget_and_an_error_target_stop_the_render() {
    let dir = scratch("stops");
    let out = dir.join("timed.exr");
    let o = render(&out, &["--time", "0.4", "--json"]);
    let j = json(&o);
    assert_eq!(j["stopped"], "time", "{j}");
    let passes = j["passes"].as_u64().unwrap();
    assert!(passes >= 2, "{j}");
    let total = j["times"]["total_ms"].as_f64().unwrap();
    let pass = j["times"]["pass_mean_ms"].as_f64().unwrap();
    // The budget is overrun by at most what of a pass cannot be dropped (its photon
    // tracing) and the machine's scheduling: a pass here takes milliseconds.
    assert!(total <= 400.0 + pass + 50.0, "{j}");
    assert_eq!(
        read_exr_header(&out)
            .unwrap()
            .attributes
            .iter()
            .find(|(k, _)| k == "caustic.pass_end")
            .map(|(_, v)| v.clone()),
        Some(caustic::io::image::Attribute::Int(passes as i32))
    );

    // A loose target stops at the minimum number of passes the estimate needs.
    let o = render(&dir.join("until.exr"), &["--until", "0.9", "--json"]);
    let j = json(&o);
    assert_eq!(j["stopped"], "error-target", "{j}");
    assert_eq!(j["passes"], 8, "{j}");
    assert!(j["error_estimate"].as_f64().unwrap() <= 0.9, "{j}");
    assert!(j["radius"].as_f64().unwrap() > 0.0, "{j}");
    // A target out of reach stops at --passes.
    let o = render(
        &dir.join("capped.exr"),
        &["--until", "1e-6", "--passes", "9", "--json"],
    );
    let j = json(&o);
    assert_eq!(
        (j["stopped"].as_str(), j["passes"].as_u64()),
        (Some("completed"), Some(9)),
        "{j}"
    );
}

/// The estimate against the truth it estimates, on real renders: the error of the mean of 8
/// passes against the mean of 64 (which contains them: the expected RMSE between the two is
/// `sqrt(7/8)` of the 8-pass standard error).
#[test]
fn the_estimate_tracks_the_error_against_many_more_passes() {
    let scene = small_scene();
    let mut eight = None;
    let done = RenderOptions::new()
        .passes(64)
        .render_with(&scene, |u| {
            if u.accumulator.passes() == 8 {
                eight = Some((u.accumulator.image(), u.error_estimate.unwrap()));
            }
        })
        .unwrap();
    let (image, estimate) = eight.unwrap();
    let reference = done.image();
    let lum = caustic::color::luminance;
    let n = image.pixels.len() as f64;
    let rmse = (image
        .pixels
        .iter()
        .zip(&reference.pixels)
        .map(|(a, b)| ((lum(*a) - lum(*b)) as f64).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    let mean = reference.pixels.iter().map(|p| lum(*p) as f64).sum::<f64>() / n;
    let measured = rmse / mean;
    let expected = estimate * (7.0f64 / 8.0).sqrt();
    let ratio = measured / expected;
    assert!(
        (1.0 / 1.5..=1.5).contains(&ratio),
        "measured {measured}, estimated {expected}"
    );
}

/// Waits until `pid` has a handler for SIGINT (bit 1 of SigCgt in /proc), so that a signal
/// sent next reaches the handler and not the default action.
fn wait_for_handler(pid: u32) {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(30) {
        let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
        let caught = status
            .lines()
            .find_map(|l| l.strip_prefix("SigCgt:"))
            .and_then(|v| u64::from_str_radix(v.trim(), 16).ok())
            .unwrap_or(0);
        if caught & (1 << (libc::SIGINT - 1)) != 0 {
            return;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    panic!("no SIGINT handler after 30 s");
}

/// Starts `caustic render seed-spheres-pbr -o OUT ARGS`.
fn spawn(out: &Path, args: &[&str]) -> std::process::Child {
    let args = [
        &["render", "seed-spheres-pbr", "-o", out.to_str().unwrap()],
        args,
    ]
    .concat();
    Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(&args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn signal(child: &std::process::Child, signal: i32) {
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
}

fn no_temporaries(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

#[test]
fn sigint_and_sigterm_write_the_passes_done_and_exit_3() {
    for (name, sig) in [("sigint", libc::SIGINT), ("sigterm", libc::SIGTERM)] {
        let dir = scratch(name);
        let out = dir.join("out.exr");
        // Endless passes, a checkpoint after each: the file appears after the first.
        let child = spawn(
            &out,
            &[
                SMALL,
                &[
                    "--passes",
                    "1000000",
                    "--pass-range",
                    "0..1000000",
                    "--checkpoint",
                    "0",
                ],
            ]
            .concat(),
        );
        let start = Instant::now();
        while !out.exists() {
            assert!(start.elapsed() < Duration::from_secs(60), "no checkpoint");
            std::thread::sleep(Duration::from_millis(5));
        }
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{stderr}");
        assert!(stderr.contains("interrupted: wrote"), "{stderr}");
        let (header, stats): (PartHeader, _) = read_part(&out).unwrap();
        assert!(
            header.range.end >= 1 && header.range.start == 0,
            "{header:?}"
        );
        assert_eq!(stats.passes, u64::from(header.range.end));
        assert!(stats.mean.pixels.iter().all(|p| p.is_finite()));
        assert!(
            stderr.contains(&format!("with the {} passes done", header.range.end)),
            "{stderr}"
        );
        no_temporaries(&dir);
    }
}

#[test]
fn a_second_signal_stops_at_once_and_writes_nothing() {
    let dir = scratch("second-signal");
    let out = dir.join("out.exr");
    // One long pass: the first signal lets it finish, the second stops at once.
    let child = spawn(
        &out,
        &[
            "--integrator",
            "photon-mapping",
            "--passes",
            "1",
            "--spp",
            "4096",
            "--width",
            "64",
            "--height",
            "48",
        ],
    );
    wait_for_handler(child.id());
    signal(&child, libc::SIGINT);
    std::thread::sleep(Duration::from_millis(50));
    signal(&child, libc::SIGINT);
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("nothing written"), "{stderr}");
    assert!(!out.exists());
    no_temporaries(&dir);
}

#[test]
fn checkpoints_replace_the_output_atomically() {
    let dir = scratch("checkpoints");
    let out = dir.join("out.exr");
    let mut child = spawn(
        &out,
        &[
            SMALL,
            &[
                "--passes",
                "40",
                "--pass-range",
                "0..40",
                "--checkpoint",
                "0",
            ],
        ]
        .concat(),
    );
    let mut seen = Vec::new();
    let mut reads = 0;
    loop {
        let finished = child.try_wait().unwrap().is_some();
        if out.exists() {
            // Every read finds a whole image: never a file half written.
            let (header, stats) = read_part(&out).expect("a whole part at every moment");
            assert_eq!(stats.passes, u64::from(header.range.end));
            if seen.last() != Some(&header.range.end) {
                seen.push(header.range.end);
            }
            reads += 1;
        }
        if finished {
            break;
        }
    }
    assert!(child.wait().unwrap().success());
    assert!(
        seen.windows(2).all(|w| w[0] < w[1]),
        "pass counts went back: {seen:?}"
    );
    assert!(seen.len() >= 2, "saw only {seen:?} in {reads} reads");
    assert_eq!(seen.last(), Some(&40));
    no_temporaries(&dir);
}

#[test]
fn bad_pass_options_are_refused_before_rendering() {
    let dir = scratch("bad-options");
    let out = dir.join("out.png");
    let cases: [(&[&str], &str); 7] = [
        (&["--pass-range", "4..2"], "holds no pass"),
        (&["--pass-range", "0..4"], "must be .exr"),
        (&["--passes", "0"], "--passes must be between 1"),
        (&["--until=-1"], "--until must be"),
        (&["--time", "0"], "--time must be"),
        (
            &["--passes", "1", "--error-image", "e.exr"],
            "at least 2 passes",
        ),
        (&["--error-image", "e.png"], "must be .exr or .pfm"),
    ];
    for (extra, words) in cases {
        let mut args = vec!["render", "seed-spheres-pbr", "-o", out.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = caustic(&args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(
            stderr.contains(words),
            "{extra:?}: `{words}` not in {stderr}"
        );
        assert!(!out.exists());
    }
    let part = dir.join("part.exr");
    let mut args = vec!["render", "seed-spheres-pbr", "-o", part.to_str().unwrap()];
    args.extend_from_slice(&["--pass-range", "0..20"]);
    let o = caustic(&args);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("ends after the run's 16 passes"));
}

#[test]
fn the_scene_sets_the_default_pass_count() {
    let dir = scratch("scene-passes");
    let source = caustic::scenes::find("seed-spheres-pbr").unwrap().source;
    let scene = dir.join("three.toml");
    let with_passes = source.replace("passes = 16\n", "passes = 3\n");
    assert_ne!(with_passes, source);
    std::fs::write(&scene, with_passes).unwrap();
    let out = dir.join("out.exr");
    let mut args = vec![
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ];
    args.extend_from_slice(SMALL);
    let o = caustic(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["passes"], 3);
    args.extend_from_slice(&["--passes", "2"]);
    assert_eq!(json(&caustic(&args))["passes"], 2);
}

#[test]
fn scene_digests_are_stable_and_see_every_change() {
    use caustic::digest::scene_digest;
    let a = small_scene();
    let b = small_scene();
    assert_eq!(scene_digest(&a), scene_digest(&b));
    // The shipped file and its built-in twin are one scene.
    let mut file =
        caustic::io::scene::load_scene(Path::new("scenes/seed-spheres-pbr.toml")).unwrap();
    file.camera.width = 32;
    file.camera.height = 24;
    assert_eq!(scene_digest(&file), scene_digest(&a));
    // Rendering builds the acceleration structure: the digest does not see it.
    let _ = caustic::render::render(&a, &caustic::progress::Progress::hidden());
    assert_eq!(scene_digest(&a), scene_digest(&b));
    let mut moved = b.clone();
    moved.camera.position.x += 1e-3;
    assert_ne!(scene_digest(&moved), scene_digest(&b));
    // Meshes: every vertex counts, not only the summary their Debug prints.
    use caustic::geometry::shape::{Mesh, Shape};
    use caustic::geometry::{Transform, Vec3};
    let mut positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
    let indices = vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let with = |positions: Vec<Vec3>, instance: bool| {
        let mut s = b.clone();
        let mesh = Mesh::new(positions, None, indices.clone(), &Transform::default()).unwrap();
        let shape = if instance {
            let placed = caustic::geometry::shape::Instance::new(
                std::sync::Arc::new(Shape::Mesh(mesh)),
                Transform::default(),
            )
            .unwrap();
            Shape::Instance(placed)
        } else {
            Shape::Mesh(mesh)
        };
        s.objects.push(caustic::scene::Object::new(shape, 0));
        scene_digest(&s)
    };
    let before = with(positions.clone(), false);
    assert_eq!(before, with(positions.clone(), false));
    let instanced = with(positions.clone(), true);
    assert_ne!(before, instanced);
    positions[3].y += 1e-4;
    assert_ne!(before, with(positions.clone(), false));
    // A mesh placed by an instance is hashed by its data too.
    assert_ne!(instanced, with(positions, true));
}

/// The merge is streamed: its peak memory does not grow with the number of parts. Parts of
/// 1920×1080 (83 MB each uncompressed; parts are ZIP-compressed), 4 and then 16 of them. Heavy:
/// `cargo test --release --test integration passes::merge_memory -- --ignored`.
#[test]
#[ignore]
fn merge_memory_does_not_grow_with_the_number_of_parts() {
    let dir = scratch("merge-memory");
    let (w, h) = (1920u32, 1080u32);
    let write = |count: u32| crate::merge_scaling::write_parts(&dir, w, h, count);
    let mut peaks = Vec::new();
    for count in [4, 16] {
        let parts = write(count);
        let out = dir.join(format!("merged{count}.exr"));
        let mut args = vec!["merge", "-o", out.to_str().unwrap()];
        args.extend(parts.iter().map(|p| p.to_str().unwrap()));
        let (time, peak) = crate::common::measured(env!("CARGO_BIN_EXE_caustic"), &args);
        eprintln!(
            "{count} parts of {w}x{h}: {:.2} s ({:.0} ms a part), peak {:.0} MB",
            time.as_secs_f64(),
            time.as_secs_f64() * 1e3 / count as f64,
            peak as f64 / 1e6
        );
        peaks.push(peak);
        for p in parts {
            std::fs::remove_file(p).unwrap();
        }
    }
    assert!(
        peaks[1] as f64 <= 1.1 * peaks[0] as f64,
        "peak memory grew from {} to {} bytes",
        peaks[0],
        peaks[1]
    );
}

/// The progressive integrator renders through the same passes: its parts merge into its single
/// run, and the JSON reports its shrinking radius.
#[test]
fn progressive_parts_merge_into_the_single_run() {
    let dir = scratch("progressive");
    let progressive = [
        "--integrator",
        "progressive",
        "--photons-per-pass",
        "2000",
        "--passes",
        "8",
    ];
    let whole = dir.join("whole.exr");
    let o = render(
        &whole,
        &[&progressive[..], &["--pass-range", "0..8", "--json"]].concat(),
    );
    let radius_8 = json(&o)["radius"].as_f64().unwrap();
    let first = dir.join("first.exr");
    let o = render(
        &first,
        &[&progressive[..], &["--pass-range", "0..1", "--json"]].concat(),
    );
    let radius_1 = json(&o)["radius"].as_f64().unwrap();
    // r_8 = r_1 · 8^((α − 1)/2) with α = 2/3.
    let expected = radius_1 * 8f64.powf((2.0 / 3.0 - 1.0) / 2.0);
    assert!(
        (radius_8 / expected - 1.0).abs() < 1e-5,
        "{radius_8} against {expected}"
    );
    let rest = dir.join("rest.exr");
    render(
        &rest,
        &[&progressive[..], &["--pass-range", "1..8"]].concat(),
    );
    let merged = dir.join("merged.exr");
    let o = merge(&merged, &[rest, first]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (_, a) = read_part(&merged).unwrap();
    let (_, b) = read_part(&whole).unwrap();
    for (i, (x, y)) in a.mean.pixels.iter().zip(&b.mean.pixels).enumerate() {
        for c in 0..3 {
            assert_close(x[c], y[c], &format!("pixel {i}"));
        }
    }
}
