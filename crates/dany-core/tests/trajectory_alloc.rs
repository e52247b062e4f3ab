//! The per-sample paths of trajectories and kinematics allocate nothing: a counting
//! global allocator around each call.
#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use dany_core::kinematics::{BipedMassModel, LegGeometry, Side, gait_link_coms, gait_pose};
use dany_core::trajectory::*;
use nalgebra::Vector3;

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    let before = ALLOCS.load(Ordering::SeqCst);
    let r = f();
    (r, ALLOCS.load(Ordering::SeqCst) - before)
}

#[test]
fn per_sample_paths_do_not_allocate() {
    let g = Gait::new(GaitParams::default()).unwrap();
    let geo = LegGeometry::DANY_WALKER;
    let m = BipedMassModel::DANY_WALKER;
    let hx = HipForward::new(HipForwardParams {
        x_hs: 0.0,
        x_hl: 0.01,
        x_he: 0.03,
        v_xhs: 0.0,
        v_xhe: 0.0,
        a0: 0.0,
        t1: 0.3,
        t_p: 0.8,
    })
    .unwrap();
    let fz = FootHeight::new(FootHeightParams {
        z_fs: 0.0,
        z_fm: 0.01,
        z_fe: 0.0,
        t_m: 0.4,
        t_s: 0.8,
    })
    .unwrap();
    let mut coeffs = [0.0; 4];
    let (acc, n) = count(|| {
        let mut acc = 0.0;
        for i in 0..2000 {
            let t = i as f64 * 0.005;
            let s = g.sample(t);
            acc +=
                s.hip.x + s.left_foot.z + s.zmp_ref.y + g.eval(t, Derivative::Acceleration).hip.y;
            acc += hx.eval(t, Derivative::Velocity) + fz.eval(t, Derivative::Position);
            let q = geo.ik(Side::Left, &(s.left_foot - s.hip)).unwrap();
            acc += geo.fk(Side::Left, &q).position.z;
            acc += gait_pose(&g, &geo, t).unwrap().1[2];
            acc += gait_link_coms(&g, &geo, &m, t).unwrap()[3].x;
        }
        interpolate(&[0.0, 1.0, 2.0, 3.0], &[2.0, 1.0, 0.0, 5.0], &mut coeffs).unwrap();
        acc += evaluate(&coeffs, 0.5);
        // Error paths too.
        acc += geo
            .ik(Side::Left, &Vector3::new(1.0, 0.0, 0.0))
            .map(|q| q[0])
            .unwrap_or(0.0);
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "{n} allocations on per-sample paths");
}
