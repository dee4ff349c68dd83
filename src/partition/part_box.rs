//! Axis-aligned bounding box of the particles a part owns.

/// Axis-aligned bounding box `[min, max]` of a part's owned particles.
///
/// An empty part has the *empty box* `min = +∞`, `max = −∞`: every point is
/// at infinite distance from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartBox {
    /// Lower corner `(x_min, y_min)`.
    pub min: [f64; 2],
    /// Upper corner `(x_max, y_max)`.
    pub max: [f64; 2],
}

impl PartBox {
    /// The empty box (`min = +∞`, `max = −∞`).
    pub const EMPTY: PartBox = PartBox {
        min: [f64::INFINITY; 2],
        max: [f64::NEG_INFINITY; 2],
    };

    /// Bounding box of `pos[i]` for `i` in `idx` ([`PartBox::EMPTY`] when
    /// `idx` is empty).
    ///
    /// # Panics
    /// If an index is out of range of `pos`.
    pub fn of(pos: &[[f64; 2]], idx: &[u32]) -> PartBox {
        let mut b = PartBox::EMPTY;
        for &i in idx {
            b.include(pos[i as usize]);
        }
        b
    }

    /// Grows the box to contain `p`.
    pub fn include(&mut self, p: [f64; 2]) {
        for d in 0..2 {
            self.min[d] = self.min[d].min(p[d]);
            self.max[d] = self.max[d].max(p[d]);
        }
    }

    /// Whether the box contains no point.
    pub fn is_empty(&self) -> bool {
        // Negated so that a box with NaN bounds counts as empty.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let empty = !(self.min[0] <= self.max[0] && self.min[1] <= self.max[1]);
        empty
    }

    /// Extent `max − min` per axis (negative infinity for the empty box).
    pub fn extent(&self) -> [f64; 2] {
        [self.max[0] - self.min[0], self.max[1] - self.min[1]]
    }

    /// Squared Euclidean distance from `p` to the box, zero inside it,
    /// `+∞` for the empty box:
    /// `d² = Σ_d max(min_d − p_d, 0, p_d − max_d)²`.
    pub fn dist2(&self, p: [f64; 2]) -> f64 {
        if self.is_empty() {
            return f64::INFINITY;
        }
        let mut d2 = 0.0;
        for d in 0..2 {
            let e = (self.min[d] - p[d]).max(p[d] - self.max[d]).max(0.0);
            d2 += e * e;
        }
        d2
    }

    /// The box grown by `w` on every side (still empty if it was empty).
    pub fn expanded(&self, w: f64) -> PartBox {
        if self.is_empty() {
            return PartBox::EMPTY;
        }
        PartBox {
            min: [self.min[0] - w, self.min[1] - w],
            max: [self.max[0] + w, self.max[1] + w],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_of_points_and_distance() {
        let pos = [[0.0, 0.0], [2.0, 1.0], [1.0, -1.0], [9.0, 9.0]];
        let b = PartBox::of(&pos, &[0, 1, 2]);
        assert_eq!(b.min, [0.0, -1.0]);
        assert_eq!(b.max, [2.0, 1.0]);
        assert_eq!(b.extent(), [2.0, 2.0]);
        assert_eq!(b.dist2([1.0, 0.0]), 0.0);
        assert_eq!(b.dist2([3.0, 0.0]), 1.0);
        assert_eq!(b.dist2([5.0, 5.0]), 9.0 + 16.0);
        assert_eq!(b.dist2([-1.0, -3.0]), 1.0 + 4.0);
    }

    #[test]
    fn empty_box_is_infinitely_far() {
        let b = PartBox::of(&[[0.0, 0.0]], &[]);
        assert!(b.is_empty());
        assert_eq!(b.dist2([0.0, 0.0]), f64::INFINITY);
        assert!(b.expanded(1.0).is_empty());
    }
}
