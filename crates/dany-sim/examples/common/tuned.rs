//! The recovery step's settings from the environment, shared by the push examples.

use dany_sim::recovery::RecoveryStepParams;

/// `p` with the environment's overrides (`T`, `H`, `SINK`, `CROUCH`, `TRIG`, `T2`, `HZ`,
/// `MAXSTEP`, `OVER`, `TDA`, `WALKX`: see the examples' documentation).
pub fn tuned_from(p: RecoveryStepParams) -> RecoveryStepParams {
    let e = |n: &str, d: f64| {
        std::env::var(n)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    RecoveryStepParams {
        swing_time: e("T", p.swing_time),
        clearance: e("H", p.clearance),
        sink: e("SINK", p.sink),
        stance_crouch: e("CROUCH", p.stance_crouch),
        trigger_margin: e("TRIG", p.trigger_margin),
        settle_time: e("T2", p.settle_time),
        settle_height: e("HZ", p.settle_height),
        max_step: e("MAXSTEP", p.max_step),
        overshoot: e("OVER", p.overshoot),
        touchdown_after: e("TDA", p.touchdown_after),
        walk_sagittal_margin: e("WALKX", p.walk_sagittal_margin),
        ..p
    }
}
