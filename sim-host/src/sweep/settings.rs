//! What `sweep --preset` takes beside a preset, and `--model`: checked once here for the CLI
//! (`mazeswarm sweep`) and the Python package (`mazeswarm.sweep`), each naming the setting
//! its own way (`--methods`, `methods`).

use mazeswarm_core::MethodKind;

use super::{Condition, SweepConfig};
use crate::run::Model;

/// How a caller names a setting in its messages: `"methods"` -> `--methods` or `methods`.
pub type Name<'a> = &'a dyn Fn(&str) -> String;

/// `preset` narrowed as `--preset` takes it: `methods` and `sizes` choose some of the
/// preset's (empty: all of them), `runs` replaces its runs (and its runs per size). A method
/// or size the preset does not run is an error.
///
/// ```
/// use mazeswarm_core::MethodKind;
/// use mazeswarm_sim::sweep::{SweepConfig, settings};
/// let flag = |k: &str| format!("--{k}");
/// let p = settings::narrow_preset(SweepConfig::paper2(), &[MethodKind::Nf], &[15], Some(3), &flag)
///     .unwrap();
/// assert_eq!((p.variants.len(), p.sizes.as_slice(), p.runs), (1, &[15][..], 3));
/// let e = settings::narrow_preset(SweepConfig::paper2(), &[], &[63], None, &flag).unwrap_err();
/// assert_eq!(e, "--sizes 63: the preset's sizes are 15, 31");
/// ```
pub fn narrow_preset(
    mut preset: SweepConfig,
    methods: &[MethodKind],
    sizes: &[usize],
    runs: Option<u32>,
    name: Name<'_>,
) -> Result<SweepConfig, String> {
    for &m in methods {
        if !preset.variants.iter().any(|v| v.method == m) {
            return Err(format!(
                "{} {m}: the preset does not run it",
                name("methods")
            ));
        }
    }
    if !methods.is_empty() {
        preset.variants.retain(|v| methods.contains(&v.method));
    }
    for &s in sizes {
        if !preset.sizes.contains(&s) {
            return Err(format!(
                "{} {s}: the preset's sizes are {}",
                name("sizes"),
                preset
                    .sizes
                    .iter()
                    .map(usize::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
    }
    if !sizes.is_empty() {
        preset.sizes.retain(|s| sizes.contains(s));
    }
    if let Some(r) = runs {
        preset.runs = r;
        preset.runs_by_size.clear();
    }
    Ok(preset)
}

/// `--model`: `Ours` drops the p2 model's condition (a preset's, paper2's), `P2` adds it;
/// `None` keeps what the protocol has. With the p2 condition every method must be one of
/// the paper's seven.
pub fn apply_model(
    protocol: &mut SweepConfig,
    model: Option<Model>,
    name: Name<'_>,
) -> Result<(), String> {
    match model {
        Some(Model::Ours) => protocol.faults.retain(|c| !c.p2),
        Some(Model::P2) if !protocol.faults.contains(&Condition::P2) => {
            protocol.faults.push(Condition::P2);
        }
        _ => {}
    }
    if protocol.faults.contains(&Condition::P2)
        && let Some(v) = protocol
            .variants
            .iter()
            .find(|v| !MethodKind::ALL.contains(&v.method))
    {
        return Err(format!(
            "{} p2 runs the paper's seven methods, and {} is not one of them: leave it out of {}",
            name("model"),
            v.method,
            name("methods")
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Variant;

    fn flag(k: &str) -> String {
        format!("--{k}")
    }

    #[test]
    fn narrow_preset_keeps_the_chosen_methods_and_sizes_and_replaces_the_runs() {
        let mut p2 = SweepConfig::paper2();
        p2.runs_by_size = vec![(31, 7)];
        let p = narrow_preset(
            p2.clone(),
            &[MethodKind::CuNew, MethodKind::Hedac],
            &[31],
            Some(4),
            &flag,
        )
        .unwrap();
        let methods: Vec<MethodKind> = p.variants.iter().map(|v| v.method).collect();
        assert_eq!(methods, [MethodKind::CuNew, MethodKind::Hedac]);
        assert_eq!(p.sizes, [31]);
        // --runs replaces the runs of every size, the preset's per-size runs too.
        assert_eq!((p.runs, p.runs_for(31)), (4, 4));
        // The rest of the protocol is the preset's.
        assert_eq!(p.faults, p2.faults);
        assert_eq!(p.agents_by_size, p2.agents_by_size);
        // Nothing chosen: the preset unchanged.
        let all = narrow_preset(p2.clone(), &[], &[], None, &flag).unwrap();
        assert_eq!(all.variants, p2.variants);
        assert_eq!(
            (&all.sizes, all.runs, all.runs_for(31)),
            (&p2.sizes, 500, 7)
        );
    }

    #[test]
    fn narrow_preset_refuses_a_method_or_size_the_preset_does_not_run() {
        let py = |k: &str| k.to_owned();
        let e = narrow_preset(SweepConfig::paper2(), &[MethodKind::CuZone], &[], None, &py)
            .unwrap_err();
        assert_eq!(e, "methods cu_zone: the preset does not run it");
        let e = narrow_preset(
            SweepConfig::lambda_study(),
            &[MethodKind::Nf],
            &[],
            None,
            &flag,
        )
        .unwrap_err();
        assert_eq!(e, "--methods nf: the preset does not run it");
        let e = narrow_preset(SweepConfig::paper(), &[], &[15, 31], None, &flag).unwrap_err();
        assert_eq!(e, "--sizes 31: the preset's sizes are 15");
    }

    #[test]
    fn apply_model_drops_or_adds_the_p2_condition_once() {
        let mut p = SweepConfig::paper2();
        apply_model(&mut p, Some(Model::Ours), &flag).unwrap();
        assert!(p.faults.iter().all(|c| !c.p2), "{:?}", p.faults);
        // The preset's other condition (the radio's) stays.
        assert_eq!(p.faults.len(), 1);
        let mut p = SweepConfig::paper2();
        apply_model(&mut p, Some(Model::P2), &flag).unwrap();
        assert_eq!(
            p.faults,
            SweepConfig::paper2().faults,
            "P2 is not added twice"
        );
        let mut p = SweepConfig::paper();
        apply_model(&mut p, None, &flag).unwrap();
        assert!(p.faults.is_empty());
        apply_model(&mut p, Some(Model::P2), &flag).unwrap();
        assert_eq!(p.faults, [Condition::P2]);
    }

    #[test]
    fn apply_model_refuses_a_method_the_p2_model_does_not_have() {
        let mut p = SweepConfig::paper();
        p.variants.push(Variant {
            method: MethodKind::CuZone,
            lambda: MethodKind::CuZone.default_lambda(),
        });
        // Without the p2 condition cu_zone is fine.
        apply_model(&mut p, Some(Model::Ours), &flag).unwrap();
        let e = apply_model(&mut p, Some(Model::P2), &flag).unwrap_err();
        assert_eq!(
            e,
            "--model p2 runs the paper's seven methods, and cu_zone is not one of them: leave it out of --methods"
        );
    }
}
