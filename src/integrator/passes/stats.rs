//! The counts and timings a pass, and a run of passes, report besides the image.

use serde::Serialize;

/// Wall-clock time of each phase, in milliseconds.
#[derive(Clone, Debug, Default, Serialize)]
pub struct PhaseTimes {
    /// Tracing photons from the lights.
    pub photon_tracing_ms: f64,
    /// Building the kd-tree and illumination maps.
    pub tree_build_ms: f64,
    /// Tracing camera rays.
    pub camera_pass_ms: f64,
    /// Everything, from the first photon to the last pixel.
    pub total_ms: f64,
}

impl PhaseTimes {
    fn add(&mut self, other: &PhaseTimes) {
        self.photon_tracing_ms += other.photon_tracing_ms;
        self.tree_build_ms += other.tree_build_ms;
        self.camera_pass_ms += other.camera_pass_ms;
        self.total_ms += other.total_ms;
    }
}

/// What a render (or a pass of one) reports besides its image.
#[derive(Clone, Debug, Default, Serialize)]
pub struct RenderStats {
    /// Photons emitted by all lights.
    pub photons_emitted: u64,
    /// Photons stored in the caustic map.
    pub photons_stored: u64,
    /// Photons stored in the global map (physically based mode with the global map on).
    pub global_photons_stored: u64,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Samples per pixel (of one pass).
    pub samples_per_pixel: u32,
    /// Threads used.
    pub threads: usize,
    /// Rays the camera pass traced: primary, shadow, reflected, refracted and gather rays.
    pub camera_rays: u64,
    /// Bytes a caustic-map photon costs (record, position and tree), if any were stored.
    pub bytes_per_photon: Option<f64>,
    /// Progressive mode: passes rendered.
    pub passes: Option<u32>,
    /// Progressive mode: the first pass's caustic radius (world units).
    pub initial_radius: Option<f32>,
    /// Progressive mode: the last pass's caustic radius (world units).
    pub radius: Option<f32>,
    /// Phase timings.
    pub times: PhaseTimes,
}

impl RenderStats {
    /// The figures of one pass of one sample per pixel with a caustic radius (the progressive
    /// and the combined integrators' passes): its image size, photons (or light paths and
    /// their vertices) emitted and stored, the first and this pass's radius, the rays it
    /// traced and its wall-clock time, all of it camera pass.
    pub fn one_sample_pass(
        (width, height): (u32, u32),
        (photons_emitted, photons_stored): (u64, u64),
        (initial_radius, radius): (f32, f32),
        camera_rays: u64,
        total_ms: f64,
    ) -> Self {
        RenderStats {
            photons_emitted,
            photons_stored,
            width,
            height,
            samples_per_pixel: 1,
            threads: rayon::current_num_threads(),
            camera_rays,
            passes: Some(1),
            initial_radius: Some(initial_radius),
            radius: Some(radius),
            times: PhaseTimes {
                camera_pass_ms: total_ms,
                total_ms,
                ..PhaseTimes::default()
            },
            ..RenderStats::default()
        }
    }

    /// Adds the counts and times of another pass (sizes and thread counts are kept).
    pub fn add(&mut self, pass: &RenderStats) {
        self.photons_emitted += pass.photons_emitted;
        self.photons_stored += pass.photons_stored;
        self.global_photons_stored += pass.global_photons_stored;
        self.camera_rays += pass.camera_rays;
        self.width = pass.width;
        self.height = pass.height;
        self.samples_per_pixel = pass.samples_per_pixel;
        self.threads = pass.threads;
        self.bytes_per_photon = pass.bytes_per_photon.or(self.bytes_per_photon);
        if let Some(n) = pass.passes {
            self.passes = Some(self.passes.unwrap_or(0) + n);
        }
        self.initial_radius = self.initial_radius.or(pass.initial_radius);
        self.radius = pass.radius.or(self.radius);
        self.times.add(&pass.times);
    }
}
