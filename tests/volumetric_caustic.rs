//! The volumetric caustic: light of a delta light that reached a medium through delta
//! scatterings, which only merging with photons renders (`vcm/medium_photons.rs`).
//!
//! The check against an independent technique is a mirror's: a spot light reflected by a
//! perfect mirror into a fog box lights the fog as the spot's mirror image would with the
//! mirror taken away. With one scattering in the fog (the mirror's scattering counted in
//! `max_depth`), the image of the mirrored spot — merging alone can render it — must equal
//! the image of the virtual spot, which next-event estimation renders without merging.

use caustic::compare::compare;
use caustic::film::Image;
use caustic::io::scene::toml::parse;
use caustic::render::RenderOptions;
use caustic::scene::Scene;
use std::path::Path;

/// The fog box (null boundary, chromatic, forward-scattering) the camera looks at.
const FOG_BOX: &str = r#"
[camera]
position = [5.0, 0.0, 0.0]
look_at = [0.0, 0.0, 0.0]
fov = 30.0
width = 48
height = 48

[materials.boundary]
type = "null"

[media.fog]
sigma_t = [0.6, 0.8, 1.0]
albedo = 0.8
phase = "hg"
g = 0.3

[[shapes]]
type = "box"
size = [2.0, 2.0, 2.0]
material = "boundary"
interior = "fog"
"#;

/// A spot below the box, out of the camera's view, aimed at a perfect mirror that sends its
/// cone up into the box; the mirror's scattering and one in the fog.
const MIRRORED_SPOT: &str = r#"
[render]
integrator = "vcm"
max_depth = 2
seed = 3

[materials.mirror]
type = "conductor"

[[shapes]]
type = "box"
size = [2.0, 0.05, 2.0]
transform = { translate = [0.0, -2.025, 2.5] }
material = "mirror"

[[lights]]
type = "spot"
position = [0.0, -1.2, 3.5]
look_at = [0.0, -2.0, 2.5]
intensity = [20.0, 20.0, 20.0]
cutoff_angle = 12.0
"#;

/// The same spot mirrored in the mirror's plane (y = −2), no mirror; one scattering.
const VIRTUAL_SPOT: &str = r#"
[render]
integrator = "vcm"
max_depth = 1
seed = 3

[[lights]]
type = "spot"
position = [0.0, -2.8, 3.5]
look_at = [0.0, -2.0, 2.5]
intensity = [20.0, 20.0, 20.0]
cutoff_angle = 12.0
"#;

fn scene(extra: &str) -> Scene {
    let text = format!("{FOG_BOX}{extra}");
    parse(&text, Path::new("volumetric_caustic.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The image and the render's own relative error estimate after `passes` passes.
fn render(scene: &Scene, passes: u32, techniques: Option<&str>) -> (Image, f64) {
    let mut scene = scene.clone();
    if let Some(t) = techniques {
        scene.settings.techniques = caustic::scene::Techniques::parse(t).unwrap();
    }
    let render = RenderOptions::new().passes(passes).render(&scene).unwrap();
    let estimate = render.error_estimate().unwrap_or(f64::INFINITY);
    (render.image(), estimate)
}

#[test]
fn a_mirrored_spot_lights_fog_as_its_mirror_image_does() {
    // Next-event estimation's image of the virtual spot: 4096 passes, its own noise 2.9 %.
    let (reference, reference_error) = render(&scene(VIRTUAL_SPOT), 4096, None);
    assert!(reference_error < 0.04, "reference error {reference_error}");
    let mirrored = scene(MIRRORED_SPOT);

    // Without merging nothing finds the reflected light: the path tracer cannot hit a spot,
    // next-event estimation cannot pass the mirror.
    let (unmerged, _) = render(&mirrored, 64, Some("pt,nee"));
    let dark = compare(&unmerged, &reference, None, 0.0);
    assert!(
        dark.mean_ratio < 0.02,
        "without merging: {}",
        dark.mean_ratio
    );

    // Merging renders it, converging: the error falls with the passes, the image mean is the
    // virtual spot's within the kernel's bias (measured 2.8 % at 1024 passes, 3.5 % at 256,
    // from the ball reaching out of the box where the beam enters it), and the render's own
    // error estimate (noise and the radius's bias) covers the true error.
    let (early, _) = render(&mirrored, 256, None);
    let (late, late_estimate) = render(&mirrored, 1024, None);
    let early = compare(&early, &reference, None, 0.0);
    let late_cmp = compare(&late, &reference, None, 0.0);
    eprintln!(
        "mirrored spot: 256 passes {:.4} (mean {:.4}), 1024 passes {:.4} (mean {:.4}), estimate {late_estimate:.4}",
        early.relative_rmse, early.mean_ratio, late_cmp.relative_rmse, late_cmp.mean_ratio
    );
    assert!(
        late_cmp.relative_rmse < early.relative_rmse,
        "no convergence: {} then {}",
        early.relative_rmse,
        late_cmp.relative_rmse
    );
    assert!(
        (late_cmp.mean_ratio - 1.0).abs() < 0.04,
        "mean {}",
        late_cmp.mean_ratio
    );
    let true_error = (late_cmp.relative_rmse.powi(2) - reference_error.powi(2))
        .max(0.0)
        .sqrt();
    assert!(
        true_error < late_estimate,
        "true error {true_error} beyond the estimate {late_estimate}"
    );
}
