//! Re-spacing a resumed run's load steps: a checkpoint recorded with `[indent]` depth δ₀ in
//! N₀ steps (step k ends at δ₀k/N₀) resumed with depth δ in N steps has its recorded states
//! renumbered onto the new spacing δ/N. Recorded depths are kept; only the step numbers
//! change.
//!
//! * Every recorded load step (its sub-steps and its end, which carries the files
//!   `profile_NNNN.csv`, `spectrum_NNNN.csv`, `step_NNNN.vtu`) moves as one: its end at δₑ
//!   goes to the new step n = ⌈δₑN/δ⌉, the first whose target δn/N is not below δₑ, and its
//!   sub-steps go with it.
//! * Several old steps that land in one new step (coarser spacing) become sub-steps of the
//!   last of them, which is the new step end; the others' files are moved aside.
//! * Every new step that holds records, except the last, must end at its target depth: a
//!   recorded step end strictly inside a new step that is followed by more records is not a
//!   state of the new spacing, and the mapping is refused with one line. The last recorded
//!   state may lie inside its new step: the run then continues that step from it
//!   ([`super::continuation::first_load_step`]).
//! * A finer spacing leaves new steps with no record (they were never solved at that depth):
//!   the numbers jump, no state is made up.

use super::{RunError, StepResult};
use std::path::Path;

/// Relative tolerance (of the new step length δ/N) within which a recorded depth counts as
/// a step's target. The run snaps a sub-step to its target within 1e-9 of the step length.
pub const ON_TARGET: f64 = 1e-9;

/// The files a load step end writes, as (prefix, suffix) of `PREFIX{step:04}SUFFIX`.
pub const STEP_FILES: [(&str, &str); 3] = [
    ("profile_", ".csv"),
    ("spectrum_", ".csv"),
    ("step_", ".vtu"),
];

/// Folder (inside the run's output folder) for the files of old step ends that became
/// sub-steps.
pub const SUBSTEP_FOLDER: &str = "before_respace";

/// What re-spacing did to the recorded load steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Respacing {
    /// (old, new) numbers of the recorded step ends that stay step ends
    pub renumbered: Vec<(usize, usize)>,
    /// old numbers of the recorded step ends that became sub-steps
    pub demoted: Vec<usize>,
}

impl Respacing {
    /// Nothing changes: every step end keeps its number.
    pub fn is_identity(&self) -> bool {
        self.demoted.is_empty() && self.renumbered.iter().all(|(a, b)| a == b)
    }

    /// Renames the step files of the output folder `dir` to the new numbers; the files of
    /// step ends that became sub-steps go into `dir/before_respace/` under their old names.
    /// Missing files are skipped. Renames go through temporary names, so an old number that
    /// is another step's new number is never overwritten.
    pub fn move_step_files(&self, dir: &Path) -> std::io::Result<()> {
        let name = |(pre, suf): (&str, &str), k: usize| format!("{pre}{k:04}{suf}");
        if !self.demoted.is_empty() {
            std::fs::create_dir_all(dir.join(SUBSTEP_FOLDER))?;
        }
        for &old in &self.demoted {
            for f in STEP_FILES {
                let from = dir.join(name(f, old));
                if from.is_file() {
                    std::fs::rename(&from, dir.join(SUBSTEP_FOLDER).join(name(f, old)))?;
                }
            }
        }
        let moved: Vec<_> = self.renumbered.iter().filter(|(a, b)| a != b).collect();
        for &&(old, new) in &moved {
            for f in STEP_FILES {
                let from = dir.join(name(f, old));
                if from.is_file() {
                    std::fs::rename(&from, dir.join(format!(".respace_{}", name(f, new))))?;
                }
            }
        }
        for &&(_, new) in &moved {
            for f in STEP_FILES {
                let tmp = dir.join(format!(".respace_{}", name(f, new)));
                if tmp.is_file() {
                    std::fs::rename(&tmp, dir.join(name(f, new)))?;
                }
            }
        }
        Ok(())
    }
}

/// Renumbers the recorded states `steps` (step 0, the inflation, first) onto `n_steps` load
/// steps to `depth` (see the module documentation). Refused with one line where a recorded
/// depth lies beyond `depth`, the depths do not increase, or a recorded step end would lie
/// inside a new step followed by more records.
pub fn respace(
    steps: &mut [StepResult],
    depth: f64,
    n_steps: usize,
) -> Result<Respacing, RunError> {
    let h = depth / n_steps as f64;
    let target = |k: usize| depth * k as f64 / n_steps as f64;
    let first = steps.iter().position(|s| s.step > 0).unwrap_or(steps.len());
    let loaded = &mut steps[first..];
    for w in loaded.windows(2) {
        if w[1].depth <= w[0].depth || w[1].step < w[0].step {
            return Err(RunError::Checkpoint(format!(
                "its recorded states are not in order of depth (δ = {:.6e} m at step {}, then δ = {:.6e} m at step {})",
                w[0].depth, w[0].step, w[1].depth, w[1].step
            )));
        }
    }
    if let Some(last) = loaded.last().filter(|s| s.depth > depth + ON_TARGET * h) {
        return Err(RunError::Checkpoint(format!(
            "its last recorded state lies at δ = {:.6e} m, beyond [indent] depth = {depth:.6e} m: raise depth",
            last.depth
        )));
    }
    // the recorded load steps: (start index, end index, old number, new number)
    let mut groups: Vec<(usize, usize, usize, usize)> = vec![];
    let mut i = 0;
    while i < loaded.len() {
        let mut j = i;
        while j + 1 < loaded.len() && loaded[j + 1].step == loaded[i].step {
            j += 1;
        }
        let new = ((loaded[j].depth / h - ON_TARGET).ceil() as usize).max(1);
        groups.push((i, j, loaded[i].step, new));
        i = j + 1;
    }
    let mut plan = Respacing::default();
    for (g, &(i, j, old, new)) in groups.iter().enumerate() {
        let next_same = groups.get(g + 1).is_some_and(|n| n.3 == new);
        let last = g + 1 == groups.len();
        if next_same {
            plan.demoted.push(old);
        } else {
            if !last && (target(new) - loaded[j].depth).abs() > ON_TARGET * h {
                return Err(RunError::Checkpoint(format!(
                    "its load steps cannot be re-spaced onto {n_steps} steps to δ = {depth:.6e} m: the recorded step {old} ends at δ = {:.6e} m, inside new step {new} ({:.6e} … {:.6e} m), and more steps follow; choose [indent] steps so that every recorded step end lies on a multiple of depth/steps (the checkpoint's ends lie on multiples of {:.6e} m)",
                    loaded[j].depth,
                    target(new - 1),
                    target(new),
                    recorded_spacing(loaded, &groups)
                )));
            }
            plan.renumbered.push((old, new));
        }
        for s in &mut loaded[i..=j] {
            s.step = new;
        }
    }
    Ok(plan)
}

/// The spacing of the recorded step ends: the first end's depth over its number (the
/// checkpoint's own δ₀/N₀ where the run kept its spacing).
fn recorded_spacing(loaded: &[StepResult], groups: &[(usize, usize, usize, usize)]) -> f64 {
    groups
        .first()
        .map(|&(_, j, old, _)| loaded[j].depth / old.max(1) as f64)
        .unwrap_or(f64::NAN)
}

/// Whether the last recorded state lies at its step's target (then the run goes on with the
/// next step) or inside it (the run continues that step).
pub fn ends_its_step(last: &StepResult, depth: f64, n_steps: usize) -> bool {
    let h = depth / n_steps as f64;
    (depth * last.step as f64 / n_steps as f64 - last.depth) <= ON_TARGET * h
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{NewtonStats, NewtonStatus};

    fn state(step: usize, depth: f64) -> StepResult {
        StepResult {
            step,
            depth,
            force: 0.0,
            membrane_energy: 0.0,
            bending_energy: 0.0,
            volume: 0.0,
            stats: NewtonStats {
                status: NewtonStatus::Converged,
                iterations: 1,
                residual: 0.0,
                shifts: 0,
                factorizations: 1,
                stable: true,
                cg_iterations: 0,
                causes: Default::default(),
                pin_force: 0.0,
                stable_only_pinned: false,
                energy_change: 0.0,
                start_residual: 0.0,
            },
            solves: 1,
            stability: None,
            wrinkle_m: None,
            wrinkle_amplitude: 0.0,
            switched: false,
            measures: None,
        }
    }

    /// A run of 4 steps to 1 m (ends at 0.25 k as the run computes them) with sub-steps at
    /// 0.125 (of step 1) and 0.625 (of step 3).
    fn recorded() -> Vec<StepResult> {
        let end = |k: usize| 1.0 * k as f64 / 4.0;
        vec![
            state(0, 0.0),
            state(1, 0.125),
            state(1, end(1)),
            state(2, end(2)),
            state(3, 0.625),
            state(3, end(3)),
            state(4, end(4)),
        ]
    }

    fn numbers(s: &[StepResult]) -> Vec<usize> {
        s.iter().map(|s| s.step).collect()
    }

    #[test]
    fn the_same_spacing_is_the_identity() {
        let mut s = recorded();
        let plan = respace(&mut s, 1.0, 4).expect("same");
        assert!(plan.is_identity());
        assert_eq!(numbers(&s), numbers(&recorded()));
        // deeper at the same spacing: the same numbers
        let plan = respace(&mut s, 2.0, 8).expect("deeper");
        assert!(plan.is_identity() && numbers(&s) == numbers(&recorded()));
        assert!(ends_its_step(&s[6], 2.0, 8));
    }

    #[test]
    fn a_finer_spacing_keeps_every_step_end_and_its_sub_steps() {
        let mut s = recorded();
        let plan = respace(&mut s, 1.0, 12).expect("finer");
        // 0.25 k is step 3k of 12; the sub-steps go with their step's end; depths kept
        assert_eq!(numbers(&s), [0, 3, 3, 6, 9, 9, 12]);
        assert_eq!(plan.renumbered, [(1, 3), (2, 6), (3, 9), (4, 12)]);
        assert!(plan.demoted.is_empty());
        for (a, b) in s.iter().zip(&recorded()) {
            assert_eq!(a.depth, b.depth);
        }
    }

    #[test]
    fn a_coarser_spacing_makes_sub_steps() {
        let mut s = recorded();
        let plan = respace(&mut s, 1.0, 2).expect("coarser");
        assert_eq!(numbers(&s), [0, 1, 1, 1, 2, 2, 2]);
        assert_eq!(plan.renumbered, [(2, 1), (4, 2)]);
        assert_eq!(plan.demoted, [1, 3]);
    }

    #[test]
    fn the_last_state_may_lie_inside_its_new_step() {
        // 4 steps to 1 m resumed as 3 steps to 1 m: 0.25 lies inside step 1 (1/3 m) and
        // 0.5 starts step 2: refused. 3 steps to 1.5 m: 0.25 and 0.5 end step 1, 0.75 and 1
        // step 2. A run stopped at 0.25 goes on inside step 1 of 0.5 m.
        let mut s = recorded();
        assert_eq!(
            respace(&mut s, 1.5, 3).expect("0.5 m steps").demoted,
            [1, 3]
        );
        assert_eq!(numbers(&s), [0, 1, 1, 1, 2, 2, 2]);
        let mut s = recorded();
        let e = respace(&mut s, 1.0, 3).expect_err("ends inside steps");
        let msg = e.to_string();
        assert!(
            msg.contains("recorded step 1 ends at δ = 2.5") && !msg.contains('\n'),
            "{msg}"
        );
        let mut s = recorded()[..3].to_vec();
        let plan = respace(&mut s, 1.5, 3).expect("the last inside");
        assert_eq!(numbers(&s), [0, 1, 1]);
        assert_eq!(plan.renumbered, [(1, 1)]);
        assert!(!ends_its_step(&s[2], 1.5, 3));
    }

    #[test]
    fn a_depth_beyond_the_new_one_is_refused() {
        let mut s = recorded();
        let e = respace(&mut s, 0.5, 2).expect_err("beyond");
        assert!(e.to_string().contains("beyond [indent] depth"), "{e}");
        let mut s = recorded();
        s.swap(3, 4);
        assert!(respace(&mut s, 1.0, 4)
            .expect_err("order")
            .to_string()
            .contains("not in order"));
    }

    #[test]
    fn step_files_follow_their_states() {
        let dir = std::env::temp_dir().join(format!("shellindent-respace-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        for k in 0..=4 {
            for (pre, suf) in STEP_FILES {
                std::fs::write(dir.join(format!("{pre}{k:04}{suf}")), format!("{k}")).expect("w");
            }
        }
        let mut s = recorded();
        let plan = respace(&mut s, 1.0, 8).expect("finer");
        // 1 → 2, 2 → 4, 3 → 6, 4 → 8: old 2 and 4 are new numbers of others
        plan.move_step_files(&dir).expect("move");
        let read = |n: &str| std::fs::read_to_string(dir.join(n)).ok();
        for (old, new) in [(0, 0), (1, 2), (2, 4), (3, 6), (4, 8)] {
            assert_eq!(
                read(&format!("profile_{new:04}.csv")),
                Some(old.to_string())
            );
            assert_eq!(read(&format!("step_{new:04}.vtu")), Some(old.to_string()));
        }
        assert_eq!(read("profile_0001.csv"), None);
        assert_eq!(read("spectrum_0003.csv"), None);
        // and back, coarser than at first: 2, 6 become sub-steps, 4 → 1, 8 → 2
        let plan = respace(&mut s, 1.0, 2).expect("coarser");
        plan.move_step_files(&dir).expect("move");
        assert_eq!(read("profile_0001.csv"), Some("2".into()));
        assert_eq!(read("spectrum_0002.csv"), Some("4".into()));
        assert_eq!(read("before_respace/profile_0002.csv"), Some("1".into()));
        assert_eq!(read("before_respace/step_0006.vtu"), Some("3".into()));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
