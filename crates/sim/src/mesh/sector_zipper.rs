//! The zipper of an m-fold symmetric ring mesh ([`super::Mesh::cap_cyclic`]).

use super::{azimuth, norm, sub};

/// The zipper of [`super::zipper`] built in the first of `m` sectors (from `a[0]` and the `b` node
/// nearest to it in azimuth, `a.len()/m` and `b.len()/m` nodes further) and replicated by
/// index rotation in the others: every sector's triangles are the rotations of the first's.
pub(super) fn zipper_sectors(
    nodes: &[[f64; 3]],
    a: &[usize],
    b: &[usize],
    m: usize,
    tris: &mut Vec<[usize; 3]>,
) {
    let (na, nb) = (a.len(), b.len());
    let (ja, jb) = (na / m, nb / m);
    let two_pi = 2.0 * std::f64::consts::PI;
    let a0 = azimuth(nodes[a[0]]);
    let mut j0 = 0;
    let mut best = f64::INFINITY;
    for (j, &bj) in b.iter().enumerate() {
        let mut d = (azimuth(nodes[bj]) - a0).rem_euclid(two_pi);
        if d > std::f64::consts::PI {
            d = two_pi - d;
        }
        if d < best {
            best = d;
            j0 = j;
        }
    }
    // local triangles of sector 0: (ring, offset) of each corner, ring 0 = a, 1 = b
    let mut local: Vec<[(u8, usize); 3]> = Vec::with_capacity(ja + jb);
    let (mut i, mut j) = (0usize, 0usize);
    let pa = |i: usize| nodes[a[i % na]];
    let pb = |j: usize| nodes[b[(j0 + j) % nb]];
    while i < ja || j < jb {
        let adv_a = if i == ja {
            false
        } else if j == jb {
            true
        } else {
            norm(sub(pa(i + 1), pb(j))) <= norm(sub(pa(i), pb(j + 1)))
        };
        if adv_a {
            local.push([(0, i), (1, j), (0, i + 1)]);
            i += 1;
        } else {
            local.push([(0, i), (1, j), (1, j + 1)]);
            j += 1;
        }
    }
    for s in 0..m {
        for t in &local {
            tris.push(t.map(|(r, o)| {
                if r == 0 {
                    a[(o + s * ja) % na]
                } else {
                    b[(j0 + o + s * jb) % nb]
                }
            }));
        }
    }
}
