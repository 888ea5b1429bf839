//! The scene of pass `i` for an integrator whose pass is a whole render: the scene with its
//! seed replaced by [`pass_seed`]`(seed, i)`.

use super::pass_seed;
use crate::scene::Scene;

/// A copy of a scene whose seed is set for each pass (its objects, and so its acceleration
/// structure, stay as they are). The mean of `N` such passes is the mean of `N` independent
/// renders: the noise falls as `1/√N`; the bias of a fixed-radius estimate stays.
pub struct RepeatedScene {
    scene: Scene,
    seed: u64,
}

impl RepeatedScene {
    /// Passes of `scene`.
    pub fn new(scene: &Scene) -> Self {
        Self {
            scene: scene.clone(),
            seed: scene.settings.seed,
        }
    }

    /// The scene of pass `index`.
    pub fn pass(&mut self, index: u32) -> &Scene {
        self.scene.settings.seed = pass_seed(self.seed, index);
        &self.scene
    }
}
