//! "Did you mean": the closest known name to a misspelt one, by Levenshtein distance over
//! characters (`strsim`).

/// The closest candidate to `name` by edit distance, if it is close enough to be a likely typo.
pub fn suggest<'a, I: IntoIterator<Item = &'a str>>(name: &str, candidates: I) -> Option<String> {
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == name {
            continue;
        }
        let d = strsim::levenshtein(name, c);
        let limit = (name.chars().count().max(c.chars().count()) / 3).max(1);
        if d <= limit && best.is_none_or(|(bd, bc)| d < bd || (d == bd && c < bc)) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_pick_the_closest_name() {
        assert_eq!(suggest("stifness", ["stiffness", "damping", "mass"]), Some("stiffness".into()));
        assert_eq!(suggest("zzz", ["stiffness", "damping"]), None);
        assert_eq!(strsim::levenshtein("kitten", "sitting"), 3);
        // Levenshtein, not Damerau: a swap of two letters costs two edits, too many for a
        // two-letter name (the hand-written distance this replaced counted the same).
        assert_eq!(suggest("ab", ["ba"]), None);
        // Over characters, not bytes.
        assert_eq!(suggest("µm", ["um"]), Some("um".into()));
    }
}
