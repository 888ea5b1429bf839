//! Numbers as scene files write them: lists whose items are separated by commas and/or white
//! space (Mitsuba's `value="1, 2 3"`, an index formula's coefficients), each item a finite
//! number. One reading, so that every list of every reader splits alike.

/// The items of the list `text`: separated by commas and/or white space, empty ones skipped.
pub fn list_items(text: &str) -> impl Iterator<Item = &str> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
}

/// `token` as a finite number; `None` if it is no number, an infinity or NaN.
pub fn finite<T: std::str::FromStr + Into<f64> + Copy>(token: &str) -> Option<T> {
    token.parse::<T>().ok().filter(|&v| v.into().is_finite())
}
