//! caustic: renders transparent objects and the caustics they cast, by backward (Whitted) ray
//! tracing plus a caustic photon map.
//!
//! Data flows one way: scene file → [`scene::Scene`] (validated once) → photon pass
//! ([`photon::trace`]) → photon map ([`photon::map`]) → camera pass ([`integrator`]) →
//! [`film::Image`] → image file ([`io::image`]). [`render::render`] runs one pass;
//! [`render::RenderOptions`] runs a whole render of many passes (a pass count, a time budget,
//! an error target, a range of passes for another machine, cancellation), whose image is the
//! mean of the passes ([`integrator::passes`]); [`merge`] combines parts of a split render.
//!
//! ```no_run
//! let scene = caustic::io::scene::load_scene(std::path::Path::new("scenes/seed-spheres.toml"))?;
//! let out = caustic::render::render(&scene, &caustic::progress::Progress::hidden());
//! caustic::io::image::write_image(&out.image, std::path::Path::new("out.png"), 0.0)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

pub mod accel;
pub mod bench;
pub mod bsdf;
pub mod camera;
pub mod color;
pub mod compare;
pub mod counters;
pub mod digest;
pub mod film;
pub mod filter;
pub mod geometry;
pub mod integrator;
pub mod io;
pub mod light;
pub mod material;
pub mod medium;
pub mod memory;
pub mod merge;
pub mod numbers;
pub mod object;
pub mod optics;
pub mod photon;
pub mod plugin;
pub mod progress;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod scenes;
pub mod spectrum;
pub mod texture;
