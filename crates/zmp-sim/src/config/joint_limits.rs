//! The configuration checked against the model: every configured joint is one of the
//! model's, and every angle a joint is asked to take (its initial angle, the servo
//! reference's range, the stiff ankle's reference) lies within its URDF
//! `<limit lower upper>`, ends included. A continuous joint has no limits.

use super::{AnkleControl, SimConfig, Waveform};
use crate::SimError;
use crate::model::RobotModel;

impl SimConfig {
    /// Checks the configuration against `model` (after [`SimConfig::validate`]); an error
    /// names the key (`joints.knee.servo.reference.amplitude`).
    pub fn validate_for(&self, model: &RobotModel) -> Result<(), SimError> {
        for name in self.joints.keys() {
            model.joint_index(name)?;
        }
        for (index, spec) in model.joints.iter().enumerate() {
            let Some(limits) = spec.limits else { continue };
            let key = format!("joints.{}", spec.name);
            let Some(joint) = self.joints.get(&spec.name) else {
                // The defaults: initial angle 0, held.
                within(&format!("{key}.initial"), 0.0, limits, &spec.name)?;
                continue;
            };
            within(&format!("{key}.initial"), joint.initial, limits, &spec.name)?;
            // The ankle's servo is not used (`ankle_control` drives it).
            if index > 0
                && let Some(reference) = &joint.servo.reference
            {
                range(
                    &format!("{key}.servo.reference"),
                    reference,
                    limits,
                    &spec.name,
                )?;
            }
        }
        if let (AnkleControl::Stiff(servo), Some(ankle)) =
            (&self.ankle_control, model.joints.first())
            && let (Some(reference), Some(limits)) = (&servo.reference, ankle.limits)
        {
            range("ankle_control.reference", reference, limits, &ankle.name)?;
        }
        Ok(())
    }
}

/// Every extreme of `waveform` within `limits`, or an error naming `key.<the key that sets it>`.
fn range(key: &str, waveform: &Waveform, limits: [f64; 2], joint: &str) -> Result<(), SimError> {
    for (value, part) in waveform.extremes() {
        within(&format!("{key}.{part}"), value, limits, joint)?;
    }
    Ok(())
}

/// `angle` (rad) within `[lower, upper]`, or an error naming `key` and the joint's limits.
fn within(key: &str, angle: f64, [lower, upper]: [f64; 2], joint: &str) -> Result<(), SimError> {
    if (lower..=upper).contains(&angle) {
        Ok(())
    } else {
        Err(SimError::config(
            key,
            format!(
                "takes joint `{joint}` to {angle} rad, outside its limits [{lower}, {upper}] rad \
                 (URDF <limit lower upper>)"
            ),
        ))
    }
}
