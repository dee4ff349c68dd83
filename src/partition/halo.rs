//! Halo: the non-owned particles within a distance of a part's box.

use super::PartBox;

/// Leaf size of the box-query tree.
const LEAF: usize = 32;

/// Indices of every particle *not* owned by `part` whose Euclidean distance
/// to the part's box ([`PartBox::of`] its owned particles) is at most
/// `width`, sorted ascending.
///
/// `owned[k]` lists the indices owned by part `k` (as from
/// [`kd_split`](super::kd_split)); only `owned[part]` decides what is
/// excluded, so particles owned by no part can appear in a halo. Builds a
/// box-query tree over `pos`: `O(N log N + H)` for a halo of `H` particles.
/// To compute the halos of all parts, build one [`HaloIndex`] and query it
/// per part instead (as [`build_parts`](super::build_parts) does).
///
/// # Panics
/// If `part ≥ owned.len()` or an owned index is out of range of `pos`.
pub fn halo(pos: &[[f64; 2]], owned: &[Vec<u32>], part: usize, width: f64) -> Vec<u32> {
    let mut mine = vec![false; pos.len()];
    for &i in &owned[part] {
        mine[i as usize] = true;
    }
    let bx = PartBox::of(pos, &owned[part]);
    HaloIndex::new(pos).query(&bx, width, |i| !mine[i as usize])
}

/// A static 2-d tree over a cloud for "all points within `w` of a box"
/// queries, built once in `O(N log N)` and queried in
/// `O(√N + k)` per box.
#[derive(Debug, Clone)]
pub struct HaloIndex<'a> {
    pos: &'a [[f64; 2]],
    idx: Vec<u32>,
    nodes: Vec<Node>,
}

/// A tree node: its points are `idx[lo..hi]`, inside `bbox`.
#[derive(Debug, Clone)]
struct Node {
    bbox: PartBox,
    lo: usize,
    hi: usize,
    /// Children (`None` for a leaf).
    kids: Option<(usize, usize)>,
}

impl<'a> HaloIndex<'a> {
    /// Builds the tree over `pos` (indices must fit `u32`).
    ///
    /// # Panics
    /// If `pos.len() > u32::MAX`.
    pub fn new(pos: &'a [[f64; 2]]) -> Self {
        assert!(
            u32::try_from(pos.len()).is_ok(),
            "HaloIndex: too many points"
        );
        let mut t = HaloIndex {
            pos,
            idx: (0..pos.len() as u32).collect(),
            nodes: Vec::new(),
        };
        if !pos.is_empty() {
            t.build(0, pos.len());
        }
        t
    }

    /// Builds the node of `idx[lo..hi]`, returns its number.
    fn build(&mut self, lo: usize, hi: usize) -> usize {
        let bbox = PartBox::of(self.pos, &self.idx[lo..hi]);
        let me = self.nodes.len();
        self.nodes.push(Node {
            bbox,
            lo,
            hi,
            kids: None,
        });
        if hi - lo > LEAF {
            let ext = bbox.extent();
            let axis = if ext[0] >= ext[1] { 0 } else { 1 };
            let mid = (hi - lo) / 2;
            let pos = self.pos;
            self.idx[lo..hi].select_nth_unstable_by(mid, |&i, &j| {
                pos[i as usize][axis].total_cmp(&pos[j as usize][axis])
            });
            let l = self.build(lo, lo + mid);
            let r = self.build(lo + mid, hi);
            self.nodes[me].kids = Some((l, r));
        }
        me
    }

    /// Indices `i` with `keep(i)` whose distance to `bx` is at most `width`,
    /// sorted ascending. An empty box gives an empty result.
    pub fn query(&self, bx: &PartBox, width: f64, keep: impl Fn(u32) -> bool) -> Vec<u32> {
        let mut out = Vec::new();
        if self.nodes.is_empty() || bx.is_empty() {
            return out;
        }
        let w2 = width * width;
        let mut stack = vec![0usize];
        while let Some(k) = stack.pop() {
            let nd = &self.nodes[k];
            if box_gap2(&nd.bbox, bx) > w2 {
                continue;
            }
            match nd.kids {
                Some((l, r)) => {
                    stack.push(l);
                    stack.push(r);
                }
                None => out.extend(
                    self.idx[nd.lo..nd.hi]
                        .iter()
                        .copied()
                        .filter(|&i| bx.dist2(self.pos[i as usize]) <= w2 && keep(i)),
                ),
            }
        }
        out.sort_unstable();
        out
    }
}

/// Squared distance between two non-empty boxes.
fn box_gap2(a: &PartBox, b: &PartBox) -> f64 {
    let mut d2 = 0.0;
    for d in 0..2 {
        let g = (a.min[d] - b.max[d]).max(b.min[d] - a.max[d]).max(0.0);
        d2 += g * g;
    }
    d2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::partition::kd_split;

    fn cloud(n: usize) -> Vec<[f64; 2]> {
        // Deterministic scatter (Weyl sequence) in [0, 3] × [0, 1].
        (0..n)
            .map(|i| {
                let a = (i as f64 * 0.618_033_988_749_895).fract();
                let b = (i as f64 * 0.754_877_666_246_693).fract();
                [3.0 * a, b]
            })
            .collect()
    }

    #[test]
    fn halo_matches_brute_force() {
        let pos = cloud(3000);
        for parts in [1, 2, 3, 5] {
            let owned = kd_split(&pos, parts);
            for (k, own) in owned.iter().enumerate() {
                let bx = PartBox::of(&pos, own);
                for w in [0.0, 0.05, 0.3] {
                    let got = halo(&pos, &owned, k, w);
                    let want: Vec<u32> = (0..pos.len() as u32)
                        .filter(|i| own.binary_search(i).is_err())
                        .filter(|&i| bx.dist2(pos[i as usize]) <= w * w)
                        .collect();
                    assert_eq!(got, want, "parts {parts} part {k} width {w}");
                    if parts == 1 {
                        assert!(got.is_empty());
                    }
                }
            }
        }
    }

    #[test]
    fn empty_part_has_empty_halo() {
        let pos = cloud(2);
        let owned = kd_split(&pos, 4);
        let empty = owned.iter().position(Vec::is_empty).unwrap();
        assert!(halo(&pos, &owned, empty, 10.0).is_empty());
    }
}
