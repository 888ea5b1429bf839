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
}

/// The bytes the image costs, by what holds them when.
#[derive(Clone, Copy, Debug)]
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
        let ratios = stored_per_emitted(scene, PILOT_PHOTONS);
        let global = settings.integrator == Integrator::PhotonMapping && settings.global_map;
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
            caustic_ratio: ratios.caustic,
            global_ratio: if global { ratios.global } else { 0.0 },
            global_stored,
            objects: scene.objects.iter().any(|o| o.map_scale.is_some()),
            exact: ratios.exact,
            textures,
            progressive: false,
            multi_pass,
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
            caustic_ratio,
            global_ratio: 0.0,
            global_stored: 0.0,
            objects: false,
            exact: pilot == per_pass,
            textures,
            progressive: true,
            multi_pass,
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
        let (maps_bytes, during_pass) = if self.progressive {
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
    if scene.settings.integrator == Integrator::Progressive {
        photons_per_pass(scene)
    } else {
        scene.settings.photons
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

/// Why a render was refused before it started.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the render needs about {} at its peak ({} stored photons: {} of photon maps, image {}, scene {}, textures {}), more than the {} this process may use ({}); {}, or --force to render anyway",
    crate::io::human_bytes(estimate.peak_bytes),
    estimate.caustic_photons_stored + estimate.global_photons_stored,
    crate::io::human_bytes(estimate.maps_bytes),
    crate::io::human_bytes(estimate.image_bytes),
    crate::io::human_bytes(estimate.scene_bytes),
    crate::io::human_bytes(estimate.textures_bytes),
    crate::io::human_bytes(limit.bytes),
    limit.source,
    match largest_photons {
        Some(n) => format!("at most {photons_flag} {n} fits"),
        None => "no photon count fits (the image and scene alone are too large)".to_string(),
    }
)]
pub struct TooLarge {
    /// The estimate.
    pub estimate: MemoryEstimate,
    /// The limit it exceeds.
    pub limit: MemoryLimit,
    /// The most caustic photons that fit, if any do (a pass's, if progressive).
    pub largest_photons: Option<u64>,
    /// The option that sets that count: `--photons`, or `--photons-per-pass` for a
    /// progressive render.
    pub photons_flag: &'static str,
}

/// Checks the render of `scene` against `limit`: the estimate if it fits, else why not with
/// the largest photon count that does.
pub fn check(scene: &Scene, limit: Option<MemoryLimit>) -> Result<MemoryEstimate, TooLarge> {
    check_run(scene, None, limit)
}

/// [`check`] for a run of `passes` passes in this process (`None`: not known beforehand, as
/// with `--time` or `--until`): a single pass never holds the accumulator and a pass at once.
pub fn check_run(
    scene: &Scene,
    passes: Option<u32>,
    limit: Option<MemoryLimit>,
) -> Result<MemoryEstimate, TooLarge> {
    let model = Model::of(scene, passes);
    let photons = photon_count(scene);
    let estimate = model.estimate(photons);
    match limit {
        Some(limit) if estimate.peak_bytes > limit.bytes => Err(TooLarge {
            largest_photons: model.largest_fitting(
                limit.bytes,
                photons.min(crate::io::scene::toml::MAX_PHOTONS),
            ),
            photons_flag: if model.progressive {
                "--photons-per-pass"
            } else {
                "--photons"
            },
            estimate,
            limit,
        }),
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

    #[test]
    fn the_limit_can_be_read_here() {
        // Every Linux machine this runs on has /proc/meminfo at least.
        let limit = MemoryLimit::current().expect("a memory limit");
        assert!(limit.bytes > BASE_BYTES, "{limit:?}");
    }
}
