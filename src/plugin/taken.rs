//! What every list of named values a reader takes from keeps (a plugin's [`super::Properties`],
//! a pbrt directive's parameters): which entries a reader took, so that one none took is an
//! error at its name rather than a value silently ignored.

use super::site::{Read, Site};
use std::cell::Cell;

/// An entry of such a list.
pub trait Taken {
    /// Its name, where the name is (an entry nobody took is reported there), and whether a
    /// reader took it.
    fn entry(&self) -> (&str, &Site, &Cell<bool>);
}

/// The entry `name` of `list`, marked as taken.
pub fn take<'a, T: Taken>(list: &'a [T], name: &str) -> Option<&'a T> {
    let entry = list.iter().find(|e| e.entry().0 == name)?;
    entry.entry().2.set(true);
    Some(entry)
}

/// Fails at the first entry of `list` no reader took, which `owner` (how messages name the
/// list's element) does not read with the other entries given.
pub fn refuse_untaken<T: Taken>(list: &[T], owner: &str) -> Read<()> {
    match list
        .iter()
        .map(Taken::entry)
        .find(|(_, _, taken)| !taken.get())
    {
        None => Ok(()),
        Some((name, site, _)) => Err(site.problem(format!(
            "`{name}` is not read by {owner} with the other parameters given"
        ))),
    }
}
