use super::*;

/// A cap built with another pole fan (7 or 6 nodes on the first ring instead of the 5
/// of `round(2π·√3/2)`): the fan has its count, the mesh is a disk and its triangles
/// stay as good as the default's (≥ 25°).
#[test]
fn cap_with_another_pole_fan() {
    let s = Sizing {
        h_min: 0.002,
        h_max: 0.02,
        r_fine: 0.02,
        growth: 0.2,
    };
    let base = Mesh::cap(1.0, 0.3, &s, 0);
    assert_eq!(base.rings[1].len(), 5);
    for fan in [6usize, 7] {
        let m = Mesh::cap_with_pole_fan(1.0, 0.3, &s, 0, 0.0, fan);
        assert_eq!(m.rings[1].len(), fan);
        assert_eq!(m.rings[2].len(), base.rings[2].len());
        assert_eq!(euler_characteristic(&m), 1);
        let q = m.quality();
        assert!(q.min_angle_deg >= 25.0, "fan {fan}: {q:?}");
    }
}

fn euler_characteristic(m: &Mesh) -> i64 {
    let mut edges = std::collections::HashSet::new();
    for t in &m.tris {
        for i in 0..3 {
            let (u, v) = (t[i], t[(i + 1) % 3]);
            edges.insert((u.min(v), u.max(v)));
        }
    }
    m.nodes.len() as i64 - edges.len() as i64 + m.tris.len() as i64
}

#[test]
fn sphere_is_closed_and_area_converges() {
    let m = Mesh::sphere(1.0, &Sizing::uniform(0.1));
    assert_eq!(euler_characteristic(&m), 2);
    let area: f64 = m
        .tris
        .iter()
        .map(|t| {
            let p = [m.nodes[t[0]], m.nodes[t[1]], m.nodes[t[2]]];
            0.5 * norm(cross(sub(p[1], p[0]), sub(p[2], p[0])))
        })
        .sum();
    let exact = 4.0 * std::f64::consts::PI;
    assert!((area - exact).abs() / exact < 5e-3, "area {area}");
    let q = m.quality();
    assert!(q.min_angle_deg > 25.0, "{q:?}");
}

#[test]
fn sphere_graded_at_both_poles() {
    let s = Sizing {
        h_min: 0.01,
        h_max: 0.1,
        r_fine: 0.05,
        growth: 0.2,
    };
    let m = Mesh::sphere_two_poles(1.0, &s);
    assert_eq!(euler_characteristic(&m), 2);
    let q = m.quality();
    assert!(q.min_angle_deg >= 25.0, "{q:?}");
    // rings next to both poles are equally fine
    let (a, b) = (
        m.ring_s[1],
        std::f64::consts::PI - m.ring_s[m.ring_s.len() - 2],
    );
    assert!((a - b).abs() < 0.2 * a, "{a} {b}");
}

#[test]
fn graded_cap_quality() {
    let s = Sizing {
        h_min: 0.002,
        h_max: 0.02,
        r_fine: 0.02,
        growth: 0.2,
    };
    let m = Mesh::cap(1.0, 0.3, &s, 1);
    let q = m.quality();
    assert_eq!(euler_characteristic(&m), 1);
    assert!(q.min_angle_deg >= 25.0, "{q:?}");
    assert!(q.max_edge < 1.6 * 0.02 && q.min_edge > 0.5 * 0.002, "{q:?}");
    // edge ring lies on the cap edge
    let e = m.edge_ring();
    assert!((m.ring_s[e] - 0.3).abs() < 1e-12);
}

#[test]
fn zone_has_nodes_at_quarter_azimuths() {
    let m = Mesh::zone(
        10.0,
        18f64.to_radians(),
        90f64.to_radians(),
        &Sizing::uniform(0.6),
    );
    assert_eq!(euler_characteristic(&m), 0);
    let eq = m.rings.last().expect("rings");
    assert_eq!(eq.len() % 4, 0);
    let p = m.nodes[eq[0]];
    assert!((p[0] - 10.0).abs() < 1e-12 && p[1].abs() < 1e-12 && p[2].abs() < 1e-9);
}
