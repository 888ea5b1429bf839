//! Bad input of every reader class, the limits of the formats, the memory check and the output
//! protections, through the command line as a user meets them: exit code 2, a message that
//! names the file (and the line, where there is one) and the limit, and no file left behind.
//! See docs/reliability.md.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty directory for one test, under cargo's scratch directory for tests.
fn scratch(name: &str) -> PathBuf {
    crate::support::fresh_dir(&format!("reliability-{name}"))
}

/// [`scratch`] holding `contents` as the file `file`: the folder and the file's path.
fn scratch_with(name: &str, file: &str, contents: impl AsRef<[u8]>) -> (PathBuf, PathBuf) {
    crate::support::fresh_dir_with(&format!("reliability-{name}"), file, contents)
}

fn caustic(args: &[&std::ffi::OsStr], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_caustic"));
    command.args(args);
    for (k, v) in env {
        command.env(k, v);
    }
    command.output().expect("the binary runs")
}

/// `caustic render SCENE -o OUTPUT EXTRA...`.
fn render(scene: &Path, output: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&std::ffi::OsStr> = vec![
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        output.as_os_str(),
    ];
    args.extend(extra.iter().map(std::ffi::OsStr::new));
    caustic(&args, &[])
}

/// Checks that `out` failed on bad input with every one of `words` in its message, and that
/// the directory holds only `expected` files afterwards (nothing written, no temporary left).
#[track_caller]
fn assert_refused(out: &Output, dir: &Path, expected: usize, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "stderr: {stderr}");
    crate::common::assert_says(&stderr, words);
    let files: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().collect();
    assert_eq!(files.len(), expected, "files left: {files:?}");
}

/// The photon count a refusal names as the largest that fits: `at most FLAG N`.
#[track_caller]
fn count_that_fits(out: &Output, flag: &str) -> u64 {
    let stderr = String::from_utf8_lossy(&out.stderr);
    stderr
        .split(&format!("at most {flag} "))
        .nth(1)
        .and_then(|s| s.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|n| n.parse::<u64>().ok())
        .unwrap_or_else(|| panic!("no `at most {flag} N` in: {stderr}"))
}

/// Writes the mesh `file` (`bytes`) and a scene whose floor it is into `dir`: the render is
/// refused with every one of `words`, nothing written besides the two.
#[track_caller]
fn assert_mesh_refused(dir: &Path, file: &str, bytes: impl AsRef<[u8]>, words: &[&str]) {
    std::fs::write(dir.join(file), bytes).unwrap();
    let scene = crate::support::write_in(dir, "scene.toml", scene_with_mesh(Some(file)));
    let out = render(&scene, &dir.join("out.png"), &[]);
    assert_refused(&out, dir, 2, words);
}

/// A floor under the glass ball of [`scene_with_mesh`], for the caustic photons to land on.
const FLOOR: &str =
    "\n[[shapes]]\ntype = \"plane\"\npoint = [0.0, -1.0, 0.0]\nmaterial = \"floor\"\n";

/// The memory limit the refusal tests set through `CAUSTIC_MEMORY_LIMIT=200M`.
const LIMIT_200_MIB: caustic::memory::MemoryLimit = caustic::memory::MemoryLimit {
    bytes: 200 << 20,
    source: caustic::memory::LimitSource::Environment,
};

/// `caustic render SCENE -o OUTPUT FLAG 4000000000 --passes 2` under a 200 MiB limit: refused
/// (nothing written), naming the estimate, the limit, and the largest `FLAG` count that fits.
#[track_caller]
fn refused_at_200_mib(dir: &Path, scene: &Path, output: &Path, flag: &str, words: &[&str]) -> u64 {
    let args: Vec<&std::ffi::OsStr> = vec![
        "render".as_ref(),
        scene.as_os_str(),
        "-o".as_ref(),
        output.as_os_str(),
        flag.as_ref(),
        "4000000000".as_ref(),
        "--passes".as_ref(),
        "2".as_ref(),
    ];
    let out = caustic(&args, &[("CAUSTIC_MEMORY_LIMIT", "200M")]);
    let at_most = format!("at most {flag}");
    let mut all = vec!["scene.toml", "needs about", &at_most, "--force"];
    all.extend(words);
    assert_refused(&out, dir, 1, &all);
    count_that_fits(&out, flag)
}

/// A small valid scene whose floor is the mesh `file` if given.
fn scene_with_mesh(file: Option<&str>) -> String {
    let mut s = String::from(
        "[camera]\nposition = [0.0, 2.0, 8.0]\nlook_at = [0.0, 0.0, 0.0]\nwidth = 16\nheight = 12\n\n\
         [render]\nphotons = 1000\n\n\
         [[lights]]\ntype = \"point\"\nposition = [0.0, 6.0, 0.0]\nenergy = 10.0\n\n\
         [materials.floor]\ndiffuse = 0.8\n\n\
         [materials.glass]\ntransparency = 0.9\nrefractive_index = 1.5\n\n\
         [[shapes]]\ntype = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"glass\"\n",
    );
    if let Some(file) = file {
        s += &format!("\n[[shapes]]\ntype = \"mesh\"\nfile = \"{file}\"\nmaterial = \"floor\"\n");
    }
    s
}

#[test]
fn a_bad_toml_scene_is_refused_at_its_line() {
    let text = scene_with_mesh(None).replace("radius = 1.0", "radius = -1.0");
    let (dir, scene) = scratch_with("toml", "bad.toml", text);
    let out = render(&scene, &dir.join("out.png"), &[]);
    assert_refused(&out, &dir, 1, &["bad.toml:25:", "shapes[0].radius"]);
}

#[test]
fn a_bad_mitsuba_scene_is_refused_at_its_line() {
    let text = "<scene version=\"3.0.0\">\n  <shape type=\"sphere\">\n    \
                <float name=\"radius\" value=\"-2\"/>\n  </shape>\n</scene>\n";
    let (dir, scene) = scratch_with("xml", "bad.xml", text);
    let out = render(&scene, &dir.join("out.exr"), &[]);
    assert_refused(&out, &dir, 1, &["bad.xml:3:", "radius"]);
}

#[test]
fn a_bad_obj_mesh_is_refused_at_its_line() {
    let dir = scratch("obj");
    assert_mesh_refused(
        &dir,
        "floor.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 zero\nf 1 2 3\n",
        &["scene.toml:", "shapes[1].file", "floor.obj:3:"],
    );
}

#[test]
fn a_bad_ply_mesh_is_refused_at_its_line() {
    let dir = scratch("ply");
    let ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
               property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
               end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
    assert_mesh_refused(&dir, "floor.ply", ply, &["floor.ply:13:", "vertex 7"]);
}

#[test]
fn a_ply_header_over_the_vertex_limit_is_refused_at_its_line() {
    let dir = scratch("ply-limit");
    let ply = "ply\nformat binary_little_endian 1.0\ncomment huge\nelement vertex 4000000000\n\
               property float x\nproperty float y\nproperty float z\nelement face 1\n\
               property list uchar int vertex_indices\nend_header\n";
    assert_mesh_refused(
        &dir,
        "huge.ply",
        ply,
        &["huge.ply:4:", "4000000000 vertices", "at most 100_000_000"],
    );
}

#[test]
fn a_ply_header_claiming_more_than_the_file_holds_is_refused() {
    let dir = scratch("ply-short");
    let ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n\
               property float y\nproperty float z\nelement face 90000000\n\
               property list uchar int vertex_indices\nend_header\n";
    let mut bytes = ply.as_bytes().to_vec();
    bytes.extend([0u8; 36]);
    // Refused from the header's count (the message names it), before anything is allocated
    // for 90 million faces.
    assert_mesh_refused(
        &dir,
        "short.ply",
        bytes,
        &["short.ply:7:", "90000000 entries"],
    );
}

#[test]
fn too_many_lights_are_refused_at_the_first_one_too_many() {
    let dir = scratch("lights");
    let mut text = scene_with_mesh(None);
    let lights_before = text.matches('\n').count();
    for _ in 0..10_001 {
        text += "\n[[lights]]\ntype = \"point\"\nposition = [0.0, 6.0, 0.0]\nenergy = 1.0\n";
    }
    let scene = crate::support::write_in(&dir, "many.toml", text);
    let out = render(&scene, &dir.join("out.png"), &[]);
    // One light in the base scene, so the 10 000th added is lights[10000]: each takes 5 lines.
    let line = lights_before + 2 + 9_999 * 5;
    assert_refused(
        &out,
        &dir,
        1,
        &[&format!("many.toml:{line}:"), "lights[10000]", "10_000"],
    );
}

#[test]
fn a_scene_file_over_the_size_limit_is_refused_unread() {
    let dir = scratch("size");
    let scene = dir.join("big.toml");
    // Sparse: 65 MiB that take no disk space and are never read.
    std::fs::File::create(&scene)
        .unwrap()
        .set_len(65 << 20)
        .unwrap();
    // Refused by its size (the message says so), before it is read.
    let out = render(&scene, &dir.join("out.png"), &[]);
    assert_refused(&out, &dir, 1, &["big.toml:1:1:", "larger than 64 MiB"]);
}

/// A bad EXR and a bad PFM given to `caustic compare`: exit 2, the file named.
#[test]
fn bad_input_images_are_refused_with_the_file_named() {
    let dir = scratch("images");
    let good = dir.join("good.pfm");
    let mut pfm = b"PF\n2 1\n-1.0\n".to_vec();
    pfm.extend([0u8; 24]);
    std::fs::write(&good, &pfm).unwrap();
    let cases: [(&str, Vec<u8>, &str); 4] = [
        (
            "bad.exr",
            b"v/1\x01 not an exr".to_vec(),
            "not a valid OpenEXR file",
        ),
        (
            "short.pfm",
            b"PF\n2 1\n-1.0\n\0\0".to_vec(),
            "holds 24 bytes of data, found 2",
        ),
        (
            "huge.pfm",
            b"PF\n100000 100000\n-1.0\n".to_vec(),
            "at most 16384 pixels wide",
        ),
        (
            "nan.pfm",
            {
                let mut p = b"PF\n1 1\n-1.0\n".to_vec();
                p.extend(f32::NAN.to_le_bytes());
                p.extend([0u8; 8]);
                p
            },
            "pixel (0, 0) is not finite",
        ),
    ];
    for (name, bytes, message) in cases {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        let out = caustic(
            &["compare".as_ref(), path.as_os_str(), good.as_os_str()],
            &[],
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(
            stderr.contains(name) && stderr.contains(message),
            "{name}: {stderr}"
        );
    }
    let out = caustic(
        &["compare".as_ref(), good.as_os_str(), good.as_os_str()],
        &[],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_photon_count_that_cannot_fit_is_refused_with_the_estimate() {
    let (dir, scene) = scratch_with("memory", "scene.toml", scene_with_mesh(None) + FLOOR);
    let output = dir.join("out.png");
    let words = ["200 MiB", "CAUSTIC_MEMORY_LIMIT"];
    let fits = refused_at_200_mib(&dir, &scene, &output, "--photons", &words);
    // The largest count it names does fit.
    let mut s = caustic::io::scene::load_scene(&scene).unwrap();
    let limit = LIMIT_200_MIB;
    s.settings.photons = fits;
    assert!(caustic::memory::check_run(&s, Some(2), Some(limit)).is_ok());
    s.settings.photons = fits + fits / 50 + 1;
    assert!(caustic::memory::check_run(&s, Some(2), Some(limit)).is_err());

    // The check is of the estimate, before any photon of the render is traced or stored.
    s.settings.photons = 4_000_000_000;
    let refused = caustic::memory::check_run(&s, Some(2), Some(limit)).unwrap_err();
    assert!(refused.estimate.peak_bytes > 200 << 20);
}

/// The refusal names what is too large (issue 16): each part of the peak with its size, and
/// when not even a render without caustic photons fits, its largest part or the limit itself.
#[test]
fn a_refusal_names_the_size_of_every_part_and_what_does_not_fit() {
    let (dir, scene) = scratch_with("memory-parts", "scene.toml", scene_with_mesh(None) + FLOOR);
    let output = dir.join("out.png");
    let refuse = |limit: &str, extra: &[&str]| {
        let mut args: Vec<&std::ffi::OsStr> = vec![
            "render".as_ref(),
            scene.as_os_str(),
            "-o".as_ref(),
            output.as_os_str(),
            "--integrator".as_ref(),
            "photon-mapping".as_ref(),
            "--photons".as_ref(),
            "4000000000".as_ref(),
        ];
        args.extend(extra.iter().map(std::ffi::OsStr::new));
        let out = caustic(&args, &[("CAUSTIC_MEMORY_LIMIT", limit)]);
        assert_refused(&out, &dir, 1, &["scene.toml", "--force to render anyway"]);
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    // The photons are too many: their bytes beside the limit, and each other part.
    let stderr = refuse("200M", &[]);
    crate::common::assert_says(
        &stderr,
        &[
            "more than the 200 MiB this process may use (CAUSTIC_MEMORY_LIMIT): 4000000000 caustic \
         photons (--photons) take ",
            "GiB, the image (16x12 pixels) ",
            "the global map of 250000 photons (--global-photons) ",
            ", the scene ",
            "the program 10 MiB; at most --photons ",
        ],
    );
    // A global map too large for the limit on its own is named, with what to change.
    let stderr = refuse("100M", &["--global-photons", "40000000"]);
    assert!(
        stderr.contains("no photon count fits: without caustic photons the render still needs")
            && stderr.contains(
                "its largest part is the global map of 40000000 photons (--global-photons) at"
            )
            && stderr.contains(
                "use fewer --global-photons (or --global-map false) or a larger \
                                CAUSTIC_MEMORY_LIMIT"
            ),
        "{stderr}"
    );
    // A limit under the program itself is what is wrong.
    let stderr = refuse("8M", &[]);
    assert!(
        stderr.contains(
            "more than the 8 MiB, and the program alone needs 10 MiB: use a larger \
                         CAUSTIC_MEMORY_LIMIT, or --force to render anyway"
        ),
        "{stderr}"
    );
}

/// A progressive render holds one pass's photons at a time: the check is of a pass, and
/// names the per-pass count that fits.
#[test]
fn a_progressive_pass_that_cannot_fit_is_refused_naming_photons_per_pass() {
    let dir = scratch("memory-progressive");
    let scene = dir.join("scene.toml");
    let text = scene_with_mesh(None).replace(
        "[render]\nphotons = 1000\n",
        "[render]\nintegrator = \"progressive\"\n",
    ) + FLOOR;
    std::fs::write(&scene, text).unwrap();
    let output = dir.join("out.exr");
    let fits = refused_at_200_mib(&dir, &scene, &output, "--photons-per-pass", &[]);
    let mut s = caustic::io::scene::load_scene(&scene).unwrap();
    let limit = LIMIT_200_MIB;
    s.settings.photons_per_pass = Some(fits);
    assert!(caustic::memory::check_run(&s, Some(2), Some(limit)).is_ok());
    s.settings.photons_per_pass = Some(fits + fits / 50 + 1);
    assert!(caustic::memory::check_run(&s, Some(2), Some(limit)).is_err());
    // The progressive pass's photons, not `photons`, are what the estimate scales with.
    s.settings.photons = 4_000_000_000;
    s.settings.photons_per_pass = Some(1000);
    assert!(caustic::memory::check_run(&s, Some(2), Some(limit)).is_ok());
}

/// The estimate counts the texels of the scene's textures, each image once it is decoded
/// (32-bit floats a channel), in the same process that renders it.
#[test]
fn the_estimate_counts_the_scenes_textures() {
    let dir = scratch("memory-textures");
    let (w, h) = (64u32, 32u32);
    image::RgbImage::from_fn(w, h, |x, y| image::Rgb([(x * 4) as u8, (y * 8) as u8, 128]))
        .save(dir.join("wood.png"))
        .unwrap();
    let scene = crate::support::write_in(
        &dir,
        "scene.xml",
        r#"<scene version="3.0.0">
  <sensor type="perspective">
    <transform name="to_world"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="12"/></film>
  </sensor>
  <emitter type="point"><point name="position" x="0" y="0" z="3"/></emitter>
  <shape type="rectangle">
    <bsdf type="diffuse">
      <texture type="bitmap" name="reflectance"><string name="filename" value="wood.png"/></texture>
    </bsdf>
  </shape>
</scene>"#,
    );
    let out = render(&scene, &dir.join("out.exr"), &["--json", "--passes", "1"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let estimate = &report["memory"]["estimate"];
    // An 8-bit image is held as its codes: a byte a channel.
    assert_eq!(
        estimate["textures_bytes"].as_u64(),
        Some(u64::from(w * h) * 3),
        "{estimate}"
    );
}

#[test]
fn the_output_may_not_be_an_input_or_a_directory() {
    let dir = scratch("outputs");
    let obj = "v -5 -1 -5\nv 5 -1 -5\nv 0 -1 5\nf 1 3 2\n";
    crate::support::write_in(&dir, "floor.obj", obj);
    // A scene file whose name is an image's: any name but .xml is read as TOML.
    let scene = dir.join("scene.exr");
    let text = scene_with_mesh(Some("floor.obj"));
    std::fs::write(&scene, &text).unwrap();
    let sub = dir.join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::hard_link(&scene, dir.join("link.pfm")).unwrap();
    for (output, words) in [
        (
            sub.join("../scene.exr"),
            vec!["would overwrite the input file", "scene.exr"],
        ),
        (
            dir.join("link.pfm"),
            vec!["would overwrite the input file", "scene.exr"],
        ),
        (sub.clone(), vec!["is a directory"]),
    ] {
        let out = render(&scene, &output, &["--photons", "100"]);
        assert_refused(&out, &dir, 4, &words);
        assert!(std::fs::read_dir(&sub).unwrap().next().is_none());
    }
    assert_eq!(std::fs::read_to_string(&scene).unwrap(), text);
    // The mesh is an input too.
    let loaded = caustic::io::scene::load_scene(&scene).unwrap();
    let inputs = caustic::io::output::input_files(&loaded, Some(&scene));
    assert_eq!(inputs, vec![scene.clone(), dir.join("floor.obj")]);
    assert!(caustic::io::output::check_output(&dir.join("floor.obj"), &inputs).is_err());
    // And a render beside them works.
    let out = render(&scene, &dir.join("out.pfm"), &["--photons", "100"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
