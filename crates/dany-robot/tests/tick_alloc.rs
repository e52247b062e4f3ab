//! The host's per-tick work outside the bus library allocates nothing: the controller tick
//! with its derived signals (both jobs), the log row, the sensor frame's parsing and
//! encoding. (The servo bus's sync read and write go through `rustypot`, which returns
//! its answers in fresh vectors: that is the one allocation per tick of the loop.)

#[path = "../../dany-sim/tests/common/mod.rs"]
mod common;

use dany_robot::RobotFile;
use dany_robot::board::{FrameParser, SensorFrame};
use dany_robot::hardware::{Job, controller};
use dany_sim::config::Config;

#[global_allocator]
static GLOBAL: common::Counting = common::Counting;

#[test]
fn the_host_tick_allocates_nothing() {
    let file = RobotFile::dany_walker("a", "b");
    for job in [Job::Balance, Job::Walk, Job::Hold] {
        let (mut c, model) = controller(job, &Config::default(), &file).unwrap();
        let mut s = model.state();
        s.forces.copy_from_slice(&[2.0, 1.0, 1.0, 2.0, 1.0, 1.0]);
        let mut log = dany_sim::Log::new(model.log_names());
        log.reserve(300);
        let mut row = Vec::with_capacity(log.names().len());
        let mut parser = FrameParser::default();
        // The first ticks may size internal buffers; count from the tenth.
        for k in 0..10 {
            model.tick(c.as_mut(), k as f64 * 0.01, &mut s).unwrap();
        }
        let n = common::allocations_in(|| {
            for k in 10..210 {
                let f = SensorFrame {
                    seq: k as u16,
                    ..Default::default()
                };
                parser.push(&f.encode());
                let _ = parser.next_frame();
                s.forces[0] = 2.0 + 0.001 * k as f64;
                model.tick(c.as_mut(), k as f64 * 0.01, &mut s).unwrap();
                model.log_row_for_test(&s, &mut row);
                log.push_values(&row).unwrap();
            }
        });
        assert_eq!(n, 0, "{}: {n} allocations in 200 ticks", job.name());
    }
}
