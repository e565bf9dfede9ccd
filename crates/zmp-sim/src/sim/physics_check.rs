//! The check that ends a run at the first tick whose physical state is not finite (a NaN or
//! infinite position, orientation or velocity of a body): nothing computed from such a state
//! means anything, so the run is finished there with a `physics_invalid` event and
//! [`SimError::PhysicsInvalid`] (see [`Simulation::physics_invalid`]).

use super::Simulation;
use crate::SimError;
use crate::sample::{Event, EventKind};

impl Simulation {
    /// Finishes the run at the first tick whose physical state is not finite.
    pub(super) fn check_physics(&mut self) {
        if self.invalid.is_some() {
            return;
        }
        let Some((body, what)) = self.world.non_finite() else {
            return;
        };
        let body = match body.checked_sub(1) {
            None => "the foot".to_owned(),
            Some(j) => format!(
                "the link of joint `{}`",
                self.model.joints.get(j).map_or("?", |s| s.name.as_str())
            ),
        };
        let time = self.time();
        self.events.push(Event {
            time,
            kind: EventKind::PhysicsInvalid {
                body: body.clone(),
                quantity: what.to_owned(),
            },
        });
        self.invalid = Some(SimError::PhysicsInvalid {
            time,
            what: format!("the {what} of {body}"),
        });
        self.finished = true;
    }
}

#[cfg(test)]
mod tests {
    use rapier3d_f64::prelude::Vector;

    use super::super::ActiveDisturbance;
    use crate::{EventKind, SimConfig, SimError, Simulation};

    #[test]
    fn a_non_finite_state_finishes_the_run_with_an_event_and_an_error() {
        let config = SimConfig {
            duration: 1.0,
            ..SimConfig::default()
        };
        let mut sim = Simulation::new(config).unwrap();
        for _ in 0..10 {
            sim.step();
        }
        assert!(sim.physics_invalid().is_none() && !sim.is_finished());
        // The tap of 1e308 N that once turned the physics to NaN and the run still exited 0,
        // pushed past the validation that now refuses it, on the knee's link.
        let now = sim.time();
        sim.disturbances.push(ActiveDisturbance {
            point: "test".into(),
            body: 2,
            offset: Vector::ZERO,
            start: now,
            end: now + 0.02,
            force: Vector::new(1e308, 0.0, 0.0),
            active: false,
        });
        let ticks = sim.ticks();
        while !sim.is_finished() {
            sim.step();
        }
        assert!(
            sim.time() < now + 0.01,
            "stopped within ten ticks of the tap, not at {ticks} ticks"
        );
        assert!(sim.is_finished(), "the run ends at the invalid tick");
        let Some(SimError::PhysicsInvalid { time, what }) = sim.physics_invalid() else {
            panic!("{:?}", sim.physics_invalid());
        };
        assert_eq!(*time, sim.time());
        assert!(*time > now);
        assert!(
            what.starts_with("the ") && what.contains(" of the "),
            "{what}"
        );
        let last = sim.events().last().unwrap();
        assert!(
            matches!(last.kind, EventKind::PhysicsInvalid { .. }),
            "{last:?}"
        );
        assert_eq!(
            sim.events()
                .iter()
                .filter(|e| matches!(e.kind, EventKind::PhysicsInvalid { .. }))
                .count(),
            1
        );
    }
}
