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

/// Patch 2 of PATCHES.md: the mass matrix is assembled over each link's ancestor columns.
/// Against the dense formula M = Σ Jᵀ·diag(m, m, m, I_world)·J + diag(armature), built here
/// from the public body Jacobians and each body's own mass, principal inertia and pose,
/// on a branching tree in a bent, turned configuration.
/// A branching tree: a free root with an offset centre of mass and two chains of three
/// revolute links about x, y and z; no gravity. Returns the world, the joint handles and
/// each body's (mass, principal inertia) as given to rapier.
#[allow(clippy::type_complexity)]
fn branching_tree() -> (
    rapier3d::prelude::PhysicsWorld,
    Vec<rapier3d::prelude::MultibodyJointHandle>,
    std::collections::HashMap<rapier3d::prelude::RigidBodyHandle, (f32, rapier3d::prelude::Vector)>,
) {
    use rapier3d::prelude::*;
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::ZERO;
    // Each body's mass and principal inertia (body axes), as given to rapier.
    let mut given = std::collections::HashMap::new();
    let mut body = |world: &mut PhysicsWorld, x: f32, mass: f32, com: Vector, inertia: Vector| {
        let h = world.insert_body(
            RigidBodyBuilder::dynamic()
                .can_sleep(false)
                .translation(Vector::new(x, 0.0, 0.0))
                .additional_mass_properties(MassProperties::new(com, mass, inertia)),
        );
        given.insert(h, (mass, inertia));
        h
    };
    let root = body(
        &mut world,
        0.0,
        1.0,
        Vector::new(0.01, -0.02, COM_OFFSET),
        Vector::new(2e-3, 3e-3, 4e-3),
    );
    let axes = [Vector::X, Vector::Y, Vector::Z];
    let mut handles = Vec::new();
    for chain in 0..2 {
        let mut parent = root;
        for k in 0..3 {
            let b = body(
                &mut world,
                0.1 * (k + 1) as f32,
                0.2 + 0.05 * k as f32,
                Vector::new(0.02, 0.01 * chain as f32, -0.03),
                Vector::new(1e-4, 2e-4 + 1e-5 * k as f32, 3e-4),
            );
            let joint = RevoluteJointBuilder::new(axes[(k + chain) % 3])
                .local_anchor1(Vector::new(0.1, 0.03 - 0.06 * chain as f32, 0.0))
                .build();
            handles.push(
                world
                    .multibody_joints
                    .insert(parent, b, joint, true)
                    .unwrap(),
            );
            parent = b;
        }
    }
    (world, handles, given)
}

/// The dense mass matrix `Σ Jᵀ·diag(m, m, m, R·I·Rᵀ)·J + diag(armature)` of the multibody
/// `mb`, built from its public body Jacobians and the masses and inertias given to rapier.
fn dense_mass_matrix(
    world: &rapier3d::prelude::PhysicsWorld,
    mb: &rapier3d::prelude::Multibody,
    given: &std::collections::HashMap<
        rapier3d::prelude::RigidBodyHandle,
        (f32, rapier3d::prelude::Vector),
    >,
) -> rapier3d::na::DMatrix<f64> {
    use rapier3d::na::{DMatrix, Matrix3, Matrix6};
    use rapier3d::prelude::*;
    let axes = [Vector::X, Vector::Y, Vector::Z];
    let n = mb.ndofs();
    let mut m = DMatrix::<f64>::zeros(n, n);
    for l in 0..mb.num_links() {
        let link = mb.link(l).unwrap();
        let rb = &world.bodies[link.rigid_body_handle()];
        let (mass, p) = given[&link.rigid_body_handle()];
        let r = rb.rotation();
        let rot = Matrix3::from_fn(|i, j| (*r * axes[j])[i] as f64);
        let principal = rapier3d::na::Vector3::new(p.x as f64, p.y as f64, p.z as f64);
        let inertia = rot * Matrix3::from_diagonal(&principal) * rot.transpose();
        let mut a = Matrix6::<f64>::zeros();
        for i in 0..3 {
            a[(i, i)] = mass as f64;
        }
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
        let j = mb.body_jacobian(l).map(|x| x as f64);
        m += j.transpose() * a * &j;
    }
    for i in 0..n {
        m[(i, i)] += mb.armature()[i] as f64;
    }
    m
}

/// The generalized force `Jᵀ·[f; p × f]` of a force `f` at the world point `p` on link `l`
/// of `mb`: the point's velocity is `J_v + (p − c) × J_ω` (c the link's centre of mass).
fn generalized_force(
    world: &rapier3d::prelude::PhysicsWorld,
    mb: &rapier3d::prelude::Multibody,
    l: usize,
    point: rapier3d::prelude::Vector,
    force: rapier3d::prelude::Vector,
) -> rapier3d::na::DVector<f64> {
    let link = mb.link(l).unwrap();
    let rb = &world.bodies[link.rigid_body_handle()];
    let r = point - rb.center_of_mass();
    let j = mb.body_jacobian(l).map(|x| x as f64);
    let f = [force.x as f64, force.y as f64, force.z as f64];
    let r = [r.x as f64, r.y as f64, r.z as f64];
    // The wrench about the centre of mass: force and r × f.
    let torque = [
        r[1] * f[2] - r[2] * f[1],
        r[2] * f[0] - r[0] * f[2],
        r[0] * f[1] - r[1] * f[0],
    ];
    let w = rapier3d::na::Vector6::new(f[0], f[1], f[2], torque[0], torque[1], torque[2]);
    j.transpose() * w
}

/// The branching tree without joint damping, after one step, with the handles and masses
/// of [`branching_tree`] and the deepest link of its second chain (link id and body).
#[allow(clippy::type_complexity)]
fn undamped_tree() -> (
    rapier3d::prelude::PhysicsWorld,
    Vec<rapier3d::prelude::MultibodyJointHandle>,
    std::collections::HashMap<rapier3d::prelude::RigidBodyHandle, (f32, rapier3d::prelude::Vector)>,
    usize,
    rapier3d::prelude::RigidBodyHandle,
) {
    let (mut world, handles, given) = branching_tree();
    let (mb, link_id) = world.multibody_joints.get_mut(handles[5]).unwrap();
    mb.damping_mut().fill(0.0);
    let body = mb.link(link_id).unwrap().rigid_body_handle();
    world.step();
    (world, handles, given, link_id, body)
}

/// Patch 6, the free accelerations: a force and a torque on the deepest link of one chain
/// of the branching tree at rest (zero gravity, so no Coriolis, gyroscopic or implicit
/// terms) change its generalized velocity in one step by `dt·M⁻¹·Jᵀ·w`, with M and J
/// dense. The restricted product `Jᵀ·w` over the link's ancestor columns must reach every
/// one of them (the root's six and the chain's three).
#[test]
fn a_force_on_a_deep_link_accelerates_every_ancestor_dof() {
    use rapier3d::prelude::*;
    let (mut world, handles, given, link_id, body) = undamped_tree();
    let (mb, _) = world.multibody_joints.get(handles[5]).unwrap();
    let force = Vector::new(0.3, -0.2, 0.5);
    let torque = Vector::new(0.01, 0.02, -0.015);
    let com = world.bodies[body].center_of_mass();
    let mut want = generalized_force(&world, mb, link_id, com, force);
    // The torque's generalized force: J_ωᵀ·τ.
    let j = mb.body_jacobian(link_id).map(|x| x as f64);
    let (tx, ty, tz) = (torque.x as f64, torque.y as f64, torque.z as f64);
    want += j.transpose() * rapier3d::na::Vector6::new(0.0, 0.0, 0.0, tx, ty, tz);
    let m = dense_mass_matrix(&world, mb, &given);
    let dt = world.integration_parameters.dt as f64;
    let want = m.try_inverse().unwrap() * want * dt;
    let n = mb.ndofs();
    let v0: Vec<f64> = mb
        .generalized_velocity()
        .iter()
        .map(|&x| x as f64)
        .collect();
    world.bodies[body].add_force(force, true);
    world.bodies[body].add_torque(torque, true);
    world.step();
    let (mb, _) = world.multibody_joints.get(handles[5]).unwrap();
    let v1 = mb.generalized_velocity();
    let scale = want.amax();
    for i in 0..n {
        let got = v1[i] as f64 - v0[i];
        assert!(
            (got - want[i]).abs() <= 2e-3 * scale,
            "dof {i}: Δv {got} vs dense dt·M⁻¹·Jᵀ·w {}",
            want[i]
        );
    }
    // Every ancestor dof moves in the simulation (the chain's joints and the root's six).
    let moved = (0..n)
        .filter(|&i| (v1[i] as f64 - v0[i]).abs() > 1e-3 * scale)
        .count();
    assert!(moved >= 9, "only {moved} dofs moved");
}

/// Patch 6, the contact Jacobians: a frictionless ball on the deepest link of one chain
/// lands on a fixed floor while the tree falls straight down (no rotation, zero gravity, so
/// no Coriolis terms). The contact's impulse changes the generalized velocity along
/// `M⁻¹·Jᵀ·n` only, with `J` the contact point's dense Jacobian: a column of `J` left out of
/// the contact's row turns the change away from that direction.
#[test]
fn a_contact_on_a_deep_link_pushes_along_the_dense_jacobian() {
    use rapier3d::prelude::*;
    let (mut world, handles, given, link_id, body) = undamped_tree();
    let radius = 0.02;
    // The ball off the link's joint axis, so that every column of the row is nonzero.
    let offset = Vector::new(0.03, 0.02, -0.01);
    let centre = world.bodies[body].position() * offset;
    world.insert_collider(
        ColliderBuilder::ball(radius)
            .translation(offset)
            .density(0.0)
            .friction(0.0)
            .restitution(0.0),
        Some(body),
    );
    // The floor's top 0.5 mm below the ball's bottom: reached within a step at 0.2 m/s.
    let top = centre.z - radius - 5e-4;
    let floor = world.insert_body(RigidBodyBuilder::fixed().translation(Vector::new(
        centre.x,
        centre.y,
        top - 0.1,
    )));
    world.insert_collider(
        ColliderBuilder::cuboid(0.5, 0.5, 0.1)
            .friction(0.0)
            .restitution(0.0),
        Some(floor),
    );
    {
        let (mb, _) = world.multibody_joints.get_mut(handles[5]).unwrap();
        mb.generalized_velocity_mut()[2] = -0.2;
    }
    // Steps until the contact's impulse changes the velocity (a uniform fall before).
    let mut dv = rapier3d::na::DVector::<f64>::zeros(0);
    let mut dir = dv.clone();
    for _ in 0..20 {
        let (mb, _) = world.multibody_joints.get(handles[5]).unwrap();
        let v0: Vec<f64> = mb
            .generalized_velocity()
            .iter()
            .map(|&x| x as f64)
            .collect();
        let point = world.bodies[body].position() * offset - Vector::new(0.0, 0.0, radius);
        let jn = generalized_force(&world, mb, link_id, point, Vector::Z);
        dir = dense_mass_matrix(&world, mb, &given).try_inverse().unwrap() * jn;
        world.step();
        let (mb, _) = world.multibody_joints.get(handles[5]).unwrap();
        dv = rapier3d::na::DVector::<f64>::from_fn(mb.ndofs(), |i, _| {
            mb.generalized_velocity()[i] as f64 - v0[i]
        });
        if dv.norm() > 1e-2 {
            break;
        }
    }
    assert!(dv.norm() > 1e-2, "no contact impulse: Δv = {dv}");
    let cosine = dv.dot(&dir) / (dv.norm() * dir.norm());
    assert!(
        cosine > 0.9999,
        "Δv is not along M⁻¹·Jᵀ·n: cosine {cosine}, Δv {dv}, direction {dir}"
    );
}

#[test]
fn the_tree_sparse_mass_matrix_is_the_dense_one() {
    let (mut world, handles, given) = branching_tree();
    let (mb, _) = world.multibody_joints.get_mut(handles[0]).unwrap();
    let n = mb.ndofs();
    let disp: Vec<f32> = (0..n)
        .map(|i| if i < 6 { 0.0 } else { 0.3 + 0.2 * i as f32 })
        .collect();
    mb.apply_displacements(&disp);
    for (i, a) in mb.armature_mut().iter_mut().enumerate() {
        *a = 1e-4 * i as f32;
    }
    mb.forward_kinematics(&world.bodies, true);
    mb.update_rigid_bodies(&mut world.bodies, true);
    // One step (no gravity, at rest) makes rapier compute the bodies' mass properties.
    world.step();
    let (mb, _) = world.multibody_joints.get_mut(handles[0]).unwrap();
    let diag_inv = mb.dof_inverse_inertia(&world.bodies);

    let (mb, _) = world.multibody_joints.get(handles[0]).unwrap();
    let m = dense_mass_matrix(&world, mb, &given);
    let inv = m.try_inverse().unwrap();
    for i in 0..n {
        let (got, want) = (diag_inv[i] as f64, inv[(i, i)]);
        assert!(
            (got - want).abs() <= 2e-3 * want.abs(),
            "dof {i}: diag(M^-1) {got} vs dense {want}"
        );
    }
}

/// Patch 2's Coriolis and gyroscopic products drive the accelerations of a moving tree: the
/// branching tree, free in zero gravity with every joint and the root moving, keeps its
/// centre of mass on a straight line at its momentum's velocity.
#[test]
fn a_moving_free_tree_keeps_its_momentum() {
    let (mut world, handles, given) = branching_tree();
    {
        let (mb, _) = world.multibody_joints.get_mut(handles[0]).unwrap();
        mb.damping_mut().fill(0.0);
        let n = mb.ndofs();
        let mut v = mb.generalized_velocity_mut();
        for i in 0..n {
            v[i] = if i < 3 {
                0.0
            } else {
                0.8 - 0.3 * (i % 4) as f32
            };
        }
    }
    world.step();
    let centre = |world: &rapier3d::prelude::PhysicsWorld| {
        let (mut m, mut c) = (0.0f64, [0.0f64; 3]);
        for (h, rb) in world.bodies.iter() {
            let mass = given[&h].0 as f64;
            let p = rb.position() * rb.mass_properties().local_mprops.local_com;
            m += mass;
            for k in 0..3 {
                c[k] += mass * p[k] as f64;
            }
        }
        c.map(|x| x / m)
    };
    // Uniform motion: equal displacements over equal times (the link velocities rapier
    // reports lag a step behind a multibody's, so positions only), to rapier's first-order
    // integration: 0.33 mm of 205 mm here, bit for bit the same with the dense products.
    let c0 = centre(&world);
    for _ in 0..250 {
        world.step();
    }
    let c1 = centre(&world);
    for _ in 0..250 {
        world.step();
    }
    let c2 = centre(&world);
    for k in 0..3 {
        let (d1, d2) = (c1[k] - c0[k], c2[k] - c1[k]);
        assert!(
            (d2 - d1).abs() < 5e-3 * d1.abs() + 1e-4,
            "axis {k}: the centre of mass moved {d1} m, then {d2} m"
        );
    }
}

/// Patch 5: the forward kinematics at a step's start are skipped when none of their inputs
/// changed since the last substep, so a change the user makes between steps must still be
/// seen. Here a link's centre of mass is moved (the tree at rest, so that nothing else
/// changes): after the next step its body Jacobian must be the motion of the new centre of
/// mass, `ω × (c − p)` for its own revolute joint (axis ω through the anchor p), and a move of
/// the root's pose must carry every link with it.
#[test]
fn a_change_between_steps_is_seen_by_the_kinematics() {
    use rapier3d::prelude::*;
    let (mut world, handles, given) = branching_tree();
    world.step();
    world.step();
    let (mb, link_id) = world.multibody_joints.get_mut(handles[2]).unwrap();
    let link = mb.link(link_id).unwrap();
    let (body, dof) = (link.rigid_body_handle(), link.assembly_id());
    let root = mb.root().rigid_body_handle();
    let (mass, inertia) = given[&body];
    let new_com = Vector::new(-0.04, 0.05, 0.02);
    world.bodies[body]
        .set_additional_mass_properties(MassProperties::new(new_com, mass, inertia), true);
    world.step();
    let (mb, _) = world.multibody_joints.get(handles[2]).unwrap();
    let rb = &world.bodies[body];
    let (c, p) = (rb.position() * new_com, rb.position().translation);
    let j = mb.body_jacobian(link_id);
    let w = Vector::new(j[(3, dof)], j[(4, dof)], j[(5, dof)]);
    let want = w.cross(c - p);
    for k in 0..3 {
        assert!(
            (j[(k, dof)] - want[k]).abs() < 1e-5,
            "row {k}: J_v {} vs ω × (c − p) {} (the old centre of mass gave {})",
            j[(k, dof)],
            want[k],
            w.cross(rb.position().rotation * Vector::new(0.02, 0.0, -0.03))[k]
        );
    }
    // The root moved by the user: every link follows at the next step.
    let before = world.bodies[body].translation();
    let shift = Vector::new(0.3, -0.2, 0.1);
    let pose = *world.bodies[root].position();
    world.bodies[root].set_position(
        Pose::from_parts(pose.translation + shift, pose.rotation),
        true,
    );
    world.step();
    let moved = world.bodies[body].translation() - before;
    assert!(
        (moved - shift).length() < 1e-5,
        "the link moved {moved:?}, the root {shift:?}"
    );
}

/// Patch 3: the mass matrices' in-place factorizations against nalgebra's own LU.
mod mass_factorization {
    use rapier3d::dynamics::MassMatrixFactorization;
    use rapier3d::na::{DMatrix, DVector};

    /// A reproducible pseudo-random matrix with entries in [-0.5, 0.5).
    fn matrix(n: usize, seed: u64) -> DMatrix<f32> {
        let mut s = seed;
        DMatrix::from_fn(n, n, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 40) as f32 / (1u64 << 24) as f32) - 0.5
        })
    }

    /// max |A·x − b| / max |b|.
    fn residual(a: &DMatrix<f32>, x: &DVector<f32>, b: &DVector<f32>) -> f32 {
        (a * x - b).amax() / b.amax()
    }

    #[test]
    fn a_symmetric_positive_definite_system_is_solved_as_nalgebra_solves_it() {
        // 16 is the Dany walker's size; 70 is past the explicit inverse's 64.
        for n in [1, 2, 6, 16, 23, 70] {
            let g = matrix(n, n as u64);
            let a = &g * g.transpose() + DMatrix::identity(n, n) * 0.5;
            let b = DVector::from_fn(n, |i, _| i as f32 - 3.0);
            let mut f = MassMatrixFactorization::default();
            f.factorize_symmetric(&a, n);
            assert_eq!(f.dim(), n);
            let mut x = b.clone();
            assert!(f.solve_mut(&mut x));
            let reference = a.clone().lu().solve(&b).unwrap();
            assert!(residual(&a, &x, &b) < 1e-4, "n = {n}: residual");
            assert!(
                (&x - &reference).amax() < 1e-3 * reference.amax(),
                "n = {n}: {x} vs {reference}"
            );
        }
    }

    /// Patch 7: `A = M + E` with `E` small and not symmetric (the implicit Coriolis terms)
    /// is solved by refinement on `M`'s factorization to the accuracy of an LU of `A`
    /// itself (the residual against `A`, in f64, as small as the LU's); with `E` as large
    /// as `M` the refinement does not converge and says so, leaving `b` as it was.
    #[test]
    fn a_nearby_system_is_solved_by_refinement_or_refused() {
        for (n, scale) in [(1, 1e-2), (6, 1e-3), (16, 1e-2), (16, 5e-2), (23, 1e-2)] {
            let g = matrix(n, 3 + n as u64);
            let m = &g * g.transpose() + DMatrix::identity(n, n) * 0.5;
            let a = &m + matrix(n, 11 + n as u64) * scale;
            let b = DVector::from_fn(n, |i, _| 2.0 - 0.3 * i as f32);
            let mut f = MassMatrixFactorization::default();
            f.factorize_symmetric(&m, n);
            let mut x = b.clone();
            assert!(
                f.solve_refined(&a, x.as_mut_slice()),
                "n = {n}, |E| {scale}"
            );
            let mut lu = MassMatrixFactorization::default();
            lu.factorize(&a, n);
            let mut y = b.clone();
            assert!(lu.solve_mut(&mut y));
            let (a64, b64) = (a.clone().cast::<f64>(), b.clone().cast::<f64>());
            let r64 =
                |x: &DVector<f32>| (&a64 * x.clone().cast::<f64>() - &b64).amax() / b64.amax();
            assert!(
                r64(&x) <= 4.0 * r64(&y) + 1e-6,
                "n = {n}, |E| {scale}: residual {} against the LU's {}",
                r64(&x),
                r64(&y)
            );
        }
        // The leading block of a larger matrix (the kinematic dofs rearranged past `dim`):
        // the rest of the matrix is not read.
        let (n, dim) = (16, 11);
        let g = matrix(n, 9);
        let m = &g * g.transpose() + DMatrix::identity(n, n) * 0.5;
        let mut a = &m + matrix(n, 13) * 1e-2;
        let block = a.view((0, 0), (dim, dim)).into_owned();
        for i in 0..n {
            for j in 0..n {
                if i >= dim || j >= dim {
                    a[(i, j)] = f32::NAN;
                }
            }
        }
        let mut f = MassMatrixFactorization::default();
        f.factorize_symmetric(&m, dim);
        let b = DVector::from_fn(dim, |i, _| 1.0 - 0.2 * i as f32);
        let mut x = b.clone();
        assert!(f.solve_refined(&a, x.as_mut_slice()));
        assert!(residual(&block, &x, &b) < 1e-5, "leading block: residual");
        // E as large as M: x += M⁻¹(b − A x) diverges.
        let n = 16;
        let g = matrix(n, 5);
        let m = &g * g.transpose() + DMatrix::identity(n, n) * 0.5;
        let a = &m * 3.0;
        let mut f = MassMatrixFactorization::default();
        f.factorize_symmetric(&m, n);
        let b = DVector::from_fn(n, |i, _| 1.0 + i as f32);
        let mut x = b.clone();
        assert!(!f.solve_refined(&a, x.as_mut_slice()));
        assert_eq!(
            x, b,
            "a refused system leaves the right-hand side unchanged"
        );
    }

    #[test]
    fn a_general_system_is_solved_with_row_swaps() {
        for n in [2, 3, 16, 20] {
            let mut a = matrix(n, 7 + n as u64) + DMatrix::identity(n, n);
            // A zero leading entry needs a row swap.
            a[(0, 0)] = 0.0;
            let b = DVector::from_fn(n, |i, _| 1.0 + i as f32);
            let mut f = MassMatrixFactorization::default();
            f.factorize(&a, n);
            let mut x = b.clone();
            assert!(f.solve_mut(&mut x), "n = {n}");
            let reference = a.clone().lu().solve(&b).unwrap();
            assert!(residual(&a, &x, &b) < 1e-4, "n = {n}: residual");
            assert!(
                (&x - &reference).amax() < 1e-3 * reference.amax(),
                "n = {n}"
            );
        }
    }

    #[test]
    fn only_the_leading_block_is_factorized_and_several_columns_are_solved() {
        // The kinematic degrees of freedom are moved to the end and left out.
        let mut a = DMatrix::<f32>::identity(5, 5) * 2.0;
        a[(0, 1)] = 0.5;
        a[(1, 0)] = 0.5;
        a[(4, 4)] = f32::NAN; // outside the block: never read
        let mut f = MassMatrixFactorization::default();
        f.factorize_symmetric(&a, 3);
        assert_eq!(f.dim(), 3);
        let block = a.view((0, 0), (3, 3)).into_owned();
        let b = DMatrix::from_fn(3, 2, |i, j| (i + 2 * j) as f32 + 1.0);
        let mut x = b.clone();
        assert!(f.solve_mut(&mut x));
        assert!((&block * &x - &b).amax() < 1e-5);
        // A strided right-hand side (a row of a matrix) is solved too.
        let mut rows = DMatrix::from_fn(2, 3, |i, j| (i * 3 + j) as f32);
        let expected = block.clone().lu().solve(&rows.row(1).transpose()).unwrap();
        let mut row = rows.row_mut(1).transpose();
        assert!(f.solve_mut(&mut row));
        rows.row_mut(1).copy_from(&row.transpose());
        assert!((rows.row(1).transpose() - expected).amax() < 1e-5);
    }

    #[test]
    fn an_indefinite_symmetric_matrix_falls_back_to_lu() {
        // Cholesky fails at the second pivot (1 − 4 < 0); LU solves it.
        let a = DMatrix::from_row_slice(2, 2, &[1.0f32, 2.0, 2.0, 1.0]);
        let mut f = MassMatrixFactorization::default();
        f.factorize_symmetric(&a, 2);
        let b = DVector::from_row_slice(&[3.0f32, 3.0]);
        let mut x = b.clone();
        assert!(f.solve_mut(&mut x));
        assert!(residual(&a, &x, &b) < 1e-6, "{x}");
    }

    #[test]
    fn a_singular_matrix_is_reported() {
        let a = DMatrix::from_row_slice(2, 2, &[1.0f32, 2.0, 2.0, 4.0]);
        let mut f = MassMatrixFactorization::default();
        f.factorize(&a, 2);
        let mut x = DVector::from_row_slice(&[1.0f32, 1.0]);
        assert!(!f.solve_mut(&mut x));
        f.factorize_symmetric(&a, 2);
        let mut x = DVector::from_row_slice(&[1.0f32, 1.0]);
        assert!(!f.solve_mut(&mut x));
    }

    #[test]
    fn refactorizing_reuses_the_buffers() {
        let mut f = MassMatrixFactorization::default();
        f.factorize_symmetric(&(DMatrix::<f32>::identity(8, 8) * 2.0), 8);
        f.factorize_symmetric(&(DMatrix::<f32>::identity(3, 3) * 4.0), 3);
        assert_eq!(f.dim(), 3);
        let mut x = DVector::from_element(3, 8.0f32);
        assert!(f.solve_mut(&mut x));
        assert!(x.iter().all(|v| (v - 2.0).abs() < 1e-6));
    }
}
