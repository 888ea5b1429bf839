//! The aimed emission of caustic photons (projection maps, the entry disc of lights at
//! infinity) lives with the lights it samples, in [`crate::light::aim`]: a light's emission is
//! sampled by the light ([`crate::light::Light::sample_emission`]), and aiming is one strategy
//! of that sampling. Re-exported here under its old path.

pub use crate::light::aim::{EntryDisc, MAX_AREA_TARGETS, ProjectionMap, Targets};
