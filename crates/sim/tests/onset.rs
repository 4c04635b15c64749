//! The onset of wrinkling found on purpose (issue 10, item 1): along the axisymmetric branch
//! of the paper's shell (τ = 52.5) the lowest Hessian eigenvalue crosses zero; the run
//! brackets the crossing, switches branch along the critical mode and lands on a stable
//! wrinkled state.
//!
//! Independent references: the hoop stress of the axisymmetric model with bending
//! (`shellindent axisym --onset --tau 52.5`, Δ = 2.481) must turn compressive *before* the
//! 3D shell buckles (a compressive zone has to be wide and deep enough to hold a wrinkle
//! against bending and curvature), and the critical azimuthal number is compared with the
//! tension field's m* at the same depth (`shellindent wrinkles`), a far-from-threshold
//! prediction that can only be expected to hold to tens of percent at the onset.

#![allow(clippy::field_reassign_with_default)]

use shellindent_sim::config::SimConfig;
use shellindent_sim::run::run;
use shellindent_theory::bending::BendingShell;
use shellindent_theory::energies::energies;
use shellindent_theory::tension_field::TensionField;
use shellindent_theory::Model;
use shellindent_theory::Scales;

fn scales(cfg: &SimConfig) -> Scales {
    cfg.shell.scales().expect("physical")
}

/// A coarse cap of the paper's shell (r ≤ 0.16 m, h = 6 mm in r < 10 cm: about 5 elements
/// per wavelength of the m ≈ 10 wrinkles at r ≈ 5 cm), two load steps to Δ = 4.4.
/// Ignored: minutes on the loaded 2-core machine; the fast
/// tests of its parts are `modes::tests`, `spectrum::tests`, `stability::tests`.
/// `cargo test -p shellindent-sim --release --test onset -- --ignored --nocapture`
#[test]
#[ignore]
fn paper_shell_loses_stability_after_the_hoop_stress_onset() {
    let mut cfg = SimConfig::default();
    cfg.mesh.cap_angle = 0.16;
    cfg.mesh.h_min = 6e-3;
    cfg.mesh.r_fine = 0.1;
    cfg.mesh.h_max = 1.5e-2;
    let sc = scales(&cfg);
    cfg.indent.depth = sc.depth_to_si(4.4);
    cfg.indent.steps = 2;
    cfg.stability.onset_resolution = 0.05;
    // the eigenpairs at every state, the wrinkled ones included (checked below)
    cfg.stability.every_step = true;
    let res = run(&cfg, None, &mut |_| {}).unwrap_or_else(|e| panic!("run: {e}"));
    for s in &res.steps {
        println!(
            "Δ = {:.4}: {:?}, stable {}, λ₁ = {:?}, lowest mode m = {:?}, state m = {:?}, envelope {:.3e} m, switched {}",
            sc.depth_to_dimensionless(s.depth),
            s.stats.status,
            s.stats.stable,
            s.stability.as_ref().map(|st| st.lowest()),
            s.stability.as_ref().and_then(|st| st.mode_m),
            s.wrinkle_m,
            s.wrinkle_amplitude,
            s.switched
        );
    }
    let onset = res.onset.clone().expect("the path crosses the onset");
    let dc = sc.depth_to_dimensionless(onset.depth);
    let hoop = BendingShell::new(sc.tau, 0.3)
        .expect("model")
        .onset(1e-8)
        .expect("hoop onset")
        .delta_c;
    let m_c = onset.m.expect("critical mode has an azimuthal number");
    let tf = TensionField::default()
        .solve_depth(dc, None)
        .expect("tension field");
    let m_star = energies(&tf, sc.tau, 0.3).expect("energies").wrinkle_number;
    println!(
        "onset: Δ_c = {dc:.4} ({}, bracket δ {:.4e}..{:.4e} m, λ {:?} / {:?}), m_c = {m_c}; hoop-stress onset Δ = {hoop:.4}; m* = {m_star:.2}; nodes {}",
        onset.method,
        onset.stable_depth,
        onset.beyond_depth,
        onset.stable_eigenvalue,
        onset.beyond_eigenvalue,
        res.model.n_nodes()
    );
    assert_eq!(onset.method, "interpolated", "{onset:?}");
    assert!(onset.switched, "the branch was switched on purpose");
    assert!(
        onset.stable_eigenvalue.is_some_and(|l| l > 0.0)
            && onset.beyond_eigenvalue.is_some_and(|l| l < 0.0),
        "{onset:?}"
    );
    // the 3D shell buckles after its hoop stress turned compressive, and not far after
    assert!(dc > hoop && dc < 4.4, "Δ_c = {dc}, hoop onset {hoop}");
    assert!(
        (m_c as f64) > 0.6 * m_star && (m_c as f64) < 1.6 * m_star,
        "m_c = {m_c}, m* = {m_star}"
    );
    // every accepted state is a converged, stable equilibrium; the last ones are wrinkled
    // with the critical mode's number
    for s in &res.steps {
        assert!(s.stats.status.is_success() && s.stats.stable, "{s:?}");
    }
    let last = res.steps.last().expect("steps");
    assert!(
        last.wrinkle_amplitude > 0.1 * cfg.shell.thickness,
        "{last:?}"
    );
    assert!(last.stability.as_ref().is_some_and(|s| s.lowest() > 0.0));
}

/// A run that wrinkles on purpose, small enough for CI (a 0.15 rad cap of the paper's shell,
/// h = 5 mm to r = 10 cm: about 8 elements per wavelength of the m = 10 wrinkles at
/// r ≈ 6 cm; three load steps to Δ = 3.9 and the bisection of the onset to 2 %). Measured:
/// 324 s with its build on the shared 2-core machine at load 13–16 (the theory's onset
/// included).
///
/// Independent references: the linear stability of the axisymmetric state of the theory
/// with bending (`shellindent_theory::stability::onset`, the shallow-shell equations,
/// Δ_c = 3.808, m_c = 10 at τ = 52.5) and the hoop-stress onset of the same state
/// (Δ = 2.481), below which no wrinkle can form.
///
/// Tolerances. m_c: the neutral curve of the theory is flat about its minimum (continuous
/// minimizer m = 9.62, between 9 and 10), so the 3D shell may pick either neighbour:
/// |m_c − 10| ≤ 1. Δ_c: the 3D crossing depends on the size of the clamped cap, because
/// the membrane far field of the indented shell decays only algebraically (∓ a/ρ²): measured
/// with h = 3.5 mm, Δ_c = 3.507 (bracket 3.499..3.530) on a 0.2 rad cap and 3.663
/// (3.654..3.686) on a 0.3 rad cap, against 3.808 for the unbounded shallow shell; the mesh
/// matters less (0.2 rad cap, h = 5 mm: bracket 3.465..3.581). This 0.15 rad cap gave
/// Δ_c = 3.303 (13 % below the theory, 2144 nodes, measured when the test was written):
/// the test asks for the theory's side of the hoop onset, and for a relative difference
/// within 20 % (1.5 times the measured one, which the cap size explains).
#[test]
fn small_cap_wrinkles_near_the_linear_stability_onset() {
    let mut cfg = SimConfig::default();
    cfg.mesh.cap_angle = 0.15;
    cfg.mesh.h_min = 5e-3;
    cfg.mesh.r_fine = 0.1;
    cfg.mesh.h_max = 1e-2;
    let sc = scales(&cfg);
    cfg.indent.depth = sc.depth_to_si(3.9);
    cfg.indent.steps = 3;
    cfg.stability.onset_resolution = 0.02;
    cfg.stability.eigenpairs = 2;
    let res = run(&cfg, None, &mut |_| {}).unwrap_or_else(|e| panic!("run: {e}"));
    let theory = shellindent_theory::stability::onset(sc.tau).expect("theory onset");
    let onset = res.onset.clone().expect("the path crosses the onset");
    let dc = sc.depth_to_dimensionless(onset.depth);
    let m_c = onset.m.expect("critical mode has an azimuthal number");
    println!(
        "nodes {}: Δ_c = {dc:.4} ({}, bracket Δ {:.4}..{:.4}), m_c = {m_c}; theory Δ_c = {:.4}, m_c = {}, hoop onset {:.4}",
        res.model.n_nodes(),
        onset.method,
        sc.depth_to_dimensionless(onset.stable_depth),
        sc.depth_to_dimensionless(onset.beyond_depth),
        theory.delta_c,
        theory.m_c,
        theory.hoop_onset
    );
    assert_ne!(onset.method, "midpoint", "{onset:?}");
    assert!(
        (m_c as i64 - theory.m_c as i64).abs() <= 1,
        "m_c = {m_c}, theory {}",
        theory.m_c
    );
    assert!(
        dc > theory.hoop_onset,
        "Δ_c = {dc}, hoop onset {}",
        theory.hoop_onset
    );
    assert!(
        (dc / theory.delta_c - 1.0).abs() < 0.2,
        "Δ_c = {dc}, theory {}",
        theory.delta_c
    );
    let last = res.steps.last().expect("steps");
    assert!(last.stats.stable && last.wrinkle_m.is_some(), "{last:?}");
    assert!(
        last.wrinkle_amplitude > 0.1 * cfg.shell.thickness,
        "{last:?}"
    );
}

/// The eigen-solves before the onset bracket only predict where the onset lies; the
/// Cholesky certificate of every accepted state finds the bracket as well. On the same small
/// cap as above, `stability.predict_onset = false` follows the same path (the same accepted
/// depths and forces), brackets and locates the same onset with the same critical mode, and
/// spends fewer eigen-solves (none at stable states before the bracket).
#[test]
fn the_onset_bracket_alone_finds_the_same_onset() {
    let mut cfg = SimConfig::default();
    cfg.mesh.cap_angle = 0.15;
    cfg.mesh.h_min = 5e-3;
    cfg.mesh.r_fine = 0.1;
    cfg.mesh.h_max = 1e-2;
    let sc = scales(&cfg);
    cfg.indent.depth = sc.depth_to_si(3.9);
    cfg.indent.steps = 3;
    cfg.stability.onset_resolution = 0.02;
    cfg.stability.eigenpairs = 2;
    let predicted = run(&cfg, None, &mut |_| {}).unwrap_or_else(|e| panic!("run: {e}"));
    cfg.stability.predict_onset = false;
    let bracket = run(&cfg, None, &mut |_| {}).unwrap_or_else(|e| panic!("run: {e}"));
    let (a, b) = (
        predicted.onset.clone().expect("onset"),
        bracket.onset.clone().expect("onset"),
    );
    // the same bracket and mode; λ₁ at its stable end from the solve's held factor or from a
    // factorization afresh (the same Hessian: measured 3e-12 apart, Lanczos round-off)
    let close = |x: f64, y: f64, tol: f64| (x - y).abs() <= tol * x.abs().max(y.abs());
    let both = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => close(x, y, 1e-9),
        _ => false,
    };
    assert!(
        a.stable_depth == b.stable_depth
            && a.beyond_depth == b.beyond_depth
            && a.m == b.m
            && a.method == b.method
            && a.switched == b.switched
            && close(a.depth, b.depth, 1e-12)
            && both(a.stable_eigenvalue, b.stable_eigenvalue)
            && both(a.beyond_eigenvalue, b.beyond_eigenvalue),
        "the same onset: {a:?} / {b:?}"
    );
    // the same accepted depths; the forces within the solves' tolerance, relative to the
    // path's largest force (measured 4e-11 apart: the Newton solves after an eigen-solve on
    // the held factor start otherwise; the inflated state's force is round-off, ~1e-9 N)
    assert_eq!(predicted.steps.len(), bracket.steps.len());
    let f_max = predicted
        .steps
        .iter()
        .fold(0.0f64, |a, s| a.max(s.force.abs()));
    for (p, q) in predicted.steps.iter().zip(&bracket.steps) {
        assert!(
            p.depth == q.depth && (p.force - q.force).abs() <= 1e-9 * f_max,
            "the same path: {} N at {} m / {} N at {} m",
            p.force,
            p.depth,
            q.force,
            q.depth
        );
    }
    let analysed = |r: &shellindent_sim::run::RunResult| {
        r.steps.iter().filter(|s| s.stability.is_some()).count()
    };
    // the load steps 1 and 2 end below the onset bracket (in load step 3)
    let bracket_from = cfg.indent.depth * 2.0 / 3.0;
    let before = |r: &shellindent_sim::run::RunResult| {
        r.steps
            .iter()
            .filter(|s| s.step > 0 && s.depth < bracket_from && s.stability.is_some())
            .count()
    };
    assert!(before(&predicted) > 0 && before(&bracket) == 0);
    assert!(analysed(&bracket) < analysed(&predicted));
}

/// The branch switch at a narrowed bracket that first fails (issue 10, session-4 bug): τ =
/// 26.2 (p = 0.05 MPa) on a 0.21 rad cap, h = 3.5 mm to r = 0.10 m, 8 load steps to Δ = 5.6,
/// switch amplitude 1 t. The bracket narrows to (10.924, 11.028) mm with an unstable branch
/// state at 11.028 mm (λ₁ = −1.99e6 Pa/m, measured); the perturbation +1 t along the critical
/// mode stagnates beside an unstable equilibrium. Before the fix the run retried that same
/// depth with the same outcome until the halvings ran out; now the switch also tries −1 t
/// and ±3 t, and the −1 t one lands on a stable wrinkled state (measured: 66 s CPU, Δ_c =
/// 4.613, m_c = 7). Independent reference: the theory's linear-stability m_c = 7 at τ = 26.2
/// (`shellindent stability --tau 26.2`: Δ_c = 4.804); the small clamped cap lowers Δ_c (the
/// far field is cut off, see the tests above), so only the side of the hoop onset and 20 %
/// are asked of Δ_c. Ignored: about a minute of CPU.
/// `cargo test -p shellindent-sim --release --test onset -- --ignored switch_retries`
#[test]
#[ignore]
fn switch_retries_the_other_sign_instead_of_the_same_depth() {
    let mut cfg = SimConfig::default();
    cfg.shell.pressure = 5e4;
    cfg.mesh.cap_angle = 0.21;
    cfg.mesh.h_min = 3.5e-3;
    cfg.mesh.h_max = 1.5e-2;
    cfg.mesh.r_fine = 0.10;
    cfg.mesh.growth = 0.2;
    cfg.indent.depth = 1.3317e-2;
    cfg.indent.steps = 8;
    cfg.stability.switch_amplitude = 1.0;
    let sc = scales(&cfg);
    let res = run(&cfg, None, &mut |_| {}).unwrap_or_else(|e| panic!("run: {e}"));
    let theory = shellindent_theory::stability::onset(sc.tau).expect("theory onset");
    let onset = res.onset.clone().expect("the path crosses the onset");
    assert!(onset.switched, "{onset:?}");
    assert_eq!(onset.m, Some(theory.m_c as usize), "{onset:?}");
    let dc = sc.depth_to_dimensionless(onset.depth);
    assert!(
        dc > theory.hoop_onset && (dc / theory.delta_c - 1.0).abs() < 0.2,
        "Δ_c = {dc}"
    );
    for s in &res.steps {
        assert!(s.stats.stable, "{s:?}");
    }
}

/// The onset interpolated across a coarse bracket follows the critical mode (issue 10, s9):
/// on the 2144-node cap of `examples/small_wrinkling.toml`, 9 load steps to δ = 16.065 mm
/// with `onset_resolution` 0.12, the bracket is the last two load steps, 14.28 … 16.065 mm,
/// and λ₁ at its stable end belongs to an m = 1 mode (6.7e7 Pa/m) while the critical mode is
/// m = 10. The truth: the same path bisected with a resolution 10× finer (resumed after step
/// 8; that run leaves the branch at 15.84 mm, its onset extrapolated from its last two
/// stable states, both of the critical mode). Interpolating the critical mode's own
/// eigenvalue at the stable end (the Rayleigh quotient of the unstable end's mode) must land
/// closer to it than interpolating λ₁, and inside the bracket. Measured (22 s at load 9):
/// λ₁ 6.65e7, the critical mode's 2.26e8 Pa/m at 14.28 mm; Δ_c old 15.542, new 15.871, fine
/// 15.800 mm.
#[test]
fn a_coarse_bracket_interpolates_the_critical_mode() {
    let mut cfg = SimConfig::default();
    cfg.mesh.cap_angle = 0.15;
    cfg.mesh.h_min = 5e-3;
    cfg.mesh.h_max = 1e-2;
    cfg.mesh.r_fine = 0.1;
    cfg.indent.depth = 1.6065e-2;
    cfg.indent.steps = 9;
    cfg.stability.eigenpairs = 2;
    cfg.stability.onset_resolution = 0.12;
    let mut after_8 = None;
    let coarse = run(&cfg, None, &mut |p| {
        if let shellindent_sim::run::Progress::Step { checkpoint, .. } = p {
            if checkpoint.steps.last().is_some_and(|s| s.step == 8) {
                after_8 = Some(checkpoint.clone());
            }
        }
    })
    .unwrap_or_else(|e| panic!("coarse run: {e}"));
    let mut fine_cfg = cfg.clone();
    fine_cfg.stability.onset_resolution = 0.012;
    // nothing before step 9 depends on the resolution: the fine run resumes after step 8
    let mut ck = after_8.expect("checkpoint after step 8");
    ck.config = fine_cfg.clone();
    let fine = run(&fine_cfg, Some(ck), &mut |_| {}).unwrap_or_else(|e| panic!("fine run: {e}"));
    let (c, f) = (
        coarse.onset.expect("coarse onset"),
        fine.onset.expect("fine onset"),
    );
    println!("coarse {c:?}\nfine {f:?}");
    assert_eq!(c.method, "interpolated");
    let lowest_mode = coarse
        .steps
        .iter()
        .find(|s| s.depth == c.stable_depth)
        .and_then(|s| s.stability.as_ref())
        .and_then(|s| s.mode_m);
    assert!(
        lowest_mode.is_some() && lowest_mode != c.m,
        "{lowest_mode:?} vs m_c {:?}",
        c.m
    );
    let (la, lb) = (
        c.stable_eigenvalue.expect("λ₁ at the stable end"),
        c.beyond_eigenvalue.expect("λ₁ at the unstable end"),
    );
    let old = shellindent_sim::stability::crossing((c.stable_depth, la), (c.beyond_depth, lb));
    let critical = c
        .stable_critical_eigenvalue
        .expect("the critical mode's eigenvalue");
    println!(
        "old {old:.6e} m, new {:.6e} m, fine {:.6e} m; λ₁ {la:.3e}, critical {critical:.3e} Pa/m",
        c.depth, f.depth
    );
    assert!(critical > 0.0);
    assert!((c.depth - f.depth).abs() < (old - f.depth).abs());
    assert!(c.stable_depth <= c.depth && c.depth <= c.beyond_depth);
    assert!(f.beyond_depth - f.stable_depth < c.beyond_depth - c.stable_depth);
}
