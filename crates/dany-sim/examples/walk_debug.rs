//! Temporary debugging trace of a walk.
use dany_sim::walk::{WalkController, WalkParams, true_margin};
use dany_sim::{SimConfig, Simulation};
fn main() -> dany_sim::Result<()> {
    let mut p = WalkParams::DANY_WALKER;
    p.gait.steps = 3;
    let on = std::env::args().nth(1).map(|a| a == "on").unwrap_or(true);
    if !on { p.balance = None; }
    let mut sim = Simulation::dany_walker(SimConfig::default())?;
    let mut c = WalkController::new(p, &sim)?;
    let dur = p.duration()?;
    let mut k = 0;
    while sim.time() < dur {
        sim.run(0.01, &mut c, None)?;
        let t = *c.last_tick();
        let z = sim.true_zmp().unwrap_or([f64::NAN; 2]);
        let com = sim.com();
        if k % 5 == 0 {
            println!("{:6.2} {:?} sp {:7.1} meas {:7.1} phi {:6.3} zmp {:6.1} {:6.1} com {:6.1} {:6.1} m {:5.1} imu_roll {:5.3}",
                t.gait_time, t.phase.code(), t.setpoint*1e3, t.measured.unwrap_or(f64::NAN)*1e3, t.phi, z[0]*1e3, z[1]*1e3, com[0]*1e3, com[1]*1e3,
                true_margin(&sim).unwrap_or(f64::NAN)*1e3, sim.imu().roll);
        }
        k += 1;
    }
    Ok(())
}
