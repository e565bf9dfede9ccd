//! The rapier3d-f64 world of a planar biped ([`BipedModel`]): the pelvis held to the sagittal
//! plane, the two legs hanging from it, each foot on its four corner balls.
//!
//! **The planar constraint.** The whole robot is one multibody (reduced coordinates, like
//! the leg's, `world`). Its root is a fixed *anchor* body with no collider; the
//! pelvis hangs from it on a generic multibody joint whose locked axes are the linear y and
//! the angular x and z (`JointAxesMask::LIN_Y | ANG_X | ANG_Z`). Its three free coordinates
//! are the pelvis's x and z (along the world's axes: the joint frame on the anchor is a pure
//! translation, the pelvis's initial position) and its pitch about y. A locked axis of a
//! multibody joint is no constraint to be solved but a coordinate that does not exist, so the
//! pelvis leaves the plane by nothing, not by a solver's tolerance, and the joint carries no
//! force along x, z or about y: the ground holds the whole weight. The legs hang on revolute
//! multibody joints about +y (hip, knee, ankle); the feet are the leg chains' last links, free
//! to lift, land, rock and slip on their corner balls.
//!
//! **Holding the joints.** Here every joint is held at its initial angle by rapier's
//! position motor, force based (`τ = k (q₀ − q) − d q̇`, N m), in place of the servos and the
//! controller the leg's simulation has: the biped stands, it does not balance yet.

use rapier3d_f64::prelude::*;

use crate::SimError;
use crate::config::SimConfig;
use crate::model::{BipedLegSpec, BipedModel};
use crate::world::{corner_balls, corner_force, ground_world, mass_properties, pitch_of};
use zmp_core::biped::Side;

/// The PD hold of every joint: `τ = stiffness (q₀ − q) − damping q̇`. Both 0: no motor at
/// all, the joints free but for their URDF friction (rapier's position motor of zero gains
/// is no free joint: it held a crouched biped up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointHold {
    /// N m/rad.
    pub stiffness: f64,
    /// N m s/rad.
    pub damping: f64,
}

/// The simulated biped.
pub struct BipedWorld {
    pw: PhysicsWorld,
    dt: f64,
    pelvis: RigidBodyHandle,
    /// `[side][0 thigh, 1 shank, 2 foot]`.
    segments: [[RigidBodyHandle; 3]; 2],
    ground: ColliderHandle,
    /// `[side][corner]`, in the order of the cells.
    corners: [[ColliderHandle; 4]; 2],
}

/// The pose of each segment of `leg` (thigh, shank, foot: its frame at the joint carrying
/// it), from the pelvis's pose and pitch and the leg's three angles `q` (hip, knee, ankle).
fn leg_poses(leg: &BipedLegSpec, pelvis: Pose, pelvis_pitch: f64, q: &[f64]) -> [Pose; 3] {
    let mut origin = pelvis.translation;
    let mut pitch = pelvis_pitch;
    core::array::from_fn(|i| {
        origin += Rotation::from_rotation_y(pitch) * Vector::from_array(leg.joints[i].origin);
        pitch += q[i];
        Pose::from_parts(origin, Rotation::from_rotation_y(pitch))
    })
}

impl BipedWorld {
    /// Builds the world with the joints at `initial` (the encoder order of
    /// `zmp_core::biped`) and held there by `hold`. The pelvis is pitched so that the left
    /// foot is flat and placed so that the left foot's sole lies on the ground (`z = 0`) below
    /// the pelvis's origin (`x = 0`); the right foot stands wherever its angles put it.
    pub fn build(
        model: &BipedModel,
        config: &SimConfig,
        initial: &[f64; 6],
        hold: JointHold,
    ) -> Result<Self, SimError> {
        let (mut pw, ground) = ground_world(config);
        let left = model.leg(Side::Left);
        let pelvis_pitch = -(initial[0] + initial[1] + initial[2]);
        let probe = leg_poses(left, Pose::IDENTITY, pelvis_pitch, &initial[0..3]);
        let lift = left.ankle_height - probe[2].translation.z;
        // The pelvis's height with every coordinate 0 (the legs straight, the left foot flat
        // on the ground): rapier's first step puts the robot there, before the initial angles
        // are applied as displacements ([`Self::configure`]). Where the pose of zero
        // coordinates had the feet in the ground (a crouch built about its own pelvis height),
        // the contacts found then kept the feet unsupported for tens of steps, a free fall of
        // 6 mm, until the feet came back down to them.
        let straight = left.ankle_height
            - leg_poses(left, Pose::IDENTITY, 0.0, &[0.0; 3])[2]
                .translation
                .z;
        let pelvis_pose = Pose::from_parts(
            Vector::new(0.0, 0.0, lift),
            Rotation::from_rotation_y(pelvis_pitch),
        );

        let dynamic = |pose: Pose, spec| {
            RigidBodyBuilder::dynamic()
                .pose(pose)
                .additional_mass_properties(mass_properties(spec))
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0)
        };
        let anchor = pw.insert_body(RigidBodyBuilder::fixed());
        let pelvis = pw.insert_body(dynamic(pelvis_pose, &model.pelvis));
        let planar = GenericJointBuilder::new(
            JointAxesMask::LIN_Y | JointAxesMask::ANG_X | JointAxesMask::ANG_Z,
        )
        .local_frame1(Pose::from_translation(Vector::new(0.0, 0.0, straight)))
        .contacts_enabled(false);
        let root = pw
            .insert_multibody_joint(anchor, pelvis, planar)
            .ok_or_else(|| SimError::Physics("the pelvis's planar joint".into()))?;

        let mut segments = [[pelvis; 3]; 2];
        let mut corners = [[ground; 4]; 2];
        for side in Side::BOTH {
            let leg = model.leg(side);
            let q = &initial[side.index(0)..side.index(0) + 3];
            let poses = leg_poses(leg, pelvis_pose, pelvis_pitch, q);
            let mut parent = pelvis;
            for (i, pose) in poses.iter().enumerate() {
                let body = pw.insert_body(dynamic(*pose, &leg.bodies[i]));
                let joint = &leg.joints[i];
                let mut builder = RevoluteJointBuilder::new(Vector::Y)
                    .local_anchor1(Vector::from_array(joint.origin))
                    .local_anchor2(Vector::ZERO)
                    .contacts_enabled(false);
                if hold.stiffness != 0.0 || hold.damping != 0.0 {
                    builder = builder.motor_model(MotorModel::ForceBased).motor_position(
                        q[i],
                        hold.stiffness,
                        hold.damping,
                    );
                }
                if let Some(limits) = joint.limits {
                    builder = builder.limits(limits);
                }
                pw.insert_multibody_joint(parent, body, builder)
                    .ok_or_else(|| SimError::Physics(joint.name.clone()))?;
                segments[side.number()][i] = body;
                parent = body;
            }
            corners[side.number()] = corner_balls(
                &mut pw,
                segments[side.number()][2],
                &leg.corners,
                leg.ankle_height,
                config,
            );
        }

        // A step of zero length applies the user changes (it builds the multibody).
        pw.integration_parameters.dt = 0.0;
        pw.step();
        pw.integration_parameters.dt = config.dt;
        let mut world = Self {
            pw,
            dt: config.dt,
            pelvis,
            segments,
            ground,
            corners,
        };
        world.configure(model, root, initial, [lift - straight, pelvis_pitch])?;
        Ok(world)
    }

    /// Zeroes rapier's default damping of every DoF, sets each joint's viscous and dry
    /// friction from the URDF, and puts the pelvis's height and pitch (displacements from the
    /// straight stance) and the joints at their initial values.
    fn configure(
        &mut self,
        model: &BipedModel,
        root: MultibodyJointHandle,
        initial: &[f64; 6],
        [pelvis_z, pelvis_pitch]: [f64; 2],
    ) -> Result<(), SimError> {
        let mut dofs = Vec::with_capacity(7);
        for body in std::iter::once(self.pelvis).chain(self.segments.iter().flatten().copied()) {
            dofs.push(self.dof_index(body)?);
        }
        let (mb, _) = self
            .pw
            .multibody_joints
            .get_mut(root)
            .ok_or_else(|| SimError::Physics("multibody".into()))?;
        if mb.ndofs() != 3 + 6 {
            return Err(SimError::Physics(format!(
                "the biped's multibody has {} DoFs, expected 3 (x, z, pitch) and 6 joints",
                mb.ndofs()
            )));
        }
        mb.damping_mut().fill(0.0);
        mb.frictions_mut().fill(0.0);
        let mut disp = vec![0.0; mb.ndofs()];
        // The planar joint's free axes in order: x, z, pitch.
        disp[dofs[0] + 1] = pelvis_z;
        disp[dofs[0] + 2] = pelvis_pitch;
        for side in Side::BOTH {
            for (i, joint) in model.leg(side).joints.iter().enumerate() {
                let dof = dofs[1 + side.index(i)];
                mb.damping_mut()[dof] = joint.damping;
                mb.frictions_mut()[dof] = joint.friction;
                disp[dof] = initial[side.index(i)];
            }
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&self.pw.bodies, true);
        // With their world mass properties: the bodies have moved from where the first step's
        // zero coordinates put them.
        mb.update_rigid_bodies(&mut self.pw.bodies, true);
        Ok(())
    }

    /// The generalised-coordinate index of the first DoF of the joint carrying `body`.
    fn dof_index(&self, body: RigidBodyHandle) -> Result<usize, SimError> {
        let joints = &self.pw.multibody_joints;
        let link = joints
            .rigid_body_link(body)
            .ok_or_else(|| SimError::Physics("a biped body is not in the multibody".into()))?;
        let mb = joints
            .get_multibody(link.multibody)
            .ok_or_else(|| SimError::Physics("multibody".into()))?;
        let l = mb
            .link(link.id)
            .ok_or_else(|| SimError::Physics("multibody link".into()))?;
        Ok(l.assembly_id())
    }

    /// One physics step of `dt`.
    pub fn step(&mut self) {
        self.pw.step();
    }

    /// Each corner's normal force over the last step, N, `[side][corner]`.
    pub fn corner_forces(&self) -> [[f64; 4]; 2] {
        self.corners
            .map(|foot| foot.map(|c| corner_force(&self.pw, self.ground, c, self.dt)))
    }

    fn bodies(&self) -> impl Iterator<Item = &RigidBody> {
        std::iter::once(self.pelvis)
            .chain(self.segments.iter().flatten().copied())
            .map(|h| &self.pw.bodies[h])
    }

    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.bodies().map(RigidBody::mass).sum()
    }

    /// The whole robot's centre of mass in the world, m.
    pub fn com(&self) -> [f64; 3] {
        let weighted = self
            .bodies()
            .fold(Vector::ZERO, |s, b| s + b.center_of_mass() * b.mass());
        (weighted / self.mass()).to_array()
    }

    /// The pelvis's `(x, z, pitch)`, m and rad (its lateral y and roll and yaw for tests of
    /// the constraint are in [`Self::pelvis_off_plane`]).
    pub fn pelvis(&self) -> [f64; 3] {
        let b = &self.pw.bodies[self.pelvis];
        let t = b.translation();
        [t.x, t.z, pitch_of(*b.rotation())]
    }

    /// How far the pelvis has left the plane: `|y|` (m) and the sine of the tilt of its y
    /// axis away from the world's (the axis's x–z part: exact near 0, where an `acos` of the
    /// dot product is not).
    pub fn pelvis_off_plane(&self) -> [f64; 2] {
        let b = &self.pw.bodies[self.pelvis];
        let y_axis = *b.rotation() * Vector::Y;
        [b.translation().y.abs(), y_axis.x.hypot(y_axis.z)]
    }

    /// The six joint angles in the encoder order of `zmp_core::biped`, rad: each child's
    /// pitch relative to its parent.
    pub fn joint_angles(&self) -> [f64; 6] {
        core::array::from_fn(|k| {
            let (n, i) = (k / 3, k % 3);
            let child = &self.pw.bodies[self.segments[n][i]];
            let parent = if i == 0 {
                &self.pw.bodies[self.pelvis]
            } else {
                &self.pw.bodies[self.segments[n][i - 1]]
            };
            pitch_of(parent.rotation().inverse() * *child.rotation())
        })
    }

    /// The x and z of the ankle on `side` in the world, m.
    pub fn ankle(&self, side: Side) -> [f64; 2] {
        let t = self.pw.bodies[self.segments[side.number()][2]].translation();
        [t.x, t.z]
    }

    /// The pitch of the foot on `side`, rad.
    pub fn foot_pitch(&self, side: Side) -> f64 {
        pitch_of(*self.pw.bodies[self.segments[side.number()][2]].rotation())
    }
}
