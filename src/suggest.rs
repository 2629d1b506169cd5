//! "Did you mean …?" suggestions for misspelt names.

/// The candidate closest to `name`, if it is close enough to be a plausible typo: a few
/// insertions, deletions, substitutions or swaps, fewer for short names.
pub fn closest<S: AsRef<str>>(name: &str, candidates: impl IntoIterator<Item = S>) -> Option<S> {
    let len = name.chars().count();
    let allowed = match len {
        0..=4 => 1,
        5..=8 => 2,
        _ => 3,
    };
    let letters = Letters::of(name);
    let mut best: Option<(usize, S)> = None;
    for candidate in candidates {
        // Each edit changes the length by at most one, and the letters by at most one each
        // way: a candidate further off than `allowed` in either cannot be close, and costs no
        // distance computation (which allocates).
        if candidate.as_ref().chars().count().abs_diff(len) > allowed
            || letters.as_ref().zip(Letters::of(candidate.as_ref())).is_some_and(|(a, b)| a.apart(&b) > allowed)
        {
            continue;
        }
        let d = strsim::osa_distance(name, candidate.as_ref());
        if d > 0 && d <= allowed && best.as_ref().is_none_or(|(b, _)| d < *b) {
            best = Some((d, candidate));
        }
    }
    best.map(|(_, c)| c)
}

/// How often each ASCII character occurs in a name (`None` for a name with other characters).
struct Letters([u8; 128]);

impl Letters {
    fn of(name: &str) -> Option<Letters> {
        let mut counts = [0u8; 128];
        for b in name.bytes() {
            let slot = counts.get_mut(usize::from(b))?;
            *slot = slot.saturating_add(1);
        }
        Some(Letters(counts))
    }

    /// A lower bound on the edit distance between the two names: the larger of the number of
    /// characters one has beyond the other's. (A swap changes neither; any other edit adds to
    /// at most one side of each.)
    fn apart(&self, other: &Letters) -> usize {
        let (mut more, mut fewer) = (0usize, 0usize);
        for (a, b) in self.0.iter().zip(other.0.iter()) {
            more += usize::from(a.saturating_sub(*b));
            fewer += usize::from(b.saturating_sub(*a));
        }
        more.max(fewer)
    }
}

#[cfg(test)]
mod tests {
    use super::closest;

    #[test]
    fn typos_are_found_and_distant_names_are_not() {
        let known = ["on-table", "clear", "holding", "hand-empty", "état"];
        assert_eq!(closest("ontable", known), Some("on-table"));
        assert_eq!(closest("claer", known), Some("clear"), "a swap is one edit");
        assert_eq!(closest("holdnig", known), Some("holding"));
        assert_eq!(closest("etat", known), Some("état"), "non-ASCII names are compared too");
        assert_eq!(closest("table-on", known), None, "same letters, far apart");
        assert_eq!(closest("clear", known), None, "the name itself is no suggestion");
        assert_eq!(closest("xyzzy", known), None);
    }
}
