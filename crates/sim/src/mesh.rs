//! Triangle meshes of the sphere, of spherical caps and of spherical zones (caps with a hole).
//!
//! # Generator and why
//! We use a structured *ring* construction of our own rather than Delaunay refinement:
//! nodes lie on circles of latitude (rings) about the pole, the rings are spaced by
//! `√3/2·h(s)` in geodesic distance `s` from the pole and ring `k` carries
//! `n_k = round(2π R sin(s_k/R) / h(s_k))` equally spaced nodes, offset by half a spacing
//! from the previous ring; neighbouring rings are stitched by the classical "zipper"
//! (advance on the ring whose new diagonal is shorter). Reasons:
//! * the problem is axisymmetric before wrinkling: the pole (indenter) is a node, rings are
//!   circles of latitude so that a clamped or free edge is an exact circle and profiles
//!   `w(r)` are read off rings directly;
//! * the grading `h(s)` (h_min for `s < r_fine`, then growing linearly with slope
//!   `growth` up to `h_max`) is smooth by construction: the ring positions invert the
//!   cumulative integral `∫ ds/(√3/2 h)`, so the last ring lands exactly on the boundary;
//! * no dependency, deterministic, `O(n)`; triangles are nearly equilateral wherever `h`
//!   varies slowly (measured minimum angle ≥ 25° on the graded caps, see tests), the
//!   worst ones sit next to the pole fan and where `n_k` jumps.
//!
//! Triangles are oriented counter-clockwise seen from outside (normals point away from the
//! sphere centre, which is the origin).

/// Mesh-size function of the geodesic distance `s` from the pole (see module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sizing {
    /// element size near the pole \[m\]
    pub h_min: f64,
    /// element size far from the pole \[m\]
    pub h_max: f64,
    /// radius (geodesic) of the disk of size `h_min` about the pole \[m\]
    pub r_fine: f64,
    /// slope dh/ds of the size beyond `r_fine` (0.2 means 20 % growth per element)
    pub growth: f64,
}

impl Sizing {
    /// Uniform size `h`.
    pub fn uniform(h: f64) -> Self {
        Sizing {
            h_min: h,
            h_max: h,
            r_fine: 0.0,
            growth: 0.0,
        }
    }
    /// `h(s)`.
    pub fn h(&self, s: f64) -> f64 {
        if s <= self.r_fine {
            self.h_min
        } else {
            (self.h_min + self.growth * (s - self.r_fine)).min(self.h_max)
        }
    }
}

/// A mesh-size function `h(s)` of the geodesic distance from the pole.
pub trait SizeFunction {
    /// the element size at `s` \[m\]
    fn h(&self, s: f64) -> f64;
}

impl SizeFunction for Sizing {
    fn h(&self, s: f64) -> f64 {
        Sizing::h(self, s)
    }
}

/// A triangle mesh on a sphere of radius `radius` centred at the origin, built by rings.
#[derive(Clone, Debug)]
pub struct Mesh {
    /// sphere radius R \[m\]
    pub radius: f64,
    /// node positions (reference, on the sphere)
    pub nodes: Vec<[f64; 3]>,
    /// triangles, CCW seen from outside
    pub tris: Vec<[usize; 3]>,
    /// node indices of each ring, from the north pole (+z) outward; a pole node is a ring
    /// of one node
    pub rings: Vec<Vec<usize>>,
    /// geodesic distance from the north pole of each ring
    pub ring_s: Vec<f64>,
    /// number of trailing rings that are "ghost" rings beyond the physical edge (used to
    /// clamp: they and the edge ring are held fixed)
    pub ghost_rings: usize,
}

/// Options of the ring construction.
#[derive(Clone, Copy, Debug)]
struct RingSpec {
    radius: f64,
    s_start: f64,
    s_end: f64,
    south_pole: bool,
    ghost: usize,
    multiple: usize,
    aligned: bool,
    /// size measured from the nearer pole (refined at both poles)
    mirror: bool,
    /// ring phases: 0 = each ring offset by half a spacing from the previous one; j > 0
    /// adds a deterministic pseudo-random offset of up to ±j/2 spacings per ring
    jitter: f64,
    /// nodes on the first ring about the north pole (0 = `n_k` of the size function,
    /// 5 for `h` uniform near the pole): the pole fan's symmetry
    pole_fan: usize,
    /// m > 1: every ring's count is the nearest multiple of m (at least m) and the zipper
    /// of each ring pair is built in one sector of angle 2π/m and replicated, so that the
    /// rotation by 2π/m maps the mesh onto itself ([`crate::cyclic_symmetry`])
    sectors: usize,
}

impl RingSpec {
    fn h(&self, sizing: &dyn SizeFunction, s: f64) -> f64 {
        if self.mirror {
            sizing.h(s.min(std::f64::consts::PI * self.radius - s))
        } else {
            sizing.h(s)
        }
    }
}

impl Mesh {
    /// Spherical cap of half-angle `theta_max` (`theta_max = π` gives the whole sphere)
    /// graded by `sizing`; `ghost_rings` extra rings beyond the edge (for clamping).
    pub fn cap(radius: f64, theta_max: f64, sizing: &Sizing, ghost_rings: usize) -> Self {
        let closed = theta_max >= std::f64::consts::PI - 1e-12;
        build(
            &RingSpec {
                radius,
                s_start: 0.0,
                s_end: radius * theta_max.min(std::f64::consts::PI),
                south_pole: closed,
                ghost: if closed { 0 } else { ghost_rings },
                multiple: 1,
                aligned: false,
                mirror: false,
                jitter: 0.0,
                pole_fan: 0,
                sectors: 1,
            },
            sizing,
        )
    }

    /// As [`Mesh::cap`] with any size function and ring phases jittered by `jitter`
    /// spacings (0 = the regular half-spacing offset; see `RingSpec`), for a second,
    /// differently built mesh of the same shell.
    pub fn cap_sized(
        radius: f64,
        theta_max: f64,
        size: &dyn SizeFunction,
        ghost_rings: usize,
        jitter: f64,
    ) -> Self {
        Self::cap_with_pole_fan(radius, theta_max, size, ghost_rings, jitter, 0)
    }

    /// As [`Mesh::cap_sized`] with `pole_fan` nodes on the first ring about the pole
    /// (0 = the size function's count, 5 where `h` is uniform near the pole): a mesh whose
    /// pole fan has another symmetry (the 5-node fan imprints m = 5, 10 on the states).
    pub fn cap_with_pole_fan(
        radius: f64,
        theta_max: f64,
        size: &dyn SizeFunction,
        ghost_rings: usize,
        jitter: f64,
        pole_fan: usize,
    ) -> Self {
        let closed = theta_max >= std::f64::consts::PI - 1e-12;
        build(
            &RingSpec {
                radius,
                s_start: 0.0,
                s_end: radius * theta_max.min(std::f64::consts::PI),
                south_pole: closed,
                ghost: if closed { 0 } else { ghost_rings },
                multiple: 1,
                aligned: false,
                mirror: false,
                jitter,
                pole_fan,
                sectors: 1,
            },
            size,
        )
    }

    /// A cap (or, for `theta_max = π`, the sphere graded about both poles) with m-fold
    /// cyclic symmetry, `m = sectors ≥ 2`: the ring construction of [`Mesh::cap_sized`]
    /// with the same sizing and ring radii, each ring's count rounded to the nearest
    /// multiple of m (at least m) and the zipper built in one sector and replicated, so that
    /// the rotation by 2π/m about the axis maps node `i` of ring `k` to node
    /// `i + n_k/m (mod n_k)`, and faces and edges onto faces and edges (exactly, by index).
    /// Meshes for different m differ only by that rounding of the ring counts.
    pub fn cap_cyclic(
        radius: f64,
        theta_max: f64,
        size: &dyn SizeFunction,
        ghost_rings: usize,
        sectors: usize,
    ) -> Self {
        let closed = theta_max >= std::f64::consts::PI - 1e-12;
        build(
            &RingSpec {
                radius,
                s_start: 0.0,
                s_end: radius * theta_max.min(std::f64::consts::PI),
                south_pole: closed,
                ghost: if closed { 0 } else { ghost_rings },
                multiple: 1,
                aligned: false,
                mirror: closed,
                jitter: 0.0,
                pole_fan: 0,
                sectors: sectors.max(1),
            },
            size,
        )
    }

    /// As [`Mesh::sphere_two_poles`] with any size function and jittered ring phases.
    pub fn sphere_two_poles_sized(radius: f64, size: &dyn SizeFunction, jitter: f64) -> Self {
        build(
            &RingSpec {
                radius,
                s_start: 0.0,
                s_end: radius * std::f64::consts::PI,
                south_pole: true,
                ghost: 0,
                multiple: 1,
                aligned: false,
                mirror: true,
                jitter,
                pole_fan: 0,
                sectors: 1,
            },
            size,
        )
    }

    /// The whole sphere, graded about the north pole.
    pub fn sphere(radius: f64, sizing: &Sizing) -> Self {
        Self::cap(radius, std::f64::consts::PI, sizing, 0)
    }

    /// The whole sphere graded about both poles (`sizing` applied to the distance from the
    /// nearer pole), e.g. for an indenter at the north pole and a point support at the south.
    pub fn sphere_two_poles(radius: f64, sizing: &Sizing) -> Self {
        build(
            &RingSpec {
                radius,
                s_start: 0.0,
                s_end: radius * std::f64::consts::PI,
                south_pole: true,
                ghost: 0,
                multiple: 1,
                aligned: false,
                mirror: true,
                jitter: 0.0,
                pole_fan: 0,
                sectors: 1,
            },
            sizing,
        )
    }

    /// Zone between polar angles `theta0 < theta1` (e.g. the hemisphere with an 18° hole:
    /// `theta0 = 18°`, `theta1 = 90°`); every ring has a multiple of 4 nodes, with nodes at
    /// azimuths 0, 90°, 180°, 270°.
    pub fn zone(radius: f64, theta0: f64, theta1: f64, sizing: &Sizing) -> Self {
        build(
            &RingSpec {
                radius,
                s_start: radius * theta0,
                s_end: radius * theta1,
                south_pole: false,
                ghost: 0,
                multiple: 4,
                aligned: true,
                mirror: false,
                jitter: 0.0,
                pole_fan: 0,
                sectors: 1,
            },
            sizing,
        )
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes.len()
    }

    /// Ring index of the physical edge (the last ring that is not a ghost ring).
    pub fn edge_ring(&self) -> usize {
        self.rings.len() - 1 - self.ghost_rings
    }

    /// Quality measures of the mesh.
    pub fn quality(&self) -> MeshQuality {
        let mut min_angle = f64::INFINITY;
        let mut max_angle: f64 = 0.0;
        let mut hmin = f64::INFINITY;
        let mut hmax: f64 = 0.0;
        for t in &self.tris {
            let p = [self.nodes[t[0]], self.nodes[t[1]], self.nodes[t[2]]];
            for i in 0..3 {
                let a = sub(p[(i + 1) % 3], p[i]);
                let b = sub(p[(i + 2) % 3], p[i]);
                let ang = (dot(a, b) / (norm(a) * norm(b))).clamp(-1.0, 1.0).acos();
                min_angle = min_angle.min(ang);
                max_angle = max_angle.max(ang);
                hmin = hmin.min(norm(a));
                hmax = hmax.max(norm(a));
            }
        }
        MeshQuality {
            n_nodes: self.nodes.len(),
            n_tris: self.tris.len(),
            min_angle_deg: min_angle.to_degrees(),
            max_angle_deg: max_angle.to_degrees(),
            min_edge: hmin,
            max_edge: hmax,
        }
    }

    /// Rotates the mesh about the z axis by `angle`.
    pub fn rotate_z(&mut self, angle: f64) {
        let (s, c) = angle.sin_cos();
        for p in &mut self.nodes {
            let (x, y) = (p[0], p[1]);
            p[0] = c * x - s * y;
            p[1] = s * x + c * y;
        }
    }
}

/// Element quality report.
#[derive(Clone, Copy, Debug)]
pub struct MeshQuality {
    /// nodes
    pub n_nodes: usize,
    /// triangles
    pub n_tris: usize,
    /// smallest triangle angle \[deg\]
    pub min_angle_deg: f64,
    /// largest triangle angle \[deg\]
    pub max_angle_deg: f64,
    /// shortest edge \[m\]
    pub min_edge: f64,
    /// longest edge \[m\]
    pub max_edge: f64,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Ring positions s_0 < ... < s_K from s_start to s_end, spacing ≈ √3/2 h(s).
fn ring_positions(spec: &RingSpec, sizing: &dyn SizeFunction) -> Vec<f64> {
    let m = 20_000usize;
    let (a, b) = (spec.s_start, spec.s_end);
    let ds = (b - a) / m as f64;
    let mut cum = vec![0.0; m + 1];
    for i in 0..m {
        let s = a + (i as f64 + 0.5) * ds;
        cum[i + 1] = cum[i] + ds / (0.5 * 3f64.sqrt() * spec.h(sizing, s));
    }
    let total = cum[m];
    let k = (total.round() as usize).max(1);
    let mut out = Vec::with_capacity(k + 1);
    let mut i = 0;
    for r in 0..=k {
        let target = total * r as f64 / k as f64;
        while i < m && cum[i + 1] < target {
            i += 1;
        }
        let s = if r == k {
            b
        } else if r == 0 {
            a
        } else {
            let f = (target - cum[i]) / (cum[i + 1] - cum[i]).max(1e-300);
            a + (i as f64 + f) * ds
        };
        out.push(s);
    }
    out
}

fn build(spec: &RingSpec, sizing: &dyn SizeFunction) -> Mesh {
    let r = spec.radius;
    let mut s_list = ring_positions(spec, sizing);
    // ghost rings beyond the edge, same spacing as the last interval
    let last_ds = s_list[s_list.len() - 1] - s_list[s_list.len() - 2].min(s_list[s_list.len() - 1]);
    for g in 0..spec.ghost {
        let s = spec.s_end + (g + 1) as f64 * last_ds.max(1e-12);
        s_list.push(s.min(std::f64::consts::PI * r * 0.999));
    }
    let nr = s_list.len();
    let mut nodes: Vec<[f64; 3]> = Vec::new();
    let mut rings: Vec<Vec<usize>> = Vec::new();
    let mut phases: Vec<f64> = Vec::new();
    let mut prev_phase = 0.0;
    for (k, &s) in s_list.iter().enumerate() {
        let th = s / r;
        let rho = r * th.sin();
        let is_pole = (k == 0 && spec.s_start == 0.0) || (k == nr - 1 && spec.south_pole);
        if is_pole {
            let z = if k == 0 { r } else { -r };
            rings.push(vec![nodes.len()]);
            nodes.push([0.0, 0.0, z]);
            phases.push(0.0);
            continue;
        }
        let h = spec.h(sizing, s);
        let mut n = ((2.0 * std::f64::consts::PI * rho / h).round() as usize).max(3);
        if spec.multiple > 1 {
            n = n.div_ceil(spec.multiple).max(1) * spec.multiple;
        }
        if spec.sectors > 1 {
            let m = spec.sectors;
            n = ((n as f64 / m as f64).round() as usize).max(1) * m;
        }
        if k == 1 && spec.s_start == 0.0 && spec.pole_fan >= 3 {
            n = spec.pole_fan;
        }
        let dphi = 2.0 * std::f64::consts::PI / n as f64;
        let phase = if spec.aligned {
            0.0
        } else {
            // golden-ratio sequence: deterministic, equidistributed in [−½, ½)
            let u = (k as f64 * 0.618_033_988_749_895).fract() - 0.5;
            prev_phase + (0.5 + spec.jitter * u) * dphi
        };
        prev_phase = phase;
        let mut ring = Vec::with_capacity(n);
        for i in 0..n {
            let phi = phase + dphi * i as f64;
            ring.push(nodes.len());
            nodes.push([rho * phi.cos(), rho * phi.sin(), r * th.cos()]);
        }
        rings.push(ring);
        phases.push(phase);
    }
    let mut tris: Vec<[usize; 3]> = Vec::new();
    for k in 0..nr - 1 {
        let (a, b) = (&rings[k], &rings[k + 1]);
        if a.len() == 1 {
            for i in 0..b.len() {
                tris.push([a[0], b[i], b[(i + 1) % b.len()]]);
            }
        } else if b.len() == 1 {
            for i in 0..a.len() {
                tris.push([a[i], a[(i + 1) % a.len()], b[0]]);
            }
        } else if spec.sectors > 1 {
            zipper_sectors(&nodes, a, b, spec.sectors, &mut tris);
        } else {
            zipper(&nodes, a, b, &mut tris);
        }
    }
    // orient every triangle outward
    for t in &mut tris {
        let p = [nodes[t[0]], nodes[t[1]], nodes[t[2]]];
        let n = cross(sub(p[1], p[0]), sub(p[2], p[0]));
        let c = [
            p[0][0] + p[1][0] + p[2][0],
            p[0][1] + p[1][1] + p[2][1],
            p[0][2] + p[1][2] + p[2][2],
        ];
        if dot(n, c) < 0.0 {
            t.swap(1, 2);
        }
    }
    Mesh {
        radius: r,
        nodes,
        tris,
        rings,
        ring_s: s_list,
        ghost_rings: spec.ghost,
    }
}

fn azimuth(p: [f64; 3]) -> f64 {
    p[1].atan2(p[0])
}

/// Stitches ring `a` to ring `b` with `len(a) + len(b)` triangles.
fn zipper(nodes: &[[f64; 3]], a: &[usize], b: &[usize], tris: &mut Vec<[usize; 3]>) {
    let (na, nb) = (a.len(), b.len());
    let two_pi = 2.0 * std::f64::consts::PI;
    // start: b node closest in azimuth to a[0]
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
    let (mut i, mut j) = (0usize, 0usize);
    let ai = |i: usize| a[i % na];
    let bj = |j: usize| b[(j0 + j) % nb];
    while i < na || j < nb {
        let adv_a = if i == na {
            false
        } else if j == nb {
            true
        } else {
            let da = norm(sub(nodes[ai(i + 1)], nodes[bj(j)]));
            let db = norm(sub(nodes[ai(i)], nodes[bj(j + 1)]));
            da <= db
        };
        if adv_a {
            tris.push([ai(i), bj(j), ai(i + 1)]);
            i += 1;
        } else {
            tris.push([ai(i), bj(j), bj(j + 1)]);
            j += 1;
        }
    }
}

mod sector_zipper;
use sector_zipper::zipper_sectors;

#[cfg(test)]
mod tests;
