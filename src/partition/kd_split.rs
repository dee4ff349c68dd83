//! Recursive coordinate bisection balanced by particle count.

use super::PartBox;

/// Subsets at least this large are split with `rayon::join`.
const PAR_MIN: usize = 16_384;

/// Splits the cloud `pos` into `parts` parts by recursive coordinate
/// bisection and returns, per part, the indices it owns, sorted ascending.
///
/// At each level the current subset of particles and the current range of
/// parts are split in two:
/// * the range of `q` parts into `⌊q/2⌋` (left) and `⌈q/2⌉` (right);
/// * the subset at the median along the longest extent of its bounding box
///   (`x` when the extents are equal), ordering particles by
///   `(coordinate, index)` so that ties are broken by index;
/// * the particle count in the same ratio, so that part `k` of `P` ends up
///   owning exactly `⌊(k+1)·N/P⌋ − ⌊k·N/P⌋` particles.
///
/// **Balance guarantee:** every part owns `⌊N/P⌋` or `⌈N/P⌉` particles, so
/// part sizes differ by at most one and each differs from the ideal share
/// `N/P` by less than one. With `P > N` some parts are empty.
///
/// The result depends only on `pos` and `parts` (deterministic, any thread
/// count). Cost `O(N log P)` on average.
///
/// # Panics
/// If `parts == 0` or `pos.len() > u32::MAX`. Coordinates should be finite
/// (NaN sorts last under `total_cmp` but has no meaningful position).
pub fn kd_split(pos: &[[f64; 2]], parts: usize) -> Vec<Vec<u32>> {
    assert!(parts >= 1, "kd_split: parts must be at least 1");
    let n = pos.len();
    assert!(
        u32::try_from(n).is_ok(),
        "kd_split: {n} particles exceed u32 local indices"
    );
    let mut idx: Vec<u32> = (0..n as u32).collect();
    let mut out = vec![Vec::new(); parts];
    split(pos, &mut idx, 0, parts, n, parts, &mut out);
    out
}

/// Number of particles part `k` of `parts` receives from [`kd_split`]:
/// `⌊(k+1)·N/P⌋ − ⌊k·N/P⌋`, that is `⌊N/P⌋` or `⌈N/P⌉`.
pub fn part_share(n: usize, parts: usize, k: usize) -> usize {
    cut(n, parts, k + 1) - cut(n, parts, k)
}

/// `⌊k·N/P⌋` without overflow.
fn cut(n: usize, parts: usize, k: usize) -> usize {
    ((k as u128 * n as u128) / parts as u128) as usize
}

/// Splits `idx` (the particles of parts `a..b`) into `out` (`b − a` slots).
fn split(
    pos: &[[f64; 2]],
    idx: &mut [u32],
    a: usize,
    b: usize,
    n: usize,
    parts: usize,
    out: &mut [Vec<u32>],
) {
    if b - a == 1 {
        let mut own = idx.to_vec();
        own.sort_unstable();
        out[0] = own;
        return;
    }
    let m = a + (b - a) / 2;
    let n_left = cut(n, parts, m) - cut(n, parts, a);
    debug_assert_eq!(idx.len(), cut(n, parts, b) - cut(n, parts, a));
    if n_left > 0 && n_left < idx.len() {
        let ext = PartBox::of(pos, idx).extent();
        let axis = if ext[0] >= ext[1] { 0 } else { 1 };
        idx.select_nth_unstable_by(n_left, |&i, &j| {
            pos[i as usize][axis]
                .total_cmp(&pos[j as usize][axis])
                .then(i.cmp(&j))
        });
    }
    let (il, ir) = idx.split_at_mut(n_left);
    let (ol, or) = out.split_at_mut(m - a);
    if il.len() + ir.len() >= PAR_MIN {
        rayon::join(
            || split(pos, il, a, m, n, parts, ol),
            || split(pos, ir, m, b, n, parts, or),
        );
    } else {
        split(pos, il, a, m, n, parts, ol);
        split(pos, ir, m, b, n, parts, or);
    }
}

/// Owner of every particle: `owner[i] = k` iff `owned[k]` contains `i`
/// (`u32::MAX` for a particle no part owns).
///
/// # Panics
/// If an index is `≥ n`.
pub fn owner_map(owned: &[Vec<u32>], n: usize) -> Vec<u32> {
    let mut owner = vec![u32::MAX; n];
    for (k, own) in owned.iter().enumerate() {
        for &i in own {
            owner[i as usize] = k as u32;
        }
    }
    owner
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(nx: usize, ny: usize) -> Vec<[f64; 2]> {
        (0..nx * ny)
            .map(|i| [(i % nx) as f64, (i / nx) as f64])
            .collect()
    }

    #[test]
    fn one_part_owns_everything() {
        let pos = grid(5, 3);
        let p = kd_split(&pos, 1);
        assert_eq!(p, vec![(0..15).collect::<Vec<u32>>()]);
    }

    #[test]
    fn splits_along_longest_extent_with_ties_by_index() {
        // 4 × 2 grid: longest extent is x; median cut between x = 1 and 2.
        let pos = grid(4, 2);
        let p = kd_split(&pos, 2);
        assert_eq!(p, vec![vec![0, 1, 4, 5], vec![2, 3, 6, 7]]);
        // All points equal: ties broken by index.
        let same = vec![[1.0, 1.0]; 5];
        assert_eq!(kd_split(&same, 2), vec![vec![0, 1], vec![2, 3, 4]]);
    }

    #[test]
    fn shares_are_floor_or_ceil_for_any_part_count() {
        let pos = grid(37, 23);
        let n = pos.len();
        for parts in 1..=20 {
            let p = kd_split(&pos, parts);
            let mut all: Vec<u32> = p.iter().flatten().copied().collect();
            all.sort_unstable();
            assert_eq!(all, (0..n as u32).collect::<Vec<_>>());
            for (k, own) in p.iter().enumerate() {
                assert_eq!(own.len(), part_share(n, parts, k));
                assert!(own.len() == n / parts || own.len() == n.div_ceil(parts));
                assert!(own.windows(2).all(|w| w[0] < w[1]));
            }
        }
    }

    #[test]
    fn more_parts_than_particles() {
        let pos = grid(2, 1);
        let p = kd_split(&pos, 5);
        assert_eq!(p.iter().map(Vec::len).sum::<usize>(), 2);
        assert!(p.iter().all(|o| o.len() <= 1));
        assert_eq!(kd_split(&[], 3), vec![Vec::<u32>::new(); 3]);
    }

    #[test]
    fn owner_map_inverts_the_split() {
        let pos = grid(9, 7);
        let p = kd_split(&pos, 4);
        let owner = owner_map(&p, pos.len());
        for (k, own) in p.iter().enumerate() {
            assert!(own.iter().all(|&i| owner[i as usize] == k as u32));
        }
    }

    #[test]
    #[should_panic(expected = "parts must be at least 1")]
    fn zero_parts_panics() {
        kd_split(&grid(2, 2), 0);
    }
}
