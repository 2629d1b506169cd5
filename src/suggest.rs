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
    let mut best: Option<(usize, S)> = None;
    for candidate in candidates {
        // Each edit changes the length by at most one: a candidate whose length differs by
        // more than `allowed` cannot be close, and costs no distance computation.
        if candidate.as_ref().chars().count().abs_diff(len) > allowed {
            continue;
        }
        let d = strsim::osa_distance(name, candidate.as_ref());
        if d > 0 && d <= allowed && best.as_ref().is_none_or(|(b, _)| d < *b) {
            best = Some((d, candidate));
        }
    }
    best.map(|(_, c)| c)
}
