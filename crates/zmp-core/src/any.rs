//! Chains whose link count is known only at run time (read from a URDF, given from Python).
//!
//! zmp-core fixes the number of links `N` at compile time so that a model lives in a `static`
//! and the tick never allocates. A host program that loads its model at run time needs one
//! type for every `N` in `1..=MAX_LINKS`: [`AnyN`] is that type, for any family of
//! `N`-generic types ([`Family`]): [`AnyChain`], [`AnyController`], [`AnyRig`]. Code that
//! works on one `N` is written once, generically, and applied with [`any_n!`](crate::any_n)
//! (one variant at a time) or [`map_any_n!`](crate::map_any_n) (a family to another).
//!
//! Still `no_std` and allocation-free: an `AnyN` is an enum, as large as its `N = 6` variant.
//! Slices of the wrong length never panic: missing entries read as NaN, which the controller
//! flags as [`Status::INVALID_JOINT`](crate::Status::INVALID_JOINT).

use crate::Real;
use crate::controller::{
    ConfigError, ControllerConfig, FilterState, JointEstimate, MomentumController, TickInput,
    TickOutput,
};
use crate::dynamics::FixedFootRig;
use crate::model::{Chain, Foot, Link, ModelError};

/// The most links above the foot a run-time chain may have.
pub const MAX_LINKS: usize = 6;

/// A family of types indexed by the link count: `Of<N>` is the member for `N` links.
pub trait Family {
    /// The member for `N` links.
    type Of<const N: usize>: Clone + core::fmt::Debug + PartialEq;
}

/// A member of family `F` for a link count chosen at run time (1 to [`MAX_LINKS`]).
pub enum AnyN<F: Family> {
    /// One link (the pendulum rig).
    N1(F::Of<1>),
    /// Two links (the desktop leg).
    N2(F::Of<2>),
    /// Three links (ankle, knee, hip).
    N3(F::Of<3>),
    /// Four links.
    N4(F::Of<4>),
    /// Five links.
    N5(F::Of<5>),
    /// Six links.
    N6(F::Of<6>),
}

/// Evaluates `$body` with `$c` bound to the inner value of an [`AnyN`] (by value, `&` or
/// `&mut`, as `$value` is). `$body` is compiled once per link count, so it may call
/// `N`-generic functions.
#[macro_export]
macro_rules! any_n {
    ($value:expr, $c:ident => $body:expr) => {
        match $value {
            $crate::any::AnyN::N1($c) => $body,
            $crate::any::AnyN::N2($c) => $body,
            $crate::any::AnyN::N3($c) => $body,
            $crate::any::AnyN::N4($c) => $body,
            $crate::any::AnyN::N5($c) => $body,
            $crate::any::AnyN::N6($c) => $body,
        }
    };
}

/// Maps an [`AnyN`] of one family to an [`AnyN`] of another, variant by variant:
/// `map_any_n!(chain, c => MomentumController::new(c, config)?)`.
#[macro_export]
macro_rules! map_any_n {
    ($value:expr, $c:ident => $body:expr) => {
        match $value {
            $crate::any::AnyN::N1($c) => $crate::any::AnyN::N1($body),
            $crate::any::AnyN::N2($c) => $crate::any::AnyN::N2($body),
            $crate::any::AnyN::N3($c) => $crate::any::AnyN::N3($body),
            $crate::any::AnyN::N4($c) => $crate::any::AnyN::N4($body),
            $crate::any::AnyN::N5($c) => $crate::any::AnyN::N5($body),
            $crate::any::AnyN::N6($c) => $crate::any::AnyN::N6($body),
        }
    };
}

impl<F: Family> Clone for AnyN<F> {
    fn clone(&self) -> Self {
        map_any_n!(self, c => c.clone())
    }
}

impl<F: Family> core::fmt::Debug for AnyN<F> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        any_n!(self, c => c.fmt(f))
    }
}

impl<F: Family> PartialEq for AnyN<F> {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Self::N1(a), Self::N1(b)) => a == b,
            (Self::N2(a), Self::N2(b)) => a == b,
            (Self::N3(a), Self::N3(b)) => a == b,
            (Self::N4(a), Self::N4(b)) => a == b,
            (Self::N5(a), Self::N5(b)) => a == b,
            (Self::N6(a), Self::N6(b)) => a == b,
            _ => false,
        }
    }
}

impl<F: Family> AnyN<F> {
    /// The number of links above the foot (= joints; joint 0 is the ankle).
    pub fn n(&self) -> usize {
        match self {
            Self::N1(_) => 1,
            Self::N2(_) => 2,
            Self::N3(_) => 3,
            Self::N4(_) => 4,
            Self::N5(_) => 5,
            Self::N6(_) => 6,
        }
    }
}

/// `[T; N]` from a slice: missing entries are NaN (flagged downstream), extra ones ignored.
pub fn array_from<T: Real, const N: usize>(values: &[T]) -> [T; N] {
    core::array::from_fn(|i| values.get(i).copied().unwrap_or_else(|| T::lit(f64::NAN)))
}

/// The family of [`Chain`]s.
#[derive(Clone, Copy, Debug)]
pub struct Chains<T>(core::marker::PhantomData<T>);
impl<T: Real> Family for Chains<T> {
    type Of<const N: usize> = Chain<T, N>;
}

/// The family of [`MomentumController`]s.
#[derive(Clone, Copy, Debug)]
pub struct Controllers<T>(core::marker::PhantomData<T>);
impl<T: Real> Family for Controllers<T> {
    type Of<const N: usize> = MomentumController<T, N>;
}

/// The family of [`FixedFootRig`]s.
#[derive(Clone, Copy, Debug)]
pub struct Rigs<T>(core::marker::PhantomData<T>);
impl<T: Real> Family for Rigs<T> {
    type Of<const N: usize> = FixedFootRig<T, N>;
}

/// A chain of 1 to [`MAX_LINKS`] links.
pub type AnyChain<T> = AnyN<Chains<T>>;
/// A momentum controller for a chain of 1 to [`MAX_LINKS`] links.
pub type AnyController<T> = AnyN<Controllers<T>>;
/// A fixed-foot rig of 1 to [`MAX_LINKS`] links.
pub type AnyRig<T> = AnyN<Rigs<T>>;

impl<T: Real> Copy for AnyChain<T> {}

impl<T: Real> AnyChain<T> {
    /// A chain from its parts, validated ([`Chain::validate`]). `links.len()` must be
    /// 1 to [`MAX_LINKS`] ([`ModelError::LinkCount`] otherwise).
    pub fn new(gravity: T, foot: Foot<T>, links: &[Link<T>]) -> Result<Self, ModelError> {
        fn build<T: Real, const N: usize>(
            gravity: T,
            foot: Foot<T>,
            links: &[Link<T>],
        ) -> Chain<T, N> {
            Chain {
                gravity,
                foot,
                links: core::array::from_fn(|i| {
                    links.get(i).copied().unwrap_or(Link {
                        mass: T::lit(f64::NAN),
                        inertia: T::lit(f64::NAN),
                        com: crate::Sagittal::zeros(),
                        joint: crate::Sagittal::zeros(),
                    })
                }),
            }
        }
        let chain = match links.len() {
            1 => Self::N1(build(gravity, foot, links)),
            2 => Self::N2(build(gravity, foot, links)),
            3 => Self::N3(build(gravity, foot, links)),
            4 => Self::N4(build(gravity, foot, links)),
            5 => Self::N5(build(gravity, foot, links)),
            6 => Self::N6(build(gravity, foot, links)),
            n => return Err(ModelError::LinkCount { links: n }),
        };
        chain.validate()?;
        Ok(chain)
    }

    /// [`Chain::validate`].
    pub fn validate(&self) -> Result<(), ModelError> {
        any_n!(self, c => c.validate())
    }

    /// The foot.
    pub fn foot(&self) -> &Foot<T> {
        any_n!(self, c => &c.foot)
    }

    /// Gravity, m/s².
    pub fn gravity(&self) -> T {
        any_n!(self, c => c.gravity)
    }

    /// The links above the foot (index 0 on the ankle).
    pub fn links(&self) -> &[Link<T>] {
        any_n!(self, c => &c.links[..])
    }

    /// Total mass of foot and links, kg.
    pub fn total_mass(&self) -> T {
        any_n!(self, c => c.total_mass())
    }

    /// The chain in another precision.
    pub fn cast<U: Real>(&self) -> AnyChain<U> {
        map_any_n!(self, c => c.cast::<U>())
    }
}

impl<T: Real> Copy for AnyController<T> {}

impl<T: Real> AnyController<T> {
    /// [`MomentumController::new`] for any link count.
    pub fn new(chain: AnyChain<T>, config: ControllerConfig<T>) -> Result<Self, ConfigError> {
        Ok(map_any_n!(chain, c => MomentumController::new(c, config)?))
    }

    /// One tick ([`MomentumController::tick`]) with the joint readings and the last hold's
    /// joint torques as slices of the chain's length; a missing angle or rate reads as NaN
    /// and sets `INVALID_JOINT` (a missing torque: `INVALID_TORQUE` with the estimator on).
    pub fn tick(
        &mut self,
        q: &[T],
        qd: &[T],
        torques: &[T],
        corner_forces: [T; 4],
        k_ref: T,
    ) -> TickOutput<T> {
        any_n!(self, c => c.tick(&TickInput {
            q: array_from(q),
            qd: array_from(qd),
            corner_forces,
            k_ref,
            torques: array_from(torques),
        }))
    }

    /// [`MomentumController::joint_state`], padded with zeros to [`MAX_LINKS`] joints.
    pub fn joint_state(&self) -> ([T; MAX_LINKS], [T; MAX_LINKS]) {
        any_n!(self, c => {
            let (q, qd) = c.joint_state();
            (padded(&q), padded(&qd))
        })
    }

    /// The model the controller uses.
    pub fn chain(&self) -> AnyChain<T> {
        map_any_n!(self, c => *c.chain())
    }

    /// The configuration in force.
    pub fn config(&self) -> &ControllerConfig<T> {
        any_n!(self, c => c.config())
    }

    /// [`MomentumController::set_config`].
    pub fn set_config(&mut self, config: ControllerConfig<T>) -> Result<(), ConfigError> {
        any_n!(self, c => c.set_config(config))
    }

    /// [`MomentumController::filter_state`], the joint estimate padded with zeros to
    /// [`MAX_LINKS`] joints.
    pub fn filter_state(&self) -> FilterState<T, MAX_LINKS> {
        any_n!(self, c => {
            let s = c.filter_state();
            FilterState {
                previous_momentum: s.previous_momentum,
                tangential_force: s.tangential_force,
                joint_estimate: s.joint_estimate.map(|e| JointEstimate {
                    q: padded(&e.q),
                    qd: padded(&e.qd),
                }),
                observer_previous: s.observer_previous,
                disturbance: s.disturbance,
            }
        })
    }

    /// [`MomentumController::set_filter_state`] from a state of
    /// [`AnyController::filter_state`] (entries past the chain's joints are ignored).
    pub fn set_filter_state(&mut self, state: FilterState<T, MAX_LINKS>) {
        any_n!(self, c => c.set_filter_state(FilterState {
            previous_momentum: state.previous_momentum,
            tangential_force: state.tangential_force,
            joint_estimate: state.joint_estimate.map(|e| JointEstimate {
                q: array_from(&e.q),
                qd: array_from(&e.qd),
            }),
            observer_previous: state.observer_previous,
            disturbance: state.disturbance,
        }));
    }

    /// [`MomentumController::reset`].
    pub fn reset(&mut self) {
        any_n!(self, c => c.reset());
    }
}

impl<T: Real> Copy for AnyRig<T> {}

impl<T: Real> AnyRig<T> {
    /// The rig of `chain` at rest at angles `q` (missing entries NaN).
    pub fn at_rest(chain: AnyChain<T>, q: &[T]) -> Self {
        map_any_n!(chain, c => FixedFootRig::at_rest(c, array_from(q)))
    }

    /// The model.
    pub fn chain(&self) -> AnyChain<T> {
        map_any_n!(self, r => r.chain)
    }

    /// Joint angles, rad.
    pub fn q(&self) -> &[T] {
        any_n!(self, r => &r.q[..])
    }

    /// Joint rates, rad/s.
    pub fn qd(&self) -> &[T] {
        any_n!(self, r => &r.qd[..])
    }

    /// Joint torques held until the next advance, N m.
    pub fn tau(&self) -> &[T] {
        any_n!(self, r => &r.tau[..])
    }

    /// Joint angles, rad, to overwrite (the chain's length).
    pub fn q_mut(&mut self) -> &mut [T] {
        any_n!(self, r => &mut r.q[..])
    }

    /// Joint rates, rad/s, to overwrite.
    pub fn qd_mut(&mut self) -> &mut [T] {
        any_n!(self, r => &mut r.qd[..])
    }

    /// Joint torques, N m, to overwrite.
    pub fn tau_mut(&mut self) -> &mut [T] {
        any_n!(self, r => &mut r.tau[..])
    }
}

/// `values` in an array of [`MAX_LINKS`], padded with zeros.
fn padded<T: Real>(values: &[T]) -> [T; MAX_LINKS] {
    let mut out = [T::zero(); MAX_LINKS];
    for (o, v) in out.iter_mut().zip(values) {
        *o = *v;
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::reference::DESKTOP_LEG;

    #[test]
    fn link_count_is_checked_and_kept() {
        let leg = DESKTOP_LEG;
        let any = AnyChain::new(leg.gravity, leg.foot, &leg.links);
        assert_eq!(any, Ok(AnyChain::N2(leg)));
        assert_eq!(any.map(|c| c.n()), Ok(2));
        let too_many = [leg.links[0]; 7];
        assert_eq!(
            AnyChain::new(leg.gravity, leg.foot, &too_many),
            Err(ModelError::LinkCount { links: 7 })
        );
        assert_eq!(
            AnyChain::new(leg.gravity, leg.foot, &[]),
            Err(ModelError::LinkCount { links: 0 })
        );
    }

    #[test]
    fn dispatched_tick_equals_the_direct_tick() {
        let leg = DESKTOP_LEG;
        // Fault detection's memory is not part of the filter state (a moved controller judges
        // its sensors afresh), and it would answer the repeated input as a dropped tick.
        let config = ControllerConfig {
            fault_detection: None,
            ..ControllerConfig::for_chain(&leg).with_additions()
        };
        let mut direct = MomentumController::new(leg, config).unwrap();
        let mut any = AnyController::new(AnyChain::N2(leg), config).unwrap();
        let input = TickInput {
            q: [0.05, -0.1],
            qd: [0.2, 0.3],
            corner_forces: [2.0, 2.1, 2.5, 2.4],
            k_ref: 0.001,
            torques: [0.01, -0.02],
        };
        for _ in 0..3 {
            let a = direct.tick(&input);
            let b = any.tick(
                &input.q,
                &input.qd,
                &input.torques,
                input.corner_forces,
                input.k_ref,
            );
            assert_eq!(a, b);
        }
        // The state moves through the padded form unchanged.
        let mut moved = AnyController::new(AnyChain::N2(leg), config).unwrap();
        moved.set_filter_state(any.filter_state());
        let (a, b) = (
            direct.tick(&input),
            moved.tick(
                &input.q,
                &input.qd,
                &input.torques,
                input.corner_forces,
                input.k_ref,
            ),
        );
        assert_eq!(a, b);
    }

    #[test]
    fn a_short_joint_slice_is_flagged_not_a_panic() {
        let leg = DESKTOP_LEG;
        let mut any =
            AnyController::new(AnyChain::N2(leg), ControllerConfig::for_chain(&leg)).unwrap();
        let out = any.tick(&[0.0], &[0.0, 0.0], &[0.0, 0.0], [2.5; 4], 0.0);
        assert!(out.status.contains(crate::Status::INVALID_JOINT));
        assert_eq!(out.ankle_torque, 0.0);
    }
}
