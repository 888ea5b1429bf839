//! Camera passes: turn a scene plus the photon pass's results into pixel values.

pub mod passes;
pub mod photon;
pub mod whitted;
