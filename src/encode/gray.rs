//! Binary-reflected Gray codes and the vertex sets of the logarithmic SOS2
//! encoding (Vielma and Nemhauser 2011, "Modeling disjunctive constraints with
//! a logarithmic number of binary variables and constraints", Math. Prog. 128).

/// Number of bits that index `count` items: `ceil(log2 count)` (0 for one item).
pub fn bits_for(count: usize) -> usize {
    if count <= 1 {
        0
    } else {
        (usize::BITS - (count - 1).leading_zeros()) as usize
    }
}

/// The Gray code of `s`.
pub fn gray(s: usize) -> usize {
    s ^ (s >> 1)
}

/// For SOS2 over `n` ordered members with segments `0..n-1` coded by `gray`:
/// for every bit `j`, the members all of whose adjacent segments have bit `j`
/// set (`left[j]`, switched off when `y_j = 0`) and those all of whose adjacent
/// segments have it clear (`right[j]`, switched off when `y_j = 1`).
///
/// A member next to two segments whose codes differ only in bit `d` lies in
/// one of the two sets for every bit but `d`, so with the binaries fixed to a
/// used code exactly that segment's two members stay free, and with an unused
/// code none does.
pub fn sos2_vertex_sets(n: usize) -> (Vec<Vec<usize>>, Vec<Vec<usize>>) {
    let segments = n - 1;
    let k = bits_for(segments);
    let mut left = vec![Vec::new(); k];
    let mut right = vec![Vec::new(); k];
    for i in 0..n {
        let adjacent: Vec<usize> = [i.checked_sub(1), (i < segments).then_some(i)]
            .into_iter()
            .flatten()
            .map(gray)
            .collect();
        for j in 0..k {
            if adjacent.iter().all(|c| c >> j & 1 == 1) {
                left[j].push(i);
            } else if adjacent.iter().all(|c| c >> j & 1 == 0) {
                right[j].push(i);
            }
        }
    }
    (left, right)
}

/// For SOS1 over `n` members with member `i` coded by `i` itself: for every bit
/// `j`, the members with bit `j` set and those with it clear.
pub fn sos1_member_sets(n: usize) -> (Vec<Vec<usize>>, Vec<Vec<usize>>) {
    let k = bits_for(n);
    let left = (0..k)
        .map(|j| (0..n).filter(|i| i >> j & 1 == 1).collect())
        .collect();
    let right = (0..k)
        .map(|j| (0..n).filter(|i| i >> j & 1 == 0).collect())
        .collect();
    (left, right)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bit_counts() {
        let expect = [
            (1, 0),
            (2, 1),
            (3, 2),
            (4, 2),
            (5, 3),
            (8, 3),
            (9, 4),
            (32, 5),
            (33, 6),
        ];
        for (n, k) in expect {
            assert_eq!(bits_for(n), k, "n = {n}");
        }
    }

    #[test]
    fn consecutive_gray_codes_differ_in_one_bit() {
        for s in 0..200 {
            assert_eq!((gray(s) ^ gray(s + 1)).count_ones(), 1);
        }
    }

    #[test]
    fn four_members_by_hand() {
        // segments 0, 1, 2 with codes 00, 01, 11
        let (left, right) = sos2_vertex_sets(4);
        // bit 0: set in segments 1 and 2 -> members 2 (segs 1, 2) and 3 (seg 2); clear only in seg 0 -> member 0
        assert_eq!(left[0], vec![2, 3]);
        assert_eq!(right[0], vec![0]);
        // bit 1: set only in segment 2 -> member 3; clear in segs 0, 1 -> members 0, 1
        assert_eq!(left[1], vec![3]);
        assert_eq!(right[1], vec![0, 1]);
    }
}
