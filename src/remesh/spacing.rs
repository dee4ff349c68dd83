//! Local particle spacing `h` from nearest neighbours.

use std::num::NonZeroUsize;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;

/// Local spacing `h_i = min_{j≠i} |x_i − x_j|`: the distance from each
/// particle to its nearest other particle, `[N]`.
///
/// Uses a kiddo kd-tree (squared distances, rooted here) and queries the
/// particles in parallel with rayon; the result depends only on `pos`.
/// Coincident particles get `h = 0`; with fewer than two particles every
/// `h` is `+∞`.
///
/// # Panics
/// If `pos.len() > u32::MAX`.
pub fn nearest_neighbour_distance(pos: &[[f64; 2]]) -> Vec<f64> {
    if pos.len() < 2 {
        return vec![f64::INFINITY; pos.len()];
    }
    let tree: ImmutableKdTree<f64, 2> = ImmutableKdTree::new_from_slice(pos)
        .expect("nearest_neighbour_distance: kd-tree construction");
    let two = NonZeroUsize::new(2).expect("2 > 0");
    pos.par_iter()
        .map(|p| {
            // The two nearest items are the particle itself (distance 0)
            // and its nearest neighbour; the second-smallest squared
            // distance is the neighbour's, also when duplicates exist.
            let nn = tree
                .query(p)
                .nearest_n::<SquaredEuclidean<f64>>(two)
                .execute();
            nn[1].distance.sqrt()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_of_small_sets() {
        assert!(nearest_neighbour_distance(&[]).is_empty());
        assert_eq!(
            nearest_neighbour_distance(&[[1.0, 2.0]]),
            vec![f64::INFINITY]
        );
        let h = nearest_neighbour_distance(&[[0.0, 0.0], [3.0, 4.0], [3.0, 5.0], [3.0, 5.0]]);
        assert_eq!(h, vec![5.0, 1.0, 0.0, 0.0]);
    }
}
