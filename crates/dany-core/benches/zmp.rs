//! ZMP benchmarks: one foot's centre of pressure from 3 sensors, the ZMP of a wrench
//! system, and the support polygon (build and margin).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use dany_core::zmp::{SupportPolygon, centre_of_pressure, foot_corners, from_wrenches};

fn zmp(c: &mut Criterion) {
    let sensors = [[-0.04, 0.0], [0.05, 0.025], [0.05, -0.025]];
    let forces = [4.0, 3.0, 2.5];
    c.bench_function("centre_of_pressure 3 sensors 2D", |b| {
        b.iter(|| centre_of_pressure(black_box(&forces), black_box(&sensors), 1e-3).unwrap())
    });
    let lateral = [0.0, 0.025, -0.025];
    c.bench_function("centre_of_pressure 3 sensors 1D", |b| {
        b.iter(|| centre_of_pressure(black_box(&forces), black_box(&lateral), 1e-3).unwrap())
    });
    let points = [[-0.04, 0.04, 0.0], [0.05, 0.065, 0.0], [0.05, 0.015, 0.0]];
    let wrench = [[0.1, 0.0, 4.0], [0.0, 0.1, 3.0], [0.0, 0.0, 2.5]];
    c.bench_function("from_wrenches 3 points", |b| {
        b.iter(|| from_wrenches(black_box(&points), black_box(&wrench), None, 1e-3).unwrap())
    });

    let left = foot_corners([0.03, 0.04], 0.0, 0.10, 0.06).unwrap();
    let right = foot_corners([0.0, -0.04], 0.0, 0.10, 0.06).unwrap();
    let corners = [left, right];
    c.bench_function("SupportPolygon::new 8 corners", |b| {
        b.iter(|| SupportPolygon::<32>::new(black_box(corners.as_flattened())).unwrap())
    });
    let poly = SupportPolygon::<32>::new(corners.as_flattened()).unwrap();
    c.bench_function("SupportPolygon::margin inside", |b| {
        b.iter(|| poly.margin(black_box([0.015, 0.0])))
    });
    c.bench_function("SupportPolygon::margin outside", |b| {
        b.iter(|| poly.margin(black_box([0.2, 0.1])))
    });
}

criterion_group!(benches, zmp);
criterion_main!(benches);
