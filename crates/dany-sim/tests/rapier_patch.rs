//! The rapier patch of PATCHES.md: a free-floating multibody whose root's centre of mass
//! is off the root's frame origin. With no gravity and no contacts its momentum is constant,
//! so its centre of mass moves in a straight line at P / M while it spins. Unpatched rapier
//! integrated the root's origin with its centre of mass's velocity: the whole multibody moved
//! sideways by Δθ × c (50 mm per radian here), the slide of the robot on a tilting floor.

/// Root: 1 kg, centre of mass 5 cm along +z from its origin (the Dany walker's pelvis);
/// child: 0.2 kg on a revolute joint. Spun about x at 1 rad/s for 1 s.
const COM_OFFSET: f32 = 0.05;

fn centre_of_mass_3d(world: &rapier3d::prelude::PhysicsWorld) -> (f32, [f32; 3]) {
    let (mut m, mut c) = (0.0f32, [0.0f32; 3]);
    for (_, rb) in world.bodies.iter() {
        let p = rb.position() * rb.mass_properties().local_mprops.local_com;
        let mi = rb.mass();
        m += mi;
        for k in 0..3 {
            c[k] += mi * p[k];
        }
    }
    (m, c.map(|x| x / m))
}

#[test]
fn spinning_free_multibody_3d_keeps_its_centre_of_mass_on_a_line() {
    use rapier3d::prelude::*;
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 1e-3;
    let root = world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::new(0.0, 0.0, COM_OFFSET),
                1.0,
                Vector::new(1e-3, 1e-3, 1e-3),
            )),
    );
    let child = world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .translation(Vector::new(0.0, 0.0, -0.1))
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                0.2,
                Vector::new(1e-4, 1e-4, 1e-4),
            )),
    );
    let joint = RevoluteJointBuilder::new(Vector::Y)
        .local_anchor1(Vector::new(0.0, 0.0, -0.1))
        .build();
    let h = world
        .multibody_joints
        .insert(root, child, joint, true)
        .unwrap();
    {
        let (mb, _) = world.multibody_joints.get_mut(h).unwrap();
        mb.damping_mut().fill(0.0);
        mb.generalized_velocity_mut()[3] = 1.0;
    }
    // The first step writes the link velocities: momentum from then on.
    world.step();
    let (m, c0) = centre_of_mass_3d(&world);
    let mut p = [0.0f32; 3];
    for (_, rb) in world.bodies.iter() {
        for k in 0..3 {
            p[k] += rb.mass() * rb.linvel()[k];
        }
    }
    for _ in 0..1000 {
        world.step();
    }
    let (_, c1) = centre_of_mass_3d(&world);
    let spun = world.bodies[root].rotation().to_scaled_axis().x;
    assert!(spun > 0.8, "the root turned {spun} rad");
    for k in 0..3 {
        let expect = c0[k] + p[k] / m * 1.0;
        assert!(
            (c1[k] - expect).abs() < 2e-4,
            "axis {k}: centre of mass at {} m, momentum says {expect} m (turned {spun} rad)",
            c1[k]
        );
    }
}

#[test]
fn spinning_free_multibody_2d_keeps_its_centre_of_mass_on_a_line() {
    use rapier2d::prelude::*;
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    world.integration_parameters.dt = 1e-3;
    let root = world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                Vector::new(0.0, COM_OFFSET),
                1.0,
                1e-3,
            )),
    );
    let child = world.insert_body(
        RigidBodyBuilder::dynamic()
            .can_sleep(false)
            .translation(Vector::new(0.0, -0.1))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 0.2, 1e-4)),
    );
    let joint = RevoluteJointBuilder::new()
        .local_anchor1(Vector::new(0.0, -0.1))
        .build();
    let h = world
        .multibody_joints
        .insert(root, child, joint, true)
        .unwrap();
    {
        let (mb, _) = world.multibody_joints.get_mut(h).unwrap();
        mb.damping_mut().fill(0.0);
        mb.generalized_velocity_mut()[2] = 1.0;
    }
    world.step();
    let centre = |world: &PhysicsWorld| {
        let (mut m, mut c) = (0.0f32, Vector::ZERO);
        for (_, rb) in world.bodies.iter() {
            m += rb.mass();
            c += rb.mass() * (rb.position() * rb.mass_properties().local_mprops.local_com);
        }
        (m, c / m)
    };
    let (m, c0) = centre(&world);
    let p = world
        .bodies
        .iter()
        .fold(Vector::ZERO, |a, (_, rb)| a + rb.mass() * rb.linvel());
    for _ in 0..1000 {
        world.step();
    }
    let (_, c1) = centre(&world);
    let spun = world.bodies[root].rotation().angle();
    assert!(spun > 0.8, "the root turned {spun} rad");
    let miss = (c1 - (c0 + p / m)).length();
    assert!(
        miss < 2e-4,
        "centre of mass {miss} m off its line (turned {spun} rad)"
    );
}
