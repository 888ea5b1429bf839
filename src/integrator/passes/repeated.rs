//! The scene of pass `i` for an integrator whose pass is a whole render: the scene with its
//! seed replaced by [`pass_seed`]`(seed, i)`.

use super::pass_seed;
use super::{PassContext, PassImage, PassRenderer};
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

/// A whole render of a scene, with the seed the scene holds: an integrator's pass for
/// [`WholeRenders`].
pub type WholeRender = fn(&Scene, &PassContext<'_>) -> Option<PassImage>;

/// The passes of an integrator whose pass is a whole render (Whitted, photon mapping): pass
/// `i` is its `render` of [`RepeatedScene::pass`]`(i)`.
pub struct WholeRenders {
    scene: RepeatedScene,
    render: WholeRender,
}

impl WholeRenders {
    /// Passes of `scene`, each rendered by `render`.
    pub fn new(scene: &Scene, render: WholeRender) -> Self {
        Self {
            scene: RepeatedScene::new(scene),
            render,
        }
    }
}

impl PassRenderer for WholeRenders {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        (self.render)(self.scene.pass(index), context)
    }
}
