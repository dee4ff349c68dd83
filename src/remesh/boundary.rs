//! Boundary of a triangle mesh: edges used by exactly one triangle.

/// The boundary of a triangle mesh as oriented edges `[from, to]`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Boundary {
    /// Boundary edges, oriented as in their triangle (body on the left),
    /// sorted ascending; see [`boundary_edges`].
    pub edges: Vec<[u64; 2]>,
}

/// Edges used by exactly one triangle of `triangles` (id triples,
/// counter-clockwise), oriented as in their triangle so that the body lies
/// to the left: with `d = x_to − x_from`, the outward unit normal is
/// `(d_y, −d_x)/|d|`. Sorted ascending. `O(T log T)`.
pub fn boundary_edges(triangles: &[[u64; 3]]) -> Vec<[u64; 2]> {
    // (unordered key, oriented edge), sorted by key: singletons are boundary.
    let mut e: Vec<([u64; 2], [u64; 2])> = triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| ([a.min(b), a.max(b)], [a, b]))
        .collect();
    e.sort_unstable();
    let mut out = Vec::new();
    let mut i = 0;
    while i < e.len() {
        let mut j = i + 1;
        while j < e.len() && e[j].0 == e[i].0 {
            j += 1;
        }
        if j - i == 1 {
            out.push(e[i].1);
        }
        i = j;
    }
    out.sort_unstable();
    out
}

impl Boundary {
    /// The boundary of `triangles` ([`boundary_edges`]).
    pub fn new(triangles: &[[u64; 3]]) -> Self {
        Boundary {
            edges: boundary_edges(triangles),
        }
    }

    /// Decomposes the edges into closed loops, each a vertex sequence
    /// `[v0, v1, …, vk]` standing for the edges `v0→v1, …, vk→v0`: the outer
    /// boundary counter-clockwise, holes clockwise. At a vertex with several
    /// outgoing edges (two parts of the body touching at a point) the
    /// lowest-id continuation is taken; any choice gives the same total
    /// signed (shoelace) area. Deterministic.
    ///
    /// For a consistently oriented mesh every vertex has as many incoming
    /// as outgoing boundary edges and all loops close; an edge set that
    /// does not close yields open chains (last vertex without an edge back
    /// to the first).
    pub fn loops(&self) -> Vec<Vec<u64>> {
        let edges = &self.edges; // sorted by `from`, then `to`
        let mut used = vec![false; edges.len()];
        let first_from = |v: u64| edges.partition_point(|e| e[0] < v);
        let mut loops = Vec::new();
        for start in 0..edges.len() {
            if used[start] {
                continue;
            }
            used[start] = true;
            let s = edges[start][0];
            let mut lp = vec![s];
            let mut cur = edges[start][1];
            while cur != s {
                lp.push(cur);
                let mut k = first_from(cur);
                while k < edges.len() && edges[k][0] == cur && used[k] {
                    k += 1;
                }
                if k == edges.len() || edges[k][0] != cur {
                    break; // open chain
                }
                used[k] = true;
                cur = edges[k][1];
            }
            loops.push(lp);
        }
        loops
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_of_two_triangles() {
        // 0 (0,0), 1 (1,0), 2 (1,1), 3 (0,1)
        let t = [[0, 1, 2], [0, 2, 3]];
        assert_eq!(boundary_edges(&t), vec![[0, 1], [1, 2], [2, 3], [3, 0]]);
        assert_eq!(Boundary::new(&t).loops(), vec![vec![0, 1, 2, 3]]);
    }

    #[test]
    fn bow_tie_gives_closed_loops() {
        // Two triangles touching at vertex 0.
        let t = [[0, 1, 2], [0, 3, 4]];
        let b = Boundary::new(&t);
        assert_eq!(b.edges.len(), 6);
        let loops = b.loops();
        let n: usize = loops.iter().map(Vec::len).sum();
        assert_eq!(n, 6);
        for lp in &loops {
            for w in 0..lp.len() {
                let e = [lp[w], lp[(w + 1) % lp.len()]];
                assert!(b.edges.binary_search(&e).is_ok());
            }
        }
    }
}
