//! The vendored rapier's kinetostat patches (`vendor/rapier3d-f64/PATCH.md`), tested through
//! rapier's public API alone: each test could go upstream as it stands, into
//! `src/dynamics/joint/multibody_joint/multibody_regression_tests.rs`.

use rapier3d_f64::math::DVector;
use rapier3d_f64::parry::mass_properties::MassProperties;
use rapier3d_f64::prelude::*;

/// kinetostat patch: a kinematic joint's acceleration reaches the free dofs beyond it.
///
/// A cart on a kinematic prismatic joint along +X carries a pendulum on a free revolute joint
/// about +Y, its bob (mass `m`, own inertia `i` about the hinge's direction) hanging at `l`
/// below the hinge, at rest, without gravity. The cart accelerates at `a` (given through
/// `kinematic_accelerations_mut`) while its velocity is still zero. The pendulum's equation,
/// `(m l² + i) θ̈ = m l a cos θ`, gives `θ̇ = dt · m l a / (m l² + i)` after one step from
/// rest. Unpatched, rapier builds the free dofs' bias acceleration from velocities only, so
/// the pendulum stayed at `θ̇ = 0` whatever the cart did.
#[test]
fn kinematic_joint_acceleration_reaches_free_dofs() {
    let (m, l, i, a, dt) = (2.0, 0.5, 0.01, 3.0, 1.0e-3);
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = dt;
    world.integration_parameters.num_solver_iterations = 1;
    let ground = world.insert_body(RigidBodyBuilder::fixed());
    let cart = world.insert_body(RigidBodyBuilder::dynamic().additional_mass(5.0));
    let bob = world.insert_body(RigidBodyBuilder::dynamic().additional_mass_properties(
        MassProperties::new(Vector::new(0.0, 0.0, -l), m, Vector::new(i, i, i)),
    ));
    let slide = PrismaticJointBuilder::new(Vector::X).build();
    let hinge = RevoluteJointBuilder::new(Vector::Y).build();
    world
        .multibody_joints
        .insert_kinematic(ground, cart, slide, true)
        .unwrap();
    world
        .multibody_joints
        .insert(cart, bob, hinge, true)
        .unwrap();
    let link = *world.multibody_joints.rigid_body_link(bob).unwrap();
    {
        let mb = world
            .multibody_joints
            .get_multibody_mut(link.multibody)
            .unwrap();
        mb.damping_mut().fill(0.0);
    }
    // One step to settle the root and the dof layout, with everything at rest.
    world.step();
    let (cart_dof, hinge_dof) = {
        let mb = world
            .multibody_joints
            .get_multibody(link.multibody)
            .unwrap();
        let cart_link = world.multibody_joints.rigid_body_link(cart).unwrap().id;
        (
            mb.link(cart_link).unwrap().assembly_id(),
            mb.link(link.id).unwrap().assembly_id(),
        )
    };
    {
        let mb = world
            .multibody_joints
            .get_multibody_mut(link.multibody)
            .unwrap();
        assert_eq!(mb.generalized_velocity()[hinge_dof], 0.0);
        mb.kinematic_accelerations_mut()[cart_dof] = a;
    }
    world.step();
    let mb = world
        .multibody_joints
        .get_multibody(link.multibody)
        .unwrap();
    let omega = mb.generalized_velocity()[hinge_dof];
    let expected = dt * m * l * a / (m * l * l + i);
    assert!(
        (omega - expected).abs() <= 1.0e-12 * expected.abs(),
        "hinge velocity after one step: {omega}, expected {expected}"
    );
}

/// The same, for a kinematic revolute joint about a tilted axis, deeper in the chain's
/// geometry: a kinematic arm turning about a = (1, 1, 1)/√3 through the origin carries, at r
/// along u ⟂ a, a free hinge about the same axis, with a bob (mass `m`, own isotropic inertia
/// `i`) at `l` further out along u. From rest, with the arm's angular acceleration α, Lagrange's
/// equation of the hinge angle φ at φ = 0 is (m l² + i) φ̈ = −(m l r + m l² + i) α, so after one
/// step φ̇ = −dt·α·(m l r + m l² + i)/(m l² + i). The test also checks
/// `solve_augmented_mass`: with no damping the hinge's response to a unit generalized impulse
/// is 1/(m l² + i).
#[test]
fn a_kinematic_revolute_joint_on_a_tilted_axis_drives_the_free_hinge_it_carries() {
    let (m, l, r, i, alpha, dt) = (1.5, 0.4, 0.7, 0.02, 2.0, 1.0e-3);
    let a = Vector::new(1.0, 1.0, 1.0).normalize();
    let u = Vector::new(1.0, -1.0, 0.0).normalize();
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = dt;
    world.integration_parameters.num_solver_iterations = 1;
    let ground = world.insert_body(RigidBodyBuilder::fixed());
    let arm = world.insert_body(RigidBodyBuilder::dynamic().additional_mass(3.0));
    let bob = world.insert_body(
        RigidBodyBuilder::dynamic()
            .translation(u * r)
            .additional_mass_properties(MassProperties::new(u * l, m, Vector::new(i, i, i))),
    );
    let turn = RevoluteJointBuilder::new(a).build();
    let hinge = RevoluteJointBuilder::new(a).local_anchor1(u * r).build();
    world
        .multibody_joints
        .insert_kinematic(ground, arm, turn, true)
        .unwrap();
    world
        .multibody_joints
        .insert(arm, bob, hinge, true)
        .unwrap();
    let link = *world.multibody_joints.rigid_body_link(bob).unwrap();
    world
        .multibody_joints
        .get_multibody_mut(link.multibody)
        .unwrap()
        .damping_mut()
        .fill(0.0);
    world.step();
    let (arm_dof, hinge_dof) = {
        let mb = world
            .multibody_joints
            .get_multibody(link.multibody)
            .unwrap();
        let arm_link = world.multibody_joints.rigid_body_link(arm).unwrap().id;
        (
            mb.link(arm_link).unwrap().assembly_id(),
            mb.link(link.id).unwrap().assembly_id(),
        )
    };
    world
        .multibody_joints
        .get_multibody_mut(link.multibody)
        .unwrap()
        .kinematic_accelerations_mut()[arm_dof] = alpha;
    world.step();
    let mb = world
        .multibody_joints
        .get_multibody(link.multibody)
        .unwrap();
    let omega = mb.generalized_velocity()[hinge_dof];
    let j = m * l * l + i;
    let expected = -dt * alpha * (m * l * r + j) / j;
    assert!(
        (omega - expected).abs() <= 1.0e-12 * expected.abs(),
        "hinge velocity after one step: {omega}, expected {expected}"
    );
    let mut e = DVector::zeros(mb.ndofs());
    e[hinge_dof] = 1.0;
    mb.solve_augmented_mass(&mut e);
    assert!(
        (e[hinge_dof] - 1.0 / j).abs() <= 1e-12 / j,
        "response {} to a unit impulse, expected {}",
        e[hinge_dof],
        1.0 / j
    );
    assert_eq!(e[arm_dof], 0.0, "a kinematic dof takes no impulse");
}
