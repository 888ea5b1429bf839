//! The scenes shipped in `scenes/`, built into the binary so that `caustic render NAME` works
//! from anywhere.

/// A built-in scene: its name and its TOML text.
pub struct BuiltinScene {
    /// Name, as given on the command line (the file name without `.toml`).
    pub name: &'static str,
    /// One line saying what it shows.
    pub summary: &'static str,
    /// The scene file's text.
    pub source: &'static str,
}

/// Every built-in scene.
pub const BUILTIN: &[BuiltinScene] = &[
    BuiltinScene {
        name: "seed-spheres",
        summary: "the paper's two spheres over a plane: a green glass ball and a red one",
        source: include_str!("../scenes/seed-spheres.toml"),
    },
    BuiltinScene {
        name: "seed-cylinder",
        summary: "a glass cylinder on its side, focusing a bright line on the floor",
        source: include_str!("../scenes/seed-cylinder.toml"),
    },
    BuiltinScene {
        name: "seed-box",
        summary: "a tilted glass box throwing prism-like bright patches",
        source: include_str!("../scenes/seed-box.toml"),
    },
    BuiltinScene {
        name: "seed-cone",
        summary: "a glass cone standing on its base, with a ring caustic",
        source: include_str!("../scenes/seed-cone.toml"),
    },
    BuiltinScene {
        name: "seed-all",
        summary: "all four transparent shapes in a row, each with its caustic",
        source: include_str!("../scenes/seed-all.toml"),
    },
    BuiltinScene {
        name: "seed-spheres-pbr",
        summary: "the seed scene, physically based: linear radiance, caustic and global maps",
        source: include_str!("../scenes/seed-spheres-pbr.toml"),
    },
    BuiltinScene {
        name: "seed-cylinder-pbr",
        summary: "the cylinder scene, physically based: a glass rod focusing a sharp line",
        source: include_str!("../scenes/seed-cylinder-pbr.toml"),
    },
    BuiltinScene {
        name: "volumetric-caustic",
        summary: "a spot light's cone focused by a glass ball into a box of fog",
        source: include_str!("../scenes/volumetric-caustic.toml"),
    },
];

/// The built-in scene called `name`.
pub fn find(name: &str) -> Option<&'static BuiltinScene> {
    BUILTIN.iter().find(|s| s.name == name)
}
