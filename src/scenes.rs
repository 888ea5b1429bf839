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
];

/// The built-in scene called `name`.
pub fn find(name: &str) -> Option<&'static BuiltinScene> {
    BUILTIN.iter().find(|s| s.name == name)
}
