//! The progressive integrator against physics: no path counted twice or missed, the white
//! furnace, a caustic seen in a mirror, independence of passes and threads.

use caustic::color::{Rgb, luminance};
use caustic::film::Image;
use caustic::geometry::Vec3;
use caustic::integrator::progressive::Progressive;
use caustic::io::scene::toml as scene_toml;
use caustic::progress::Progress;
use caustic::render::render;
use caustic::scene::{Integrator, Scene};
use std::path::Path;

fn scene(text: &str) -> Scene {
    scene_toml::parse(text, Path::new("test.toml")).unwrap()
}

fn render_image(scene: &Scene) -> Image {
    render(scene, &Progress::hidden()).image
}

/// Mean luminance over the pixel rectangle `[x0, x1) × [y0, y1)`.
fn region_mean(image: &Image, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> f64 {
    let mut sum = 0.0;
    for y in y0..y1 {
        for x in x0..x1 {
            sum += f64::from(luminance(image.get(x, y)));
        }
    }
    sum / f64::from((x1 - x0) * (y1 - y0))
}

fn image_mean(image: &Image) -> f64 {
    region_mean(image, (0, 0, image.width, image.height))
}

/// A small room lit by a square area light, with a glass ball whose caustic lands on the
/// floor: path tracing alone can find the caustic (the light has an area), so it and the
/// caustic map must agree.
const ROOM: &str = r#"
[camera]
position = [0.0, 1.0, 3.2]
look_at = [0.0, 0.55, 0.0]
fov = 50.0
width = 48
height = 36
background = [0.0, 0.0, 0.0]

[render]
integrator = "progressive"
max_depth = 12

[materials.white]
type = "diffuse"
reflectance = [0.7, 0.7, 0.7]

[materials.red]
type = "diffuse"
reflectance = [0.7, 0.1, 0.1]

[materials.glass]
type = "dielectric"
int_ior = 1.5

[materials.black]
type = "diffuse"
reflectance = [0.0, 0.0, 0.0]

[[shapes]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
material = "white"

[[shapes]]
type = "plane"
point = [0.0, 0.0, -1.2]
normal = [0.0, 0.0, 1.0]
material = "red"

[[shapes]]
type = "plane"
point = [0.0, 2.2, 0.0]
normal = [0.0, -1.0, 0.0]
material = "white"

[[shapes]]
type = "sphere"
center = [0.15, 0.35, 0.0]
radius = 0.35
material = "glass"

[[shapes]]
type = "rectangle"
material = "black"
emission = [12.0, 12.0, 12.0]
size = [0.5, 0.5, 1.0]
transform = { rotate = [90.0, 0.0, 0.0], translate = [-0.3, 2.0, -0.2] }
"#;

#[test]
fn the_caustic_map_and_path_tracing_count_every_path_once() {
    let mut with_map = scene(ROOM);
    with_map.settings.passes = Some(96);
    let mut path_only = with_map.clone();
    path_only.settings.caustic_map = false;
    path_only.settings.passes = Some(384);
    let a = render_image(&with_map);
    let b = render_image(&path_only);
    let ratio = image_mean(&a) / image_mean(&b);
    assert!((ratio - 1.0).abs() < 0.01, "image means differ: {ratio}");
    // The caustic itself: the brightest 6×6 block of the floor under the ball in the
    // photon-mapped image, compared with the same block path traced.
    let mut best = (0.0, (0, 0, 0, 0));
    for y in 18..30 {
        for x in 12..36 {
            let r = (x, y, x + 6, y + 6);
            let m = region_mean(&a, r);
            if m > best.0 {
                best = (m, r);
            }
        }
    }
    let caustic = region_mean(&a, best.1) / region_mean(&b, best.1);
    // Counting the caustic twice (or not at all) would be off by its share of the block,
    // which is most of it.
    assert!(
        (caustic - 1.0).abs() < 0.06,
        "caustic block {:?}: {caustic}",
        best.1
    );
    let floor = region_mean(&a, (0, 30, 48, 36)) / region_mean(&b, (0, 30, 48, 36));
    assert!((floor - 1.0).abs() < 0.03, "floor near the camera: {floor}");
}

/// A camera inside a closed diffuse sphere of reflectance ρ = 0.5 and radius 1 with a point
/// light of intensity π at its centre sees L = (E/π)(ρ + ρ² + …) = ρ/(1 − ρ) = 1 everywhere
/// (E = I/R² = π).
#[test]
fn white_furnace_is_one() {
    let text = r#"
[camera]
position = [0.1, -0.2, 0.4]
look_at = [0.0, 0.0, -1.0]
fov = 70.0
width = 32
height = 24
background = [0.0, 0.0, 0.0]

[render]
integrator = "progressive"
passes = 64
max_depth = 64

[[lights]]
type = "point"
position = [0.0, 0.0, 0.0]
intensity = [3.14159265, 3.14159265, 3.14159265]

[materials.half]
type = "diffuse"
reflectance = [0.5, 0.5, 0.5]
two_sided = true

[[shapes]]
type = "sphere"
center = [0.0, 0.0, 0.0]
radius = 1.0
material = "half"
"#;
    let image = render_image(&scene(text));
    let mean = image_mean(&image);
    assert!((mean - 1.0).abs() < 0.01, "furnace mean {mean}");
    for p in &image.pixels {
        assert!(p.is_finite());
    }
}

/// The scene of the mirror test: a spot light shining down on a glass ball over a matte
/// floor; its cone misses everything but the ball and the floor around it.
fn mirror_scene(camera: (Vec3, Vec3), mirror: bool) -> Scene {
    let (position, look_at) = camera;
    let mirror_shape = if mirror {
        r#"
[materials.mirror]
type = "conductor"
reflectance = [0.8, 0.8, 0.8]

[[shapes]]
type = "rectangle"
material = "mirror"
size = [16.0, 16.0, 1.0]
transform = { translate = [0.0, 3.0, -4.0] }
"#
    } else {
        ""
    };
    let text = format!(
        r#"
[camera]
position = [{}, {}, {}]
look_at = [{}, {}, {}]
fov = 30.0
width = 40
height = 30
background = [0.0, 0.0, 0.0]

[render]
integrator = "progressive"
passes = 48

[[lights]]
type = "spot"
position = [0.0, 6.0, 0.0]
look_at = [0.0, 0.0, 0.0]
intensity = [40.0, 40.0, 40.0]
cutoff_angle = 30.0
beam_width = 30.0

[materials.floor]
type = "diffuse"
reflectance = [0.5, 0.5, 0.5]

[materials.glass]
type = "dielectric"
int_ior = 1.5

[[shapes]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
material = "floor"

[[shapes]]
type = "sphere"
center = [0.0, 1.0, 0.0]
radius = 1.0
material = "glass"
{mirror_shape}
"#,
        position.x, position.y, position.z, look_at.x, look_at.y, look_at.z
    );
    scene(&text)
}

/// A caustic seen in a flat mirror of reflectance 0.8 is the caustic seen directly times 0.8:
/// a camera behind the mirror's plane looking at the scene without the mirror sees what its
/// mirror image in front of the mirror sees in it, flipped left to right.
#[test]
fn a_caustic_seen_in_a_mirror_is_the_direct_one_times_its_reflectance() {
    // The mirror is the plane z = −4, facing +z. Direct camera at z = −10 (behind it, without
    // the mirror), looking at the caustic under the ball; its image in the mirror is at z = 2.
    let direct = render_image(&mirror_scene(
        (Vec3::new(0.0, 3.0, -10.0), Vec3::new(0.0, 0.0, 0.0)),
        false,
    ));
    let mirrored = render_image(&mirror_scene(
        (Vec3::new(0.0, 3.0, 2.0), Vec3::new(0.0, 0.0, -8.0)),
        true,
    ));
    let flipped = Image {
        pixels: (0..mirrored.pixels.len())
            .map(|i| {
                let (x, y) = (i as u32 % mirrored.width, i as u32 / mirrored.width);
                mirrored.get(mirrored.width - 1 - x, y)
            })
            .collect(),
        ..mirrored.clone()
    };
    // The caustic: the brightest 8×8 block of the direct view.
    let mut best = (0.0, (0, 0, 0, 0));
    for y in 0..22 {
        for x in 0..32 {
            let r = (x, y, x + 8, y + 8);
            let m = region_mean(&direct, r);
            if m > best.0 {
                best = (m, r);
            }
        }
    }
    let around = region_mean(&direct, (0, 0, 40, 30));
    assert!(
        best.0 > 3.0 * around,
        "a caustic stands out: {} vs {around}",
        best.0
    );
    let ratio = region_mean(&flipped, best.1) / best.0;
    assert!(
        (ratio - 0.8).abs() < 0.8 * 0.04,
        "mirrored caustic / direct = {ratio}"
    );
}

#[test]
fn radius_shrinks_as_the_schedule_says_and_passes_are_independent() {
    let mut s = scene(ROOM);
    s.settings.initial_radius = Some(0.1);
    let p = Progressive::new(&s);
    assert_eq!(p.radius(0), 0.1);
    // r_n² = r_1² n^(α − 1), α = 2/3: r_8 = r_1 · 8^(−1/6).
    assert!((p.radius(7) - 0.1 * 8f32.powf(-1.0 / 6.0)).abs() < 1e-7);
    // A pass is the same whether or not others were rendered before it.
    let pass = |p: &Progressive, i| p.render_pass(i, 1, &Progress::hidden(), &|| false).unwrap();
    let a = pass(&p, 5);
    let _ = pass(&p, 2);
    let b = pass(&Progressive::new(&s), 5);
    assert_eq!(a.image, b.image);
    assert_eq!(a.photons_stored, b.photons_stored);
    let c = pass(&p, 6);
    assert_ne!(a.image, c.image, "passes differ");
    // A pass told to stop gives up.
    assert!(p.render_pass(7, 1, &Progress::hidden(), &|| true).is_none());
}

#[test]
fn images_are_bit_identical_on_one_and_two_threads() {
    let mut s = scene(ROOM);
    s.settings.passes = Some(3);
    assert_eq!(s.settings.integrator, Integrator::Progressive);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| render_image(&s))
    };
    let one = on(1);
    let two = on(2);
    assert!(one.pixels.iter().all(|p: &Rgb| p.is_finite()));
    assert_eq!(one, two);
}

#[test]
fn light_layers_add_up_to_the_image_and_the_caustic_layer_is_the_caustic_map() {
    use caustic::film::{LayerKind, LayerPixels};
    let mut s = scene(ROOM);
    s.settings.layers = LayerKind::ALL.to_vec();
    let p = Progressive::new(&s);
    let out = p.render_pass(3, 1, &Progress::hidden(), &|| false).unwrap();
    let names: Vec<&str> = out.layers.iter().map(|l| l.name.as_str()).collect();
    // Variance is the accumulator's: a single pass has none.
    assert_eq!(
        names,
        [
            "direct", "caustic", "indirect", "specular", "emission", "volume", "albedo", "normal",
            "depth", "position"
        ]
    );
    let rgb = |name: &str| match &out.layers.iter().find(|l| l.name == name).unwrap().pixels {
        LayerPixels::Rgb(v) => v.clone(),
        LayerPixels::Y(_) => panic!("{name} is RGB"),
    };
    let light = [
        "direct", "caustic", "indirect", "specular", "emission", "volume",
    ]
    .map(rgb);
    let mut caustic_total = 0.0;
    for (i, pixel) in out.image.pixels.iter().enumerate() {
        let sum: Rgb = light.iter().map(|l| l[i]).sum();
        assert!(
            (sum - *pixel).abs().max_element() <= 1e-5 * pixel.max_element().max(1.0),
            "pixel {i}: layers {sum} vs image {pixel}"
        );
        caustic_total += f64::from(luminance(light[1][i]));
    }
    assert!(
        caustic_total > 0.0,
        "the ball's caustic is in the caustic layer"
    );
    // Without the caustic map the caustic layer is empty, and the light moves to the others.
    s.settings.caustic_map = false;
    let out = Progressive::new(&s)
        .render_pass(3, 1, &Progress::hidden(), &|| false)
        .unwrap();
    let caustic = out.layers.iter().find(|l| l.name == "caustic").unwrap();
    match &caustic.pixels {
        LayerPixels::Rgb(v) => assert!(v.iter().all(|p| *p == Rgb::ZERO)),
        LayerPixels::Y(_) => unreachable!(),
    }
}

#[test]
fn layers_are_written_with_the_agreed_channel_names() {
    let dir = std::env::temp_dir().join(format!("caustic-layers-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene_file = crate::support::write_in(&dir, "room.toml", ROOM);
    let out = dir.join("room.exr");
    let (scene, exr) = (scene_file.to_str().unwrap(), out.to_str().unwrap());
    crate::support::caustic_succeeds(&[
        "render", scene, "-o", exr, "--passes", "3", "--layers", "all",
    ]);
    let read = caustic::io::image::read_exr_layers(&out).unwrap();
    let mut names: Vec<String> = read.layers.iter().map(|l| l.name.clone()).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "albedo", "caustic", "depth", "direct", "emission", "indirect", "normal", "position",
            "specular", "variance", "volume"
        ]
    );
    let depth = read.layers.iter().find(|l| l.name == "depth").unwrap();
    assert_eq!(depth.pixels.channel_suffixes(), ["Y"]);
    // PNG holds the image only: asking for layers with it is bad input, and nothing is written.
    let png = dir.join("room.png");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["render", scene_file.to_str().unwrap(), "-o"])
        .arg(&png)
        .args(["--passes", "2", "--layers", "caustic"])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("--layers needs an .exr"));
    assert!(!png.exists());
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["render", scene_file.to_str().unwrap(), "-o"])
        .arg(&out)
        .args(["--passes", "2", "--layers", "caustics"])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&run.stderr).contains("unknown layer `caustics`"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `max_depth = 0`: camera paths end at their first hit, so the image is the emitted radiance
/// the camera sees (Mitsuba's `max_depth` 1) and nothing else: each pixel is the light's
/// radiance times the part of it the light covers, the floor and walls black.
#[test]
fn max_depth_0_renders_only_the_emitters_seen_directly() {
    // Looking up at the light, which faces down.
    let room = ROOM.replace("look_at = [0.0, 0.55, 0.0]", "look_at = [-0.3, 2.0, -0.2]");
    let s = scene(&room.replace("max_depth = 12", "max_depth = 0"));
    let image = Progressive::new(&s)
        .render_pass(0, 4, &Progress::hidden(), &|| false)
        .unwrap()
        .image;
    let (mut black, mut lit) = (0, 0);
    for c in &image.pixels {
        // Grey light of radiance 12: equal channels, at most 12.
        assert!(
            c.x == c.y && c.y == c.z && c.x <= 12.0 * (1.0 + 1e-6),
            "{c:?}"
        );
        if c.x == 0.0 {
            black += 1;
        } else if (c.x - 12.0).abs() <= 12.0 * 1e-6 {
            lit += 1;
        }
    }
    assert!(black > image.pixels.len() / 2, "{black} black pixels");
    assert!(lit > 0, "no pixel sees the light fully");
    // The floor (bottom row) is lit at full depth, black here.
    let full = render_image(&scene(&room));
    let y = image.height - 1;
    assert!((0..image.width).all(|x| image.get(x, y) == Rgb::ZERO));
    assert!((0..image.width).all(|x| full.get(x, y).max_element() > 0.0));
    // The classic integrator has no such depth.
    let text = ROOM
        .replace("max_depth = 12", "max_depth = 0")
        .replace("\"progressive\"", "\"whitted\"");
    let e = scene_toml::parse(&text, Path::new("test.toml")).unwrap_err();
    assert!(e.to_string().contains("max_depth"), "{e}");
}
