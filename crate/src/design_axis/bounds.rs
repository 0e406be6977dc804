//! Bounding circles over consecutive alignment elements (formats.md 1.1 "Design axis": locating
//! a point costs O(log N) plus a bounded number of iterations): a balanced binary tree built in
//! O(N), searched best-first by [`super::Alignment::closest`].

#[allow(unused_imports)]
use crate::fm::Libm;

/// A circle holding every point of some elements: (centre, radius).
pub(super) type Bound = ([f64; 2], f64);

/// A tree node: its bound, its element range `lo..hi` and its children (leaf: `None`).
pub(super) type TreeNode = (Bound, usize, usize, Option<(usize, usize)>);

/// A balanced binary tree of bounding circles over consecutive elements (O(N) to build), so
/// that the closest element to a point near the axis is found by visiting O(log N) nodes.
/// Node `k` covers elements `lo..hi`; a leaf's circle is centred on the element's middle point
/// with radius length/2 (every point of an element lies within half its length of its middle).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct BoundTree {
    /// Children are indices into `nodes`; the root is last.
    pub(super) nodes: Vec<TreeNode>,
}

impl BoundTree {
    pub(super) fn new(leaves: &[Bound]) -> BoundTree {
        fn build(nodes: &mut Vec<TreeNode>, leaves: &[Bound], lo: usize, hi: usize) -> usize {
            if hi - lo == 1 {
                nodes.push((leaves[lo], lo, hi, None));
                return nodes.len() - 1;
            }
            let mid = lo + (hi - lo) / 2;
            let a = build(nodes, leaves, lo, mid);
            let b = build(nodes, leaves, mid, hi);
            let bound = enclose(nodes[a].0, nodes[b].0);
            nodes.push((bound, lo, hi, Some((a, b))));
            nodes.len() - 1
        }
        let mut nodes = Vec::with_capacity(2 * leaves.len());
        build(&mut nodes, leaves, 0, leaves.len());
        BoundTree { nodes }
    }

    /// Lower bound of the distance from `p` to anything inside node `k`.
    pub(super) fn lower(&self, k: usize, p: [f64; 2]) -> f64 {
        let ((c, r), _, _, _) = self.nodes[k];
        ((p[0] - c[0]).l_hypot(p[1] - c[1]) - r).max(0.0)
    }
}

/// The smallest circle holding two circles.
fn enclose(a: Bound, b: Bound) -> Bound {
    let d = (b.0[0] - a.0[0]).l_hypot(b.0[1] - a.0[1]);
    if d + b.1 <= a.1 {
        return a;
    }
    if d + a.1 <= b.1 {
        return b;
    }
    let r = 0.5 * (d + a.1 + b.1);
    // Centre on the line of centres, at r − a.r from a's centre (d > 0 here).
    let t = (r - a.1) / d;
    let c = [
        a.0[0] + t * (b.0[0] - a.0[0]),
        a.0[1] + t * (b.0[1] - a.0[1]),
    ];
    // A little slack against rounding: the bound must never be too small.
    (c, r * (1.0 + 1e-12) + 1e-9)
}
