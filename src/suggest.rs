//! "Did you mean …?" suggestions for misspelt names.

use smallvec::SmallVec;

/// The candidate closest to `name`, if it is close enough to be a plausible typo: a few
/// insertions, deletions, substitutions or swaps, fewer for short names.
pub fn closest<S: AsRef<str>>(name: &str, candidates: impl IntoIterator<Item = S>) -> Option<S> {
    let mut candidates = Candidates::new(candidates);
    let i = candidates.closest_index(name)?;
    Some(candidates.0.swap_remove(i).0)
}

/// Candidate names read once, for looking up many names among the same ones (each predicate
/// nothing produces against every one that is produced).
pub struct Candidates<S>(Vec<(S, Letters)>);

impl<S: AsRef<str>> Candidates<S> {
    /// The names, each with its letters.
    pub fn new(names: impl IntoIterator<Item = S>) -> Self {
        let with_letters = |s: S| {
            let letters = Letters::of(s.as_ref());
            (s, letters)
        };
        Candidates(names.into_iter().map(with_letters).collect())
    }

    /// The candidate closest to `name`, as [`closest`] finds it.
    pub fn closest(&self, name: &str) -> Option<&S> {
        self.closest_index(name).map(|i| &self.0[i].0)
    }

    fn closest_index(&self, name: &str) -> Option<usize> {
        let letters = Letters::of(name);
        let len = letters.0.len();
        let allowed = match len {
            0..=4 => 1,
            5..=8 => 2,
            _ => 3,
        };
        let mut best: Option<(usize, usize)> = None;
        for (i, (candidate, theirs)) in self.0.iter().enumerate() {
            // Each edit changes the length by at most one, and the letters by at most one each
            // way: a candidate further off than `allowed` in either cannot be close, and costs
            // no distance computation (which allocates).
            if theirs.0.len().abs_diff(len) > allowed || letters.apart(theirs) > allowed {
                continue;
            }
            let d = strsim::osa_distance(name, candidate.as_ref());
            if d > 0 && d <= allowed && best.is_none_or(|(b, _)| d < b) {
                best = Some((d, i));
            }
        }
        best.map(|(_, i)| i)
    }
}

/// A name's characters, sorted: a multiset that two names are compared by in one merge.
struct Letters(SmallVec<[char; 24]>);

impl Letters {
    fn of(name: &str) -> Letters {
        let mut chars: SmallVec<[char; 24]> = name.chars().collect();
        chars.sort_unstable();
        Letters(chars)
    }

    /// A lower bound on the edit distance between the two names: the larger of the number of
    /// characters one has beyond the other's. (A swap changes neither; any other edit adds to
    /// at most one side of each.)
    fn apart(&self, other: &Letters) -> usize {
        let (a, b) = (&self.0, &other.0);
        let (mut i, mut j, mut common) = (0, 0, 0);
        while i < a.len() && j < b.len() {
            match a[i].cmp(&b[j]) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => {
                    common += 1;
                    i += 1;
                    j += 1;
                }
            }
        }
        (a.len() - common).max(b.len() - common)
    }
}

#[cfg(test)]
mod tests {
    use super::{Candidates, closest};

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

    #[test]
    fn candidates_read_once_answer_as_closest_does() {
        let known = ["on-table", "clear", "holding", "hand-empty", "état"];
        let candidates = Candidates::new(known);
        for name in ["ontable", "claer", "holdnig", "etat", "table-on", "clear", "xyzzy", ""] {
            assert_eq!(candidates.closest(name).copied(), closest(name, known), "{name}");
        }
    }
}
