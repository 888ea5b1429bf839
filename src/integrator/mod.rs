//! Camera passes: turn a scene plus the photon pass's results into pixel values.

pub mod lighting;
pub mod passes;
pub mod photon_mapping;
pub mod progressive;
pub mod whitted;
