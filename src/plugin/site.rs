//! Where a scene file wrote something, and what is wrong there: the place every reader's
//! problems are reported at, whatever the format.

/// Where something was written: the file (an index the reader gives meaning to), the byte it
/// starts at and its field path (`materials.glass.int_ior`,
/// `scene/shape/bsdf/float[@name='int_ior']`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Site {
    /// The file, as the reader numbers its files (TOML scenes have one, 0).
    pub file: u32,
    /// Byte offset in the file.
    pub offset: usize,
    /// The field path, in the format's notation.
    pub field: String,
}

impl Site {
    /// A problem at this place.
    pub fn problem(&self, message: impl Into<String>) -> Problem {
        Problem {
            site: self.clone(),
            message: message.into(),
        }
    }
}

/// What is wrong with a description, and where.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Where.
    pub site: Site,
    /// What.
    pub message: String,
}

/// The result of reading a description.
pub type Read<T> = Result<T, Problem>;
