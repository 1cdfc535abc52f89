//! The vendored rapier's kinetostat patches (`vendor/rapier3d-f64/PATCH.md`), tested through
//! rapier's public API alone: each test could go upstream as it stands, into
//! `src/dynamics/joint/multibody_joint/multibody_regression_tests.rs`.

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
