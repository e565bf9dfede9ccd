//! The rapier3d-f64 world built from a [`RobotModel`]: a free foot on four corner balls and
//! the chain as one multibody (reduced coordinates).

use rapier3d_f64::prelude::*;

use crate::SimError;
use crate::config::SimConfig;
use crate::model::{BodySpec, RobotModel};

/// Joint-space stiffness/friction/inertia settings of one actuated joint.
#[derive(Clone, Copy, Debug)]
pub(crate) struct JointPhysics {
    pub coulomb: f64,
    pub viscous: f64,
    pub armature: f64,
}

/// The physics world and the handles of the model's bodies.
pub(crate) struct World {
    pub pw: PhysicsWorld,
    /// `bodies[0]` the foot, `bodies[i]` the link on joint `i - 1`.
    pub bodies: Vec<RigidBodyHandle>,
    pub ground: ColliderHandle,
    pub corners: [ColliderHandle; 4],
    joint_handle: MultibodyJointHandle,
}

pub(crate) fn mass_properties(body: &BodySpec) -> MassProperties {
    let com = Vector::from_array(body.com);
    let i = &body.inertia;
    if i[0][1] == 0.0 && i[0][2] == 0.0 && i[1][2] == 0.0 {
        MassProperties::new(com, body.mass, Vector::new(i[0][0], i[1][1], i[2][2]))
    } else {
        MassProperties::with_inertia_matrix(com, body.mass, Matrix::from_cols_array_2d(i))
    }
}

/// A physics world with gravity along −z, the step and substeps of `config`, and the fixed
/// ground (its top face the plane `z = 0`, its friction and contact softness from
/// `config.ground`). Returns the world and the ground's collider.
pub(crate) fn ground_world(config: &SimConfig) -> (PhysicsWorld, ColliderHandle) {
    let mut pw = PhysicsWorld::new();
    // REP-103: z up. rapier's default gravity is -Y.
    pw.gravity = Vector::new(0.0, 0.0, -config.gravity);
    pw.integration_parameters.dt = config.dt;
    pw.integration_parameters.num_solver_iterations = config.substeps;
    // The corners touch the fixed ground: rapier's softness for contacts with a fixed body.
    let softness = &mut pw.integration_parameters.static_contact_softness;
    softness.natural_frequency = config.ground.contact_frequency;
    softness.damping_ratio = config.ground.contact_damping_ratio;

    let ground_body =
        pw.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(0.0, 0.0, -0.05)));
    let ground = pw.insert_collider(
        ColliderBuilder::cuboid(5.0, 5.0, 0.05)
            .friction(config.ground.friction)
            .restitution(0.0),
        Some(ground_body),
    );
    (pw, ground)
}

/// The four corner balls of a foot `body` (ankle height `h`): massless balls of
/// `config.ground.corner_radius` whose bottoms are the cells on the sole plane.
pub(crate) fn corner_balls(
    pw: &mut PhysicsWorld,
    body: RigidBodyHandle,
    cells: &[zmp_core::SolePoint<f64>; 4],
    h: f64,
    config: &SimConfig,
) -> [ColliderHandle; 4] {
    let r = config.ground.corner_radius;
    cells.map(|c| {
        let collider = ColliderBuilder::ball(r)
            .translation(Vector::new(c.x, c.y, -h + r))
            .density(0.0)
            .friction(config.ground.friction)
            .restitution(0.0);
        pw.insert_collider(collider, Some(body))
    })
}

/// Normal force of one corner ball over the last step, N: the normal impulses of its
/// contact manifolds with the ground divided by the full step `dt` (the impulses accumulate
/// over the substeps).
pub(crate) fn corner_force(
    pw: &PhysicsWorld,
    ground: ColliderHandle,
    corner: ColliderHandle,
    dt: f64,
) -> f64 {
    let Some(pair) = pw.narrow_phase.contact_pair(ground, corner) else {
        return 0.0;
    };
    let PairContacts::Rigid(rigid) = &pair.contacts else {
        return 0.0;
    };
    let impulse: f64 = rigid
        .solver_manifolds()
        .iter()
        .flat_map(|m| m.points.iter())
        .map(|p| p.data.impulse)
        .sum();
    impulse.abs() / dt
}

/// The pitch about +y of a rotation: the angle that takes +z to the rotated z axis, in the
/// x–z plane (a positive pitch tilts the z axis toward +x).
pub(crate) fn pitch_of(rotation: Rotation) -> f64 {
    let z = rotation * Vector::Z;
    z.x.atan2(z.z)
}

/// The roll about +x of a rotation (for fall detection): the tilt of its y axis out of the
/// x–y plane.
pub(crate) fn roll_of(rotation: Rotation) -> f64 {
    let y = rotation * Vector::Y;
    y.z.atan2(y.y)
}

impl World {
    pub fn build(
        model: &RobotModel,
        config: &SimConfig,
        initial: &[f64],
        joints: &[JointPhysics],
    ) -> Result<Self, SimError> {
        let (mut pw, ground) = ground_world(config);

        // Poses of the link frames with the initial angles (planar forward kinematics).
        let h = model.ankle_height;
        let mut origin = Vector::new(0.0, 0.0, h);
        let mut pitch = 0.0;
        let mut poses = vec![Pose::from_translation(origin)];
        for (joint, q) in model.joints.iter().zip(initial) {
            let parent_rot = Rotation::from_rotation_y(pitch);
            origin += parent_rot * Vector::from_array(joint.origin);
            pitch += q;
            poses.push(Pose::from_parts(origin, Rotation::from_rotation_y(pitch)));
        }

        let mut bodies = Vec::with_capacity(model.bodies.len());
        for (spec, pose) in model.bodies.iter().zip(&poses) {
            let rb = RigidBodyBuilder::dynamic()
                .pose(*pose)
                .additional_mass_properties(mass_properties(spec))
                .can_sleep(false)
                .linear_damping(0.0)
                .angular_damping(0.0);
            bodies.push(pw.insert_body(rb));
        }
        let corners = corner_balls(&mut pw, bodies[0], &model.corners, h, config);

        let mut joint_handle = None;
        for (i, joint) in model.joints.iter().enumerate() {
            let mut builder = RevoluteJointBuilder::new(Vector::Y)
                .local_anchor1(Vector::from_array(joint.origin))
                .local_anchor2(Vector::ZERO)
                .contacts_enabled(false);
            if let Some(limits) = joint.limits {
                builder = builder.limits(limits);
            }
            let handle = pw
                .insert_multibody_joint(bodies[i], bodies[i + 1], builder)
                .ok_or_else(|| SimError::Physics(joint.name.clone()))?;
            joint_handle = Some(handle);
        }
        let joint_handle = joint_handle.ok_or_else(|| SimError::Physics("(none)".into()))?;

        // A step of zero length applies the user changes: rapier turns the dynamic root into a
        // free joint (six more DoFs, each with its default damping) only there.
        pw.integration_parameters.dt = 0.0;
        pw.step();
        pw.integration_parameters.dt = config.dt;
        let mut world = Self {
            pw,
            bodies,
            ground,
            corners,
            joint_handle,
        };
        world.configure_multibody(joints, initial)?;
        Ok(world)
    }

    /// Zeroes rapier's default damping (0.1 on every DoF, the free root included), sets the
    /// joints' viscous and dry friction and armature, and puts the joints at their initial
    /// angles.
    fn configure_multibody(
        &mut self,
        joints: &[JointPhysics],
        initial: &[f64],
    ) -> Result<(), SimError> {
        let dofs: Vec<usize> = (1..self.bodies.len())
            .map(|i| self.dof_index(i))
            .collect::<Result<_, _>>()?;
        let (mb, _) = self
            .pw
            .multibody_joints
            .get_mut(self.joint_handle)
            .ok_or_else(|| SimError::Physics("multibody".into()))?;
        mb.damping_mut().fill(0.0);
        mb.frictions_mut().fill(0.0);
        mb.armature_mut().fill(0.0);
        if mb.ndofs() != 6 + joints.len() {
            return Err(SimError::Physics(format!(
                "multibody has {} DoFs, expected a free root and {} joints",
                mb.ndofs(),
                joints.len()
            )));
        }
        let mut disp = vec![0.0; mb.ndofs()];
        for ((dof, physics), q) in dofs.iter().zip(joints).zip(initial) {
            mb.damping_mut()[*dof] = physics.viscous;
            mb.frictions_mut()[*dof] = physics.coulomb;
            mb.armature_mut()[*dof] = physics.armature;
            disp[*dof] = *q;
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&self.pw.bodies, true);
        mb.update_rigid_bodies(&mut self.pw.bodies, false);
        Ok(())
    }

    /// The generalised-coordinate index of the joint carrying `bodies[body]`.
    fn dof_index(&self, body: usize) -> Result<usize, SimError> {
        let link = self
            .pw
            .multibody_joints
            .rigid_body_link(self.bodies[body])
            .ok_or_else(|| SimError::Physics(format!("body {body}")))?;
        let mb = self
            .pw
            .multibody_joints
            .get_multibody(link.multibody)
            .ok_or_else(|| SimError::Physics("multibody".into()))?;
        let l = mb
            .link(link.id)
            .ok_or_else(|| SimError::Physics(format!("link {body}")))?;
        Ok(l.assembly_id())
    }

    /// The number of generalised coordinates of the multibody and its damping vector (for
    /// tests of the set-up).
    pub fn multibody_damping(&self) -> Vec<f64> {
        self.pw
            .multibody_joints
            .get(self.joint_handle)
            .map(|(mb, _)| mb.damping().iter().copied().collect())
            .unwrap_or_default()
    }

    /// The first body whose state is not finite (`bodies[i]`) and which part of it (its
    /// position, orientation, linear or angular velocity); `None` if every body's is.
    pub fn non_finite(&self) -> Option<(usize, &'static str)> {
        (0..self.bodies.len()).find_map(|i| {
            let rb = self.body(i);
            [
                ("position", rb.translation().is_finite()),
                ("orientation", rb.rotation().is_finite()),
                ("linear velocity", rb.linvel().is_finite()),
                ("angular velocity", rb.angvel().is_finite()),
            ]
            .into_iter()
            .find_map(|(what, finite)| (!finite).then_some((i, what)))
        })
    }

    pub fn body(&self, i: usize) -> &RigidBody {
        &self.pw.bodies[self.bodies[i]]
    }

    pub fn body_mut(&mut self, i: usize) -> &mut RigidBody {
        &mut self.pw.bodies[self.bodies[i]]
    }

    /// Normal force of each corner over the last step, N: the normal impulses of its contact
    /// manifolds with the ground divided by the full step `dt`.
    pub fn corner_forces(&self, dt: f64) -> [f64; 4] {
        self.corners
            .map(|corner| corner_force(&self.pw, self.ground, corner, dt))
    }

    /// Joint angle and rate of joint `j` (between bodies `j` and `j + 1`), rad and rad/s.
    pub fn joint_state(&self, j: usize) -> (f64, f64) {
        let parent = self.body(j);
        let child = self.body(j + 1);
        let rel = parent.rotation().inverse() * *child.rotation();
        let axis = *parent.rotation() * Vector::Y;
        let rate = (child.angvel() - parent.angvel()).dot(axis);
        (pitch_of(rel), rate)
    }
}
