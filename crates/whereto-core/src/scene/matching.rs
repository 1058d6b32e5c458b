//! Bipartite matching of objects to slots: decides whether a complete feasible
//! arrangement exists (so an unsatisfiable scene is an error, never a hang).

/// Find a slot for every object such that no slot is used twice, where object `i` may use
/// the slots in `candidates[i]`. Returns the slot per object, or the objects left unmatched
/// by a maximum matching (Kuhn's augmenting paths, O(N·E)).
pub fn perfect_matching(
    candidates: &[Vec<usize>],
    n_slots: usize,
) -> Result<Vec<usize>, Vec<usize>> {
    let n = candidates.len();
    let mut slot_owner: Vec<Option<usize>> = vec![None; n_slots];
    let mut unmatched = Vec::new();
    for i in 0..n {
        let mut seen = vec![false; n_slots];
        if !augment(i, candidates, &mut slot_owner, &mut seen) {
            unmatched.push(i);
        }
    }
    if !unmatched.is_empty() {
        return Err(unmatched);
    }
    let mut out = vec![usize::MAX; n];
    for (s, owner) in slot_owner.iter().enumerate() {
        if let Some(i) = owner {
            out[*i] = s;
        }
    }
    Ok(out)
}

fn augment(
    i: usize,
    candidates: &[Vec<usize>],
    owner: &mut [Option<usize>],
    seen: &mut [bool],
) -> bool {
    // Iterative DFS would avoid deep recursion; N is bounded by validation (≤ 1000), so the
    // recursion depth is bounded too.
    for &s in &candidates[i] {
        if s >= owner.len() || seen[s] {
            continue;
        }
        seen[s] = true;
        let free = match owner[s] {
            None => true,
            Some(j) => augment(j, candidates, owner, seen),
        };
        if free {
            owner[s] = Some(i);
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_matching_that_needs_augmenting() {
        // object 0 can use 0 or 1, object 1 only 0.
        let m = perfect_matching(&[vec![0, 1], vec![0]], 2).unwrap();
        assert_eq!(m, vec![1, 0]);
    }

    #[test]
    fn reports_unmatched_objects() {
        let err = perfect_matching(&[vec![0], vec![0], vec![1]], 2).unwrap_err();
        assert_eq!(err, vec![1]);
    }
}
