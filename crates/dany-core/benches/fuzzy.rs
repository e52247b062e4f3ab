//! Speed of the fuzzy PD: closed form, the general engine on the 4 rules, a stateful
//! controller tick, a look-up-table evaluation.

use criterion::{Criterion, criterion_group, criterion_main};
use dany_core::fuzzy::{ControlSurface, Engine, FuzzyPd, FuzzyPdParams, fuzzy_pd};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    c.bench_function("fuzzy_pd closed form [4.44]", |b| {
        b.iter(|| fuzzy_pd(black_box(0.3), black_box(-0.2), black_box(1.0)))
    });
    let mut engine = Engine::fuzzy_pd(1.0).unwrap();
    let mut out = [0.0];
    c.bench_function("engine.evaluate, 4 rules", |b| {
        b.iter(|| {
            engine.evaluate(black_box(&[0.3, -0.2]), &mut out).unwrap();
            out[0]
        })
    });
    let mut pd = FuzzyPd::new(FuzzyPdParams::DANY_WALKER).unwrap();
    let mut y = 0.0;
    c.bench_function("FuzzyPd::step", |b| {
        b.iter(|| {
            y += 1e-4;
            pd.step(black_box(0.0), black_box(y)).unwrap()
        })
    });
    let surface = ControlSurface::square(1.0, 33).unwrap();
    c.bench_function("ControlSurface::eval (33x33)", |b| {
        b.iter(|| surface.eval(black_box(0.3), black_box(-0.2)).unwrap())
    });
    let e: Vec<f64> = (0..1_000_000)
        .map(|i| ((i as f64) * 1e-3).sin() * 2.0)
        .collect();
    let r: Vec<f64> = (0..1_000_000)
        .map(|i| ((i as f64) * 7e-4).cos() * 2.0)
        .collect();
    let mut u = vec![0.0; e.len()];
    c.bench_function("fuzzy_pd over 1e6 points (slices)", |b| {
        b.iter(|| {
            for ((o, &x), &y) in u.iter_mut().zip(&e).zip(&r) {
                *o = fuzzy_pd(x, y, 1.0);
            }
            black_box(u[0])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
