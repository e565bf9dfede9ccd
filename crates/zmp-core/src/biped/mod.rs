//! A planar biped seen from either foot, and the momentum law on two feet.
//!
//! The robot (`models/biped.urdf`, [`DESKTOP_BIPED`]) is a pelvis and two legs of hip, knee
//! and ankle. zmp-core's physics is that of a serial chain on a still foot, so the biped is
//! read as such a chain from whichever foot stands (the paper's Fig. 1, "the same as the
//! biped robot during the single support phase"):
//!
//! - [`model`]: [`Biped`] (pelvis, two [`BipedLeg`]s), [`Side`], the joint order.
//! - [`chains`]: the two stance chains `Chain<T, 6>` built at configuration time
//!   ([`Biped::stance_chain`], [`StanceChains`]) and the map of one encoder vector onto
//!   either ([`to_stance`], [`from_stance`], [`stance_joint_state`]).
//! - [`handover`]: `K` about the new foot's `Psi` from `K` about the old one.
//! - [`double`]: double support: the net centre of pressure of the eight cells, the law on
//!   the net ZMP and its split into two ankle torques.
//! - [`swing`]: the swing foot's trajectory (Cartesian, minimum jerk) and the swing leg's
//!   inverse kinematics.
//! - [`sequencer`]: the support sequencer (double support, shift, lift, hold, lower, shift
//!   back), driven by the measured load.
//!
//! The derivations (the chain walked from the other end, the hand-over's sign, the double
//! support point and the torque split, the sequencer's rules) are in `docs/CONVENTIONS.md`,
//! section "The biped".

pub mod chains;
pub mod double;
pub mod handover;
pub mod model;
mod reference;
pub mod sequencer;
pub mod swing;

pub use chains::{StanceChains, from_stance, stance_joint_state, to_stance};
pub use double::{
    DoubleSupportConfig, DoubleSupportInput, DoubleSupportOutput, NetCop, NetCopReading,
    double_support_law, net_center_of_pressure,
};
pub use handover::{Handover, handover_momentum, shift_momentum};
pub use model::{Biped, BipedError, BipedLeg, Body, Side};
pub use reference::DESKTOP_BIPED;
pub use sequencer::{
    Event, Phase, Sequencer, SequencerConfig, SequencerInput, SequencerOutput, Support,
};
pub use swing::{SwingError, SwingTrajectory, minimum_jerk, swing_leg_angles};
