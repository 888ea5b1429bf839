//! Knowing the cost before paying it: a render's peak memory, estimated from the scene and its
//! settings before the first photon, against the memory this process may use.
//!
//! The estimate follows the render's phases and takes the largest:
//!
//! - **photon pass**: the photons stored so far, 20 bytes each ([`crate::photon::store`]), 4
//!   more for the object each landed on in scenes with illumination maps, plus the chunks in
//!   flight at full size;
//! - **map build**: both maps built at once, 28 bytes a stored photon (the build's peak, 1.4
//!   times the finished map);
//! - **camera pass**: the finished maps, the pass's tiles and image (16 bytes a pixel each);
//! - **end of a pass**: the passes' accumulator (80 bytes a pixel: means and squared
//!   deviations in `f64`, the replicates' means), the pass's tiles and image being added to it
//!   and the image being written (16 bytes a pixel each);
//!
//! the accumulator made by the first pass's end is held through every later pass, so it is
//! added to each phase of a run of more than one pass;
//! and for the progressive integrator, whose passes each trace and drop their own caustic
//! photons, one pass at its peak on top of the accumulator of all of them:
//!
//! - **a progressive pass**: its stored photons ([`Photon`] records and their path lengths),
//!   the hashed grid built over them (a copy of each photon in slot order, the slot table and
//!   the build's index arrays), and the pass's samples, one [`PathSample`] a pixel, all held
//!   until the pass is added up;
//! - **the accumulator**: the image's (above) and, for each render layer asked for, a running
//!   mean in `f64` a channel, the pass's layer and the layer written.
//!
//! each on top of what the process holds before the render: a fixed base (the program, its
//! threads), the scene (meshes with their trees, objects) and its textures (the texels of every
//! bitmap alive, counted as they are decoded: [`crate::texture::live_texel_bytes`]).
//! How many photons are stored per photon emitted depends on the scene (on how much of the light meets glass, how often photons
//! bounce), so a pilot traces a few thousand photons of each pass, the render's own first
//! photons, and scales the counts up: a few milliseconds.
//!
//! What the process may use ([`MemoryLimit::current`]) is the headroom under the tightest
//! cgroup memory limit (v2 `memory.max`, or v1 `memory.limit_in_bytes`) of the process's
//! cgroup and its ancestors, or else the system's `MemAvailable`, plus what the process
//! already holds; `CAUSTIC_MEMORY_LIMIT` (bytes, or with a `K`/`M`/`G` suffix) caps it further.

use crate::color::Rgb;
use crate::film::LayerKind;
use crate::geometry::Vec3;
use crate::geometry::shape::Shape;
use crate::integrator::progressive::{PathSample, photons_per_pass};
use crate::photon::Photon;
use crate::photon::caustic::{emissions, trace_caustic_pass};
use crate::photon::store::BYTES_PER_STORED_PHOTON;
use crate::photon::trace::{CHUNKS_IN_FLIGHT, stored_per_emitted};
use crate::scene::{Integrator, Scene};
use serde::Serialize;
use std::path::Path;

/// Photons of each pass the pilot traces at most.
pub const PILOT_PHOTONS: u64 = 16_384;

/// Resident memory of the process before any scene: the program's pages, the allocator's and
/// the thread pool's (measured: 9 to 11 MiB on Linux x86-64 with two threads).
pub const BASE_BYTES: u64 = 10 << 20;

/// Bytes a stored photon costs at the peak of the map build (see `photon::map`).
pub const BUILD_BYTES_PER_PHOTON: u64 = 28;

/// Bytes a photon costs while its chunk is in flight: the 48-byte photon, its object index
/// and its encoded 20-byte slot, with the vectors' growth.
const IN_FLIGHT_BYTES_PER_PHOTON: u64 = 2 * 48 + 4 + BYTES_PER_STORED_PHOTON as u64;

/// Photons per chunk of the pass (`photon::trace`).
const CHUNK_PHOTONS: u64 = 4096;

/// A render's estimated peak and its parts, in bytes.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct MemoryEstimate {
    /// The program before the scene ([`BASE_BYTES`]).
    pub base_bytes: u64,
    /// The scene: meshes (vertices, triangles, trees) and objects.
    pub scene_bytes: u64,
    /// Photons expected in the caustic map.
    pub caustic_photons_stored: u64,
    /// Photons expected in the global map.
    pub global_photons_stored: u64,
    /// The photon maps at the peak of their build.
    pub maps_bytes: u64,
    /// The image (film, tiles, encoded output).
    pub image_bytes: u64,
    /// Textures: the texels of every bitmap the process holds (the scene's textures and
    /// environment maps, decoded to 32-bit floats), each buffer once.
    pub textures_bytes: u64,
    /// The largest of the phases: what the render needs.
    pub peak_bytes: u64,
    /// Whether the photon counts are exact (the pilot traced every photon) or scaled up.
    pub exact_photon_counts: bool,
}

/// Counts measured once per scene, from which estimates for any photon count follow.
#[derive(Clone, Copy, Debug)]
struct Model {
    /// The program, the scene and the textures: held throughout.
    fixed: u64,
    /// The texels of the bitmaps the process holds (part of `fixed`).
    textures: u64,
    image: ImageBytes,
    /// The render layers' share of `image`.
    layers: ImageBytes,
    caustic_ratio: f64,
    global_ratio: f64,
    global_stored: f64,
    /// Whether the pass keeps each caustic photon's object (for illumination maps).
    objects: bool,
    exact: bool,
    /// Whether the photon count is a progressive pass's, whose photons, grid and samples each
    /// pass holds on its own (rather than a photon-mapping pass's maps).
    progressive: bool,
    /// Whether the process renders more than one pass, so that the accumulator of the passes
    /// so far is held through each pass after the first.
    multi_pass: bool,
    /// For the combined integrator, the bytes one light path of a pass holds (its vertices,
    /// densities, splats and its share of the merging grid), measured by a pilot; the photon
    /// count is then the light paths of a pass.
    light_path_bytes: Option<f64>,
}

/// The bytes the image costs, by what holds them when.
#[derive(Clone, Copy, Debug, Default)]
struct ImageBytes {
    /// The accumulator of the passes: made when the first pass is added, then held.
    accumulator: u64,
    /// A pass's own image: tiles and image, or the progressive samples, image and layers.
    pass: u64,
    /// At a pass's end: the pass's image (and tiles, and layers) being added and the image
    /// (and layers) being written.
    written: u64,
}

impl Model {
    fn of(scene: &Scene, passes: Option<u32>) -> Self {
        let textures = crate::texture::live_texel_bytes();
        let settings = &scene.settings;
        let pixels = u64::from(scene.camera.width) * u64::from(scene.camera.height);
        let multi_pass = passes.is_none_or(|n| n > 1);
        if settings.integrator == Integrator::Progressive {
            return Self::progressive(scene, pixels, multi_pass, textures);
        }
        if settings.integrator == Integrator::Vcm {
            // A pass holds its light paths and one sample a pixel, as a progressive pass holds
            // its photons and samples.
            let (bytes, exact) = crate::integrator::vcm::light_path_bytes(scene, PILOT_PHOTONS);
            return Self {
                caustic_ratio: 1.0,
                exact,
                light_path_bytes: Some(bytes),
                ..Self::progressive(scene, pixels, multi_pass, textures)
            };
        }
        let ratios = stored_per_emitted(scene, PILOT_PHOTONS);
        let global = has_global_map(scene);
        let global_stored = if global {
            ratios.global * settings.global_photons as f64
        } else {
            0.0
        };
        let rgb = size_of::<Rgb>() as u64;
        Self {
            fixed: BASE_BYTES + scene_bytes(scene) + textures,
            image: ImageBytes {
                accumulator: pixels * ACCUMULATOR_BYTES,
                pass: pixels * 2 * rgb,
                written: pixels * 3 * rgb,
            },
            layers: ImageBytes::default(),
            caustic_ratio: ratios.caustic,
            global_ratio: if global { ratios.global } else { 0.0 },
            global_stored,
            objects: scene.objects.iter().any(|o| o.map_scale.is_some()),
            exact: ratios.exact,
            textures,
            progressive: false,
            multi_pass,
            light_path_bytes: None,
        }
    }

    /// The model of a progressive render: the caustic photons stored per photon emitted
    /// measured on the first photons of pass 0 (as the render will trace them), the image's
    /// accumulator with its layers.
    fn progressive(scene: &Scene, pixels: u64, multi_pass: bool, textures: u64) -> Self {
        let settings = &scene.settings;
        let per_pass = photons_per_pass(scene);
        let pilot = per_pass.min(PILOT_PHOTONS);
        let caustic_ratio = if pilot == 0 {
            0.0
        } else {
            let pass = trace_caustic_pass(scene, &emissions(scene), 0, pilot);
            pass.photons.len() as f64 / pass.emitted.max(1) as f64
        };
        let per_pixel = |bytes: fn(LayerKind) -> u64, base: u64| {
            let layers: u64 = settings.layers.iter().map(|&k| bytes(k)).sum();
            pixels * (base + layers)
        };
        let rgb = size_of::<Rgb>() as u64;
        Self {
            fixed: BASE_BYTES + scene_bytes(scene) + textures,
            image: ImageBytes {
                accumulator: per_pixel(|k| layer_bytes(k).accumulator, ACCUMULATOR_BYTES),
                pass: per_pixel(
                    |k| layer_bytes(k).pass,
                    size_of::<PathSample>() as u64 + rgb,
                ),
                // (The samples' tiles are freed by then, but as small blocks the allocator may
                // keep rather than give back: a render with every layer at 1920×1080 peaked
                // up to 13 % above this, docs/reliability.md.)
                written: per_pixel(|k| layer_bytes(k).pass + layer_bytes(k).written, 2 * rgb),
            },
            layers: ImageBytes {
                accumulator: per_pixel(|k| layer_bytes(k).accumulator, 0),
                pass: per_pixel(|k| layer_bytes(k).pass, 0),
                written: per_pixel(|k| layer_bytes(k).pass + layer_bytes(k).written, 0),
            },
            caustic_ratio,
            global_ratio: 0.0,
            global_stored: 0.0,
            objects: false,
            exact: pilot == per_pass,
            textures,
            progressive: true,
            multi_pass,
            light_path_bytes: None,
        }
    }

    /// The estimate with `photons` caustic photons emitted (a pass's, if progressive).
    fn estimate(&self, photons: u64) -> MemoryEstimate {
        let caustic = (self.caustic_ratio * photons as f64).round() as u64;
        let global = if self.progressive {
            0
        } else {
            self.global_stored.round() as u64
        };
        let image = self.image;
        // What a pass holds of photons and its image, at its peak.
        let (maps_bytes, during_pass) = if let Some(per_path) = self.light_path_bytes {
            // While the chunks' paths are gathered into the pass's arrays both are held.
            let paths = (per_path * photons as f64).round() as u64;
            (2 * paths, (2 * paths).max(paths + image.pass))
        } else if self.progressive {
            let photons = progressive_photon_bytes(caustic);
            (
                photons.held + photons.build,
                photons.held + photons.build.max(image.pass),
            )
        } else {
            let stored = caustic + global;
            let in_flight = {
                let emitted = (CHUNKS_IN_FLIGHT * CHUNK_PHOTONS) as f64;
                let per = self.caustic_ratio.max(self.global_ratio);
                (per * emitted) as u64 * IN_FLIGHT_BYTES_PER_PHOTON
            };
            let final_maps = stored * BYTES_PER_STORED_PHOTON as u64;
            let objects = if self.objects { caustic * 4 } else { 0 };
            let photon_pass = final_maps + objects + in_flight;
            let build = stored * BUILD_BYTES_PER_PHOTON;
            (build, photon_pass.max(build).max(final_maps + image.pass))
        };
        let held = if self.multi_pass {
            image.accumulator
        } else {
            0
        };
        let end_of_pass = image.accumulator + image.written;
        MemoryEstimate {
            base_bytes: BASE_BYTES,
            scene_bytes: self.fixed - BASE_BYTES - self.textures,
            caustic_photons_stored: caustic,
            global_photons_stored: global,
            maps_bytes,
            image_bytes: image.accumulator + image.pass.max(image.written),
            textures_bytes: self.textures,
            peak_bytes: self.fixed + (held + during_pass).max(end_of_pass),
            exact_photon_counts: self.exact,
        }
    }

    /// The peak of `photons` caustic photons split into what each part adds to it: the fixed
    /// parts as they are, then the image alone (no layers, no photons), what the layers add to
    /// that, what the global map adds to both, and what the caustic photons add to all.
    fn parts(&self, photons: u64) -> PeakParts {
        let no_global = Self {
            global_ratio: 0.0,
            global_stored: 0.0,
            ..*self
        };
        let bare = Self {
            image: ImageBytes {
                accumulator: self.image.accumulator - self.layers.accumulator,
                pass: self.image.pass - self.layers.pass,
                written: self.image.written - self.layers.written,
            },
            layers: ImageBytes::default(),
            ..no_global
        };
        let bare_peak = bare.estimate(0).peak_bytes;
        let layers_peak = no_global.estimate(0).peak_bytes;
        let no_photons = self.estimate(0);
        let no_photons_peak = no_photons.peak_bytes;
        PeakParts {
            program: BASE_BYTES,
            scene: no_photons.scene_bytes,
            textures: self.textures,
            image: bare_peak.saturating_sub(self.fixed),
            layers: layers_peak.saturating_sub(bare_peak),
            global_map: no_photons_peak.saturating_sub(layers_peak),
            photons: self
                .estimate(photons)
                .peak_bytes
                .saturating_sub(no_photons_peak),
        }
    }

    /// The most caustic photons whose estimate stays within `limit` bytes (up to `most`).
    fn largest_fitting(&self, limit: u64, most: u64) -> Option<u64> {
        if self.estimate(0).peak_bytes > limit {
            return None;
        }
        let (mut lo, mut hi) = (0u64, most);
        if self.estimate(hi).peak_bytes <= limit {
            return Some(hi);
        }
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            if self.estimate(mid).peak_bytes <= limit {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(lo)
    }
}

/// Whether the render of `scene` traces a global photon map.
fn has_global_map(scene: &Scene) -> bool {
    scene.settings.integrator == Integrator::PhotonMapping && scene.settings.global_map
}

/// Bytes a pixel of the progressive passes' accumulator holds before any layer: the running
/// mean and squared deviations of R, G, B and luminance (`f64`) and the replicates' means.
const ACCUMULATOR_BYTES: u64 = 64 + 16;

/// Bytes a pixel of a render layer costs, by phase.
#[derive(Clone, Copy, Debug)]
struct LayerBytes {
    /// Its running mean in the accumulator (`f64` a channel).
    accumulator: u64,
    /// The pass's layer (an [`Rgb`], or an `f32` for depth).
    pass: u64,
    /// The layer being written (`f32` a channel).
    written: u64,
}

/// What a render layer costs a pixel. The variance layer is not accumulated but made from
/// the squared deviations when written.
fn layer_bytes(kind: LayerKind) -> LayerBytes {
    let rgb = size_of::<Rgb>() as u64;
    let (accumulator, pass, written) = match kind {
        LayerKind::Depth => (8, 4, 4),
        LayerKind::Variance => (0, 0, rgb + 3 * 4),
        _ => (3 * 8, rgb, 3 * 4),
    };
    LayerBytes {
        accumulator,
        pass,
        written,
    }
}

/// The estimated peak of rendering `scene` as it stands (its `photons` and other settings;
/// for the progressive integrator, its photons per pass).
pub fn estimate(scene: &Scene) -> MemoryEstimate {
    Model::of(scene, None).estimate(photon_count(scene))
}

/// The photon count the estimate scales with: `photons`, or a progressive pass's.
fn photon_count(scene: &Scene) -> u64 {
    match scene.settings.integrator {
        Integrator::Progressive => photons_per_pass(scene),
        Integrator::Vcm => crate::integrator::vcm::light_paths_per_pass(scene),
        _ => scene.settings.photons,
    }
}

/// Bytes a progressive pass's `stored` caustic photons cost.
struct PhotonBytes {
    /// Held through the pass's camera samples: the hashed grid (position, direction and power
    /// in slot order, path length, the slot table).
    held: u64,
    /// Held besides while the photons are traced and the grid built, before the camera
    /// samples: the pass's photon records and path lengths (the chunks they are traced in,
    /// then one vector of exactly their size), each photon's slot and place, the slot table's
    /// counts and cursors.
    build: u64,
}

fn progressive_photon_bytes(stored: u64) -> PhotonBytes {
    let slots = (2 * stored).next_power_of_two().max(16);
    let photons = stored * (size_of::<Photon>() as u64 + 1);
    let grid = stored * (3 * size_of::<Vec3>() as u64 + 1) + 4 * (slots + 1);
    PhotonBytes {
        held: grid,
        build: photons + stored * (4 + 4) + 2 * 4 * (slots + 1),
    }
}

/// Bytes the scene holds: each mesh's vertices, normals, triangles (indices and corners) and
/// tree nodes, and the objects themselves.
pub fn scene_bytes(scene: &Scene) -> u64 {
    let meshes: usize = scene
        .objects
        .iter()
        .map(|o| match &o.shape {
            Shape::Mesh(mesh) => {
                let vertices = mesh.positions().len();
                let normals = mesh.normals().map_or(0, <[_]>::len);
                (vertices + normals) * 12
                    + mesh.triangle_count() * (12 + 36 + 4)
                    + mesh.bvh_node_count() * 128
            }
            _ => 0,
        })
        .sum();
    let objects = scene.objects.len() * (size_of::<crate::scene::Object>() + 64);
    (meshes + objects) as u64
}

/// Where a memory limit came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitSource {
    /// A cgroup v2 `memory.max`.
    CgroupV2,
    /// A cgroup v1 `memory.limit_in_bytes`.
    CgroupV1,
    /// The system's `MemAvailable` (`/proc/meminfo`).
    MemAvailable,
    /// The `CAUSTIC_MEMORY_LIMIT` environment variable.
    Environment,
}

impl std::fmt::Display for LimitSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::CgroupV2 => "the cgroup's memory.max",
            Self::CgroupV1 => "the cgroup's memory.limit_in_bytes",
            Self::MemAvailable => "MemAvailable",
            Self::Environment => "CAUSTIC_MEMORY_LIMIT",
        })
    }
}

/// The memory this process may use in all, and what set it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct MemoryLimit {
    /// Bytes: what the process holds now plus its headroom.
    pub bytes: u64,
    /// What set it.
    pub source: LimitSource,
}

impl MemoryLimit {
    /// The limit now, or `None` where none can be read (not Linux, no `/proc`).
    pub fn current() -> Option<Self> {
        let held = resident_bytes().unwrap_or(0);
        let mut best: Option<Self> = None;
        let mut consider = |headroom: Option<u64>, source| {
            if let Some(h) = headroom {
                let bytes = held.saturating_add(h);
                if best.is_none_or(|b| bytes < b.bytes) {
                    best = Some(Self { bytes, source });
                }
            }
        };
        let cgroups = std::fs::read_to_string("/proc/self/cgroup").unwrap_or_default();
        consider(cgroup_v2_headroom(&cgroups), LimitSource::CgroupV2);
        consider(cgroup_v1_headroom(&cgroups), LimitSource::CgroupV1);
        consider(mem_available(), LimitSource::MemAvailable);
        if let Some(cap) = std::env::var("CAUSTIC_MEMORY_LIMIT")
            .ok()
            .and_then(|v| parse_bytes(&v))
            && best.is_none_or(|b| cap < b.bytes)
        {
            best = Some(Self {
                bytes: cap,
                source: LimitSource::Environment,
            });
        }
        best
    }
}

/// A render's estimated peak split into what each part adds to it, in bytes; the parts sum
/// to the peak. The phases of a render hold different things at once (the photon maps are
/// built before the camera pass's image is made), so a part is what the peak grows by with
/// it, taken in this order: the fixed parts, the image, its layers, the global map, the
/// caustic photons.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PeakParts {
    /// The program before the scene ([`BASE_BYTES`]).
    pub program: u64,
    /// The scene: meshes and objects.
    pub scene: u64,
    /// The texels of the bitmaps.
    pub textures: u64,
    /// The image without layers: film, tiles, the passes' accumulator, the output written.
    pub image: u64,
    /// What the render layers add (progressive only).
    pub layers: u64,
    /// What the global photon map adds (photon-mapping with its global map only).
    pub global_map: u64,
    /// What the caustic photons add (a pass's, if progressive).
    pub photons: u64,
}

impl PeakParts {
    /// The sum: the estimated peak.
    pub fn total(&self) -> u64 {
        self.program
            + self.scene
            + self.textures
            + self.image
            + self.layers
            + self.global_map
            + self.photons
    }
}

/// Why a render was refused before it started: the estimate and its parts, the limit, and
/// what to change. The message names each part with its size, so that the one at fault shows:
/// the photons asked for, with the most that fit; or, when not even a render without caustic
/// photons fits, the largest of what stays and the limit.
#[derive(Debug, Clone, PartialEq)]
pub struct TooLarge {
    /// The estimate.
    pub estimate: MemoryEstimate,
    /// The estimate's peak split into its parts.
    pub parts: PeakParts,
    /// The limit it exceeds.
    pub limit: MemoryLimit,
    /// The caustic photons asked for (a pass's, if progressive).
    pub photons: u64,
    /// The global map's photons asked for (0 without a global map).
    pub global_photons: u64,
    /// The image's width and height in pixels.
    pub image_size: (u32, u32),
    /// The most caustic photons that fit, if any do (a pass's, if progressive).
    pub largest_photons: Option<u64>,
    /// The option that sets that count: `--photons`, or `--photons-per-pass` for a
    /// progressive render.
    pub photons_flag: &'static str,
}

impl TooLarge {
    /// The parts besides the caustic photons that the render has: each with its size, its name
    /// in the message and what makes it smaller.
    fn other_parts(&self) -> Vec<(u64, String, &'static str)> {
        let p = &self.parts;
        let (w, h) = self.image_size;
        let mut parts = vec![(
            p.image,
            format!("the image ({w}x{h} pixels)"),
            "a smaller --width and --height",
        )];
        // The layers, the global map and the textures only when the render has them.
        if p.layers > 0 {
            parts.push((
                p.layers,
                "the render layers (--layers)".into(),
                "fewer --layers",
            ));
        }
        if p.global_map > 0 {
            let name = format!(
                "the global map of {} photons (--global-photons)",
                self.global_photons
            );
            parts.push((
                p.global_map,
                name,
                "fewer --global-photons (or --global-map false)",
            ));
        }
        parts.push((p.scene, "the scene".into(), "a smaller scene"));
        if p.textures > 0 {
            parts.push((p.textures, "the textures".into(), "smaller textures"));
        }
        parts.push((p.program, "the program".into(), ""));
        parts
    }

    /// How to make the limit larger, by what set it.
    fn larger_limit(&self) -> &'static str {
        match self.limit.source {
            LimitSource::Environment => "a larger CAUSTIC_MEMORY_LIMIT",
            LimitSource::MemAvailable => "more free memory",
            LimitSource::CgroupV2 | LimitSource::CgroupV1 => "a larger cgroup memory limit",
        }
    }
}

impl std::fmt::Display for TooLarge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let flag = self.photons_flag;
        let limit = human_bytes(self.limit.bytes);
        write!(
            f,
            "the render needs about {} at its peak, more than the {limit} this process may use \
             ({}): {} caustic photons ({flag}) take {}",
            human_bytes(self.estimate.peak_bytes),
            self.limit.source,
            self.photons,
            human_bytes(self.parts.photons),
        )?;
        let others = self.other_parts();
        for (bytes, name, _) in &others {
            write!(f, ", {name} {}", human_bytes(*bytes))?;
        }
        match self.largest_photons {
            Some(n) => write!(f, "; at most {flag} {n} fits, or --force to render anyway"),
            None => {
                let (bytes, name, smaller) = others
                    .iter()
                    .max_by_key(|p| p.0)
                    .expect("the image and the scene are always there");
                let stays = human_bytes(self.parts.total() - self.parts.photons);
                write!(
                    f,
                    "; no photon count fits: without caustic photons the render still needs \
                     {stays}, more than the {limit}"
                )?;
                if smaller.is_empty() || self.parts.program >= self.limit.bytes {
                    write!(
                        f,
                        ", and the program alone needs {}: use {}",
                        human_bytes(self.parts.program),
                        self.larger_limit()
                    )?;
                } else {
                    write!(
                        f,
                        ", and its largest part is {name} at {}: use {smaller} or {}",
                        human_bytes(*bytes),
                        self.larger_limit()
                    )?;
                }
                write!(f, ", or --force to render anyway")
            }
        }
    }
}

impl std::error::Error for TooLarge {}

fn human_bytes(bytes: u64) -> String {
    crate::io::human_bytes(bytes)
}

/// Checks the render of `scene` against `limit`: the estimate if it fits, else why not with
/// the largest photon count that does.
pub fn check(scene: &Scene, limit: Option<MemoryLimit>) -> Result<MemoryEstimate, Box<TooLarge>> {
    check_run(scene, None, limit)
}

/// [`check`] for a run of `passes` passes in this process (`None`: not known beforehand, as
/// with `--time` or `--until`): a single pass never holds the accumulator and a pass at once.
pub fn check_run(
    scene: &Scene,
    passes: Option<u32>,
    limit: Option<MemoryLimit>,
) -> Result<MemoryEstimate, Box<TooLarge>> {
    let model = Model::of(scene, passes);
    let photons = photon_count(scene);
    let estimate = model.estimate(photons);
    match limit {
        Some(limit) if estimate.peak_bytes > limit.bytes => Err(Box::new(TooLarge {
            largest_photons: model.largest_fitting(
                limit.bytes,
                photons.min(crate::io::scene::toml::MAX_PHOTONS),
            ),
            photons_flag: if model.progressive {
                "--photons-per-pass"
            } else {
                "--photons"
            },
            parts: model.parts(photons),
            photons,
            global_photons: if has_global_map(scene) {
                scene.settings.global_photons
            } else {
                0
            },
            image_size: (scene.camera.width, scene.camera.height),
            estimate,
            limit,
        })),
        _ => Ok(estimate),
    }
}

/// This process's resident memory (`VmRSS`), in bytes.
pub fn resident_bytes() -> Option<u64> {
    status_kib("VmRSS:").map(|k| k * 1024)
}

/// This process's peak resident memory so far (`VmHWM`), in bytes.
pub fn peak_resident_bytes() -> Option<u64> {
    status_kib("VmHWM:").map(|k| k * 1024)
}

fn status_kib(key: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    kib_field(&status, key)
}

/// The value in kB of the line starting with `key` (`/proc` files' format).
fn kib_field(text: &str, key: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(key))?;
    line[key.len()..].split_whitespace().next()?.parse().ok()
}

fn mem_available() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok()?;
    kib_field(&meminfo, "MemAvailable:").map(|k| k * 1024)
}

/// The tightest headroom (limit − usage) of the process's cgroup v2 and its ancestors.
fn cgroup_v2_headroom(cgroups: &str) -> Option<u64> {
    let path = cgroups.lines().find_map(|l| l.strip_prefix("0::"))?;
    let root = Path::new("/sys/fs/cgroup");
    let mut dir = root.join(path.trim_start_matches('/'));
    let mut tightest: Option<u64> = None;
    loop {
        let max = std::fs::read_to_string(dir.join("memory.max")).ok();
        let current = std::fs::read_to_string(dir.join("memory.current")).ok();
        if let (Some(max), Some(current)) = (max, current)
            && let (Ok(max), Ok(current)) = (max.trim().parse::<u64>(), current.trim().parse())
        {
            let headroom = max.saturating_sub(current);
            tightest = Some(tightest.map_or(headroom, |t| t.min(headroom)));
        }
        if dir == root || !dir.pop() {
            break;
        }
    }
    tightest
}

/// The headroom under the process's cgroup v1 memory limit, if it has one.
fn cgroup_v1_headroom(cgroups: &str) -> Option<u64> {
    let path = cgroups.lines().find_map(|l| {
        let mut parts = l.splitn(3, ':');
        let (_, controllers, path) = (parts.next()?, parts.next()?, parts.next()?);
        controllers
            .split(',')
            .any(|c| c == "memory")
            .then_some(path)
    })?;
    let dir = Path::new("/sys/fs/cgroup/memory").join(path.trim_start_matches('/'));
    let read = |name: &str| -> Option<u64> {
        std::fs::read_to_string(dir.join(name))
            .ok()?
            .trim()
            .parse()
            .ok()
    };
    let limit = read("memory.limit_in_bytes")?;
    // "No limit" reads as a page-rounded i64::MAX.
    if limit >= 1 << 60 {
        return None;
    }
    Some(limit.saturating_sub(read("memory.usage_in_bytes").unwrap_or(0)))
}

/// `"123"`, `"64K"`, `"512M"`, `"2G"`, `"1.5G"` (powers of 1024) in bytes.
fn parse_bytes(text: &str) -> Option<u64> {
    let text = text.trim();
    let (number, scale) = match text.char_indices().last()? {
        (i, 'k' | 'K') => (&text[..i], 1u64 << 10),
        (i, 'm' | 'M') => (&text[..i], 1 << 20),
        (i, 'g' | 'G') => (&text[..i], 1 << 30),
        (i, 't' | 'T') => (&text[..i], 1 << 40),
        _ => (text, 1),
    };
    let value: f64 = number.trim().parse().ok()?;
    (value.is_finite() && value >= 0.0).then_some((value * scale as f64) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_counts_read_with_suffixes() {
        assert_eq!(parse_bytes("123"), Some(123));
        assert_eq!(parse_bytes("64K"), Some(64 << 10));
        assert_eq!(parse_bytes("1.5G"), Some(3 << 29));
        assert_eq!(parse_bytes(" 2m "), Some(2 << 20));
        assert_eq!(parse_bytes("lots"), None);
        assert_eq!(parse_bytes("-1"), None);
    }

    #[test]
    fn proc_fields_are_read_in_kib() {
        let status = "Name:\tcaustic\nVmHWM:\t   20480 kB\nVmRSS:\t   10240 kB\n";
        assert_eq!(kib_field(status, "VmRSS:"), Some(10240));
        assert_eq!(kib_field(status, "VmHWM:"), Some(20480));
        assert_eq!(kib_field(status, "VmSwap:"), None);
    }

    #[test]
    fn cgroup_v1_lines_name_the_memory_controller() {
        // No such directory here: no headroom, but the line is found without a panic.
        let lines = "12:cpu,cpuacct:/a\n11:memory:/caustic-test-none\n0::/\n";
        assert_eq!(cgroup_v1_headroom(lines), None);
        assert_eq!(cgroup_v1_headroom("0::/\n"), None);
    }

    /// A photon-mapping model of a 640x480 image, 1 KiB of scene, a global map of 100 000
    /// stored photons and a caustic photon stored per ten emitted.
    fn photon_mapping_model() -> Model {
        let pixels = 640 * 480;
        let rgb = size_of::<Rgb>() as u64;
        Model {
            fixed: BASE_BYTES + 1024,
            textures: 0,
            image: ImageBytes {
                accumulator: pixels * ACCUMULATOR_BYTES,
                pass: pixels * 2 * rgb,
                written: pixels * 3 * rgb,
            },
            layers: ImageBytes::default(),
            caustic_ratio: 0.1,
            global_ratio: 0.5,
            global_stored: 100_000.0,
            objects: false,
            exact: false,
            progressive: false,
            multi_pass: true,
            light_path_bytes: None,
        }
    }

    fn too_large(model: &Model, photons: u64, limit: u64) -> TooLarge {
        let limit = MemoryLimit {
            bytes: limit,
            source: LimitSource::Environment,
        };
        TooLarge {
            estimate: model.estimate(photons),
            parts: model.parts(photons),
            limit,
            photons,
            global_photons: 200_000,
            image_size: (640, 480),
            largest_photons: model.largest_fitting(limit.bytes, photons),
            photons_flag: "--photons",
        }
    }

    #[test]
    fn the_parts_of_the_peak_sum_to_it_and_name_what_each_adds() {
        let model = photon_mapping_model();
        for photons in [0, 1000, 4_000_000_000] {
            let parts = model.parts(photons);
            assert_eq!(
                parts.total(),
                model.estimate(photons).peak_bytes,
                "{photons}"
            );
            assert_eq!(
                (parts.program, parts.scene, parts.textures),
                (BASE_BYTES, 1024, 0)
            );
            assert_eq!(parts.layers, 0);
        }
        let none = model.parts(0);
        assert_eq!(none.photons, 0);
        // The global map's 100 000 stored photons add at most their build (and their chunks
        // in flight) to the peak, less where the end of the pass, which does not hold them,
        // is the peak.
        let most = 100_000 * BUILD_BYTES_PER_PHOTON
            + CHUNKS_IN_FLIGHT * CHUNK_PHOTONS / 2 * IN_FLIGHT_BYTES_PER_PHOTON;
        assert!(none.global_map > 0 && none.global_map <= most, "{none:?}");
        // 4·10⁹ photons emitted, 4·10⁸ stored, at the build's 28 bytes: the peak is then the
        // build's, which holds less of the rest than the render without them does at its
        // peak, so the photons add their build less some of that rest.
        let many = model.parts(4_000_000_000);
        let build = 400_000_000 * BUILD_BYTES_PER_PHOTON;
        assert!(many.photons <= build, "{many:?}");
        assert!(
            many.photons + none.image + none.global_map >= build,
            "{many:?}"
        );
        // The image: at its peak, the end of the pass, the accumulator and the image being
        // added and written (39.3 MiB of a 640x480 film).
        assert_eq!(none.image, model.image.accumulator + model.image.written);
        // Layers of a progressive model are their own part.
        let mut layered = model;
        layered.global_stored = 0.0;
        layered.global_ratio = 0.0;
        layered.layers = ImageBytes {
            accumulator: 1000,
            pass: 100,
            written: 200,
        };
        layered.image.accumulator += 1000;
        layered.image.written += 200;
        layered.image.pass += 100;
        let parts = layered.parts(0);
        assert_eq!((parts.image, parts.layers), (none.image, 1200));
        assert_eq!(parts.total(), layered.estimate(0).peak_bytes);
    }

    #[test]
    fn a_refusal_names_every_part_and_the_count_that_fits() {
        let model = photon_mapping_model();
        let refused = too_large(&model, 4_000_000_000, 200 << 20).to_string();
        let parts = model.parts(4_000_000_000);
        for part in [
            "the render needs about 10.5 GiB at its peak, more than the 200 MiB this process \
             may use (CAUSTIC_MEMORY_LIMIT): 4000000000 caustic photons (--photons) take 10.4 GiB"
                .to_string(),
            format!("the image (640x480 pixels) {}", human_bytes(parts.image)),
            format!(
                "the global map of 200000 photons (--global-photons) {}",
                human_bytes(parts.global_map)
            ),
            "the scene 1 KiB, the program 10 MiB; at most --photons ".to_string(),
            " fits, or --force to render anyway".to_string(),
        ] {
            assert!(refused.contains(&part), "`{part}` not in: {refused}");
        }
        assert!(
            !refused.contains("textures") && !refused.contains("layers"),
            "{refused}"
        );
    }

    #[test]
    fn a_refusal_with_no_count_that_fits_names_the_largest_part_or_the_limit() {
        let model = photon_mapping_model();
        let stays = human_bytes(model.estimate(0).peak_bytes);
        let refused = too_large(&model, 4_000_000_000, 40 << 20).to_string();
        let expected = format!(
            "; no photon count fits: without caustic photons the render still needs {stays}, \
             more than the 40 MiB, and its largest part is the image (640x480 pixels) at 37.5 \
             MiB: use a smaller --width and --height or a larger CAUSTIC_MEMORY_LIMIT, or \
             --force to render anyway"
        );
        assert!(refused.ends_with(&expected), "{refused}");
        // A global map larger than the image is named instead.
        let mut global = model;
        global.global_stored = 10_000_000.0;
        let refused = too_large(&global, 1000, 100 << 20).to_string();
        assert!(
            refused.contains(
                "its largest part is the global map of 200000 photons (--global-photons) at"
            ) && refused.contains("use fewer --global-photons (or --global-map false) or"),
            "{refused}"
        );
        // A limit under the program itself is the limit's fault.
        let refused = too_large(&model, 1000, 8 << 20).to_string();
        assert!(
            refused.contains(
                "and the program alone needs 10 MiB: use a larger CAUSTIC_MEMORY_LIMIT, or --force"
            ),
            "{refused}"
        );
    }

    #[test]
    fn the_limit_can_be_read_here() {
        // Every Linux machine this runs on has /proc/meminfo at least.
        let limit = MemoryLimit::current().expect("a memory limit");
        assert!(limit.bytes > BASE_BYTES, "{limit:?}");
    }
}
