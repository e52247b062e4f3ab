//! Per-sample costs: a gait sample (hip + two feet + phase + ZMP set point), one leg's
//! IK, and interpolation of 4 points.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dany_core::kinematics::{LegGeometry, Side};
use dany_core::trajectory::{Gait, GaitParams, evaluate, interpolate};
use nalgebra::Vector3;

fn benches(c: &mut Criterion) {
    let g = Gait::new(GaitParams::default()).unwrap();
    let dur = g.duration();
    let mut t = 0.0;
    c.bench_function("gait_sample", |b| {
        b.iter(|| {
            t += 0.0137;
            if t > dur {
                t = 0.0;
            }
            black_box(g.sample(black_box(t)))
        })
    });
    let geo = LegGeometry::DANY_WALKER;
    let target = Vector3::new(0.01, 0.045, -0.18);
    c.bench_function("leg_ik", |b| {
        b.iter(|| black_box(geo.ik(Side::Left, black_box(&target))))
    });
    c.bench_function("leg_fk", |b| {
        b.iter(|| black_box(geo.fk(Side::Left, black_box(&[0.05, -0.4, 0.8, -0.4, -0.05]))))
    });
    c.bench_function("interpolate_4", |b| {
        b.iter(|| {
            let mut a = [0.0; 4];
            interpolate(
                black_box(&[0.0, 1.0, 2.0, 3.0]),
                black_box(&[2.0, 1.0, 0.0, 5.0]),
                &mut a,
            )
            .unwrap();
            black_box(evaluate(&a, 0.5))
        })
    });
}

criterion_group!(trajectory, benches);
criterion_main!(trajectory);
