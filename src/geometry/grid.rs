//! A uniform grid of axis-aligned boxes, for the boxes that hold a point.

/// Axis-aligned boxes in a uniform grid, for the boxes that hold a point:
/// each box is listed in the grid cells it overlaps, or, where that is more
/// than [`BoxGrid::MAX_CELLS`] cells (a floor under many small bodies),
/// among the few checked for every point. A query then costs about the
/// boxes near the point, not one test per box (rigid bodies: contact
/// detection, the mesh's exclusion of triangles inside them).
#[derive(Debug, Clone)]
pub struct BoxGrid {
    lo: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    cells: Vec<Vec<usize>>,
    everywhere: Vec<usize>,
    boxes: Vec<([f64; 2], [f64; 2])>,
}

impl BoxGrid {
    /// Most cells a box is listed in.
    pub const MAX_CELLS: usize = 64;

    /// The grid of `boxes` (`(lo, hi)` corners), cells the size of the
    /// median box.
    pub fn new(boxes: Vec<([f64; 2], [f64; 2])>) -> Self {
        let count = boxes.len();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (a, b) in &boxes {
            for k in 0..2 {
                lo[k] = lo[k].min(a[k]);
                hi[k] = hi[k].max(b[k]);
            }
        }
        // Cells the size of the median box, at most about one per box.
        let mut sizes: Vec<f64> = boxes
            .iter()
            .map(|(a, b)| (b[0] - a[0]).max(b[1] - a[1]))
            .collect();
        sizes.sort_by(f64::total_cmp);
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let n = count.max(1) as f64;
        let cell = sizes
            .get(sizes.len() / 2)
            .copied()
            .unwrap_or(0.0)
            .max(extent / n.sqrt());
        let mut grid = BoxGrid {
            lo,
            cell,
            nx: 1,
            ny: 1,
            cells: vec![Vec::new()],
            everywhere: Vec::new(),
            boxes,
        };
        if !(cell.is_finite() && cell > 0.0) {
            grid.everywhere = (0..count).collect();
            return grid;
        }
        grid.nx = ((hi[0] - lo[0]) / cell).floor() as usize + 1;
        grid.ny = ((hi[1] - lo[1]) / cell).floor() as usize + 1;
        grid.cells = vec![Vec::new(); grid.nx * grid.ny];
        for k in 0..count {
            let (a, b) = grid.boxes[k];
            let (i0, j0) = grid.index(a);
            let (i1, j1) = grid.index(b);
            if (i1 - i0 + 1) * (j1 - j0 + 1) > Self::MAX_CELLS {
                grid.everywhere.push(k);
                continue;
            }
            for j in j0..=j1 {
                for i in i0..=i1 {
                    grid.cells[j * grid.nx + i].push(k);
                }
            }
        }
        grid
    }

    /// The cell of `p`, clamped into the grid.
    fn index(&self, p: [f64; 2]) -> (usize, usize) {
        let at = |x: f64, lo: f64, n: usize| {
            (((x - lo) / self.cell).floor().max(0.0) as usize).min(n - 1)
        };
        (at(p[0], self.lo[0], self.nx), at(p[1], self.lo[1], self.ny))
    }

    /// The index of every box that holds `p` (its boundary included), in
    /// no particular order.
    pub fn near(&self, p: [f64; 2]) -> impl Iterator<Item = usize> + '_ {
        let (i, j) = self.index(p);
        self.cells[j * self.nx + i]
            .iter()
            .chain(&self.everywhere)
            .copied()
            .filter(move |&k| {
                let (a, b) = self.boxes[k];
                p[0] >= a[0] && p[0] <= b[0] && p[1] >= a[1] && p[1] <= b[1]
            })
    }
}
