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

/// The built-in scene `scenes/NAME.toml`, called NAME: the file name and the name given on
/// the command line cannot differ.
macro_rules! builtin {
    ($name:literal, $summary:literal) => {
        BuiltinScene {
            name: $name,
            summary: $summary,
            source: include_str!(concat!("../scenes/", $name, ".toml")),
        }
    };
}

/// Every built-in scene.
pub const BUILTIN: &[BuiltinScene] = &[
    builtin!(
        "seed-spheres",
        "the paper's two spheres over a plane: a green glass ball and a red one"
    ),
    builtin!(
        "seed-cylinder",
        "a glass cylinder on its side, focusing a bright line on the floor"
    ),
    builtin!(
        "seed-box",
        "a tilted glass box throwing prism-like bright patches"
    ),
    builtin!(
        "seed-cone",
        "a glass cone standing on its base, with a ring caustic"
    ),
    builtin!(
        "seed-all",
        "all four transparent shapes in a row, each with its caustic"
    ),
    builtin!(
        "seed-spheres-pbr",
        "the seed scene, physically based: linear radiance, caustic and global maps"
    ),
    builtin!(
        "seed-cylinder-pbr",
        "the cylinder scene, physically based: a glass rod focusing a sharp line"
    ),
    builtin!(
        "volumetric-caustic",
        "a spot light's cone focused by a glass ball into a box of fog"
    ),
];

/// The built-in scene called `name`.
pub fn find(name: &str) -> Option<&'static BuiltinScene> {
    BUILTIN.iter().find(|s| s.name == name)
}
