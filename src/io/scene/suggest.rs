//! "Did you mean": the one place the scene readers find which known name a misspelt one was
//! meant to be, so that a typo in a TOML field, a Mitsuba plugin, parameter or reference gets
//! the same suggestion in either format.

/// Names other renderers use for names caustic spells differently; suggested when the
/// synonym's target is among the candidates, whatever the edit distance.
const SYNONYMS: &[(&str, &str)] = &[
    ("ior", "refractive_index"),
    ("index_of_refraction", "refractive_index"),
    ("colour", "color"),
    ("centre", "center"),
    ("intensity", "energy"),
    ("power", "energy"),
    ("target", "look_at"),
    ("eye", "position"),
    ("translation", "translate"),
    ("rotation", "rotate"),
];

/// The candidate that `word` is most likely a misspelling or a synonym of, if any is close:
/// a synonym first, else the nearest by edit distance (ignoring case) within a third of the
/// candidate's length (at least one edit).
pub fn nearest<'k>(word: &str, candidates: impl IntoIterator<Item = &'k str>) -> Option<&'k str> {
    let candidates: Vec<&'k str> = candidates.into_iter().collect();
    let lower = word.to_ascii_lowercase();
    if let Some(&(_, to)) = SYNONYMS.iter().find(|(from, _)| *from == lower)
        && let Some(c) = candidates.iter().find(|c| **c == to)
    {
        return Some(c);
    }
    candidates
        .into_iter()
        .map(|c| (edit_distance(&lower, &c.to_ascii_lowercase()), c))
        .filter(|&(d, c)| d <= (c.chars().count() / 3).max(1))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// ` (did you mean <q>x<q>?)` when `word` is close to one of `candidates` ([`nearest`]),
/// else nothing; `quote` is how the format quotes a name (`` ` `` or `"`).
pub fn did_you_mean<'k>(
    word: &str,
    candidates: impl IntoIterator<Item = &'k str>,
    quote: &str,
) -> String {
    nearest(word, candidates).map_or(String::new(), |c| {
        format!(" (did you mean {quote}{c}{quote}?)")
    })
}

/// Edit distance in characters, counting a swap of two neighbours as one edit (`bdsf` is one
/// edit from `bsdf`): the optimal string alignment distance.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_insertions_deletions_substitutions_and_swaps() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("radius", "radus"), 1);
        assert_eq!(edit_distance("radius", "radiuss"), 1);
        assert_eq!(edit_distance("radius", "rodius"), 1);
        assert_eq!(edit_distance("bsdf", "bdsf"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        // Symmetric.
        assert_eq!(edit_distance("sitting", "kitten"), 3);
    }

    #[test]
    fn suggestions_catch_typos_case_and_synonyms_but_not_unrelated_words() {
        let fields = ["center", "radius", "material"];
        assert_eq!(nearest("radus", fields), Some("radius"));
        assert_eq!(nearest("Centre", fields), Some("center"));
        assert_eq!(nearest("RADIUS", fields), Some("radius"));
        assert_eq!(nearest("matreial", fields), Some("material"));
        assert_eq!(nearest("colour", ["color", "ambient"]), Some("color"));
        assert_eq!(
            nearest("ior", ["refractive_index"]),
            Some("refractive_index")
        );
        // A synonym whose target is not a candidate suggests nothing by itself.
        assert_eq!(nearest("ior", ["radius"]), None);
        assert_eq!(nearest("banana", fields), None);
        assert_eq!(nearest("x", ["y"]), Some("y"));
        assert_eq!(nearest("xy", ["ab"]), None);
    }

    #[test]
    fn the_message_quotes_as_the_format_does_and_is_empty_without_a_suggestion() {
        assert_eq!(
            did_you_mean("bdsf", ["bsdf", "shape"], "`"),
            " (did you mean `bsdf`?)"
        );
        assert_eq!(
            did_you_mean("glas", ["glass"], "\""),
            " (did you mean \"glass\"?)"
        );
        assert_eq!(did_you_mean("banana", ["glass"], "\""), "");
    }
}
