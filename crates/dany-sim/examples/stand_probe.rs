//! Prints a standing run's sensor forces (a probe while developing).
use dany_sim::*;
fn main() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    println!("t0 forces {:?}", sim.true_sensor_forces());
    let mut hold = HoldPose::new(sim.targets().to_vec());
    let t = std::time::Instant::now();
    let stats = sim.run(2.0, &mut hold, None).unwrap();
    println!("wall {:?} {:?}", t.elapsed(), stats);
    let f = sim.true_sensor_forces();
    let total: f64 = f.iter().sum();
    println!("forces {:?} total {} mg {}", f, total, 1.5 * 9.81);
    println!("q {:?}", sim.joint_positions());
    println!("tau {:?}", sim.joint_torques());
    println!("com {:?} zmp {:?}", sim.com(), sim.true_zmp());
    println!("base {:?}", sim.base_pose());
    println!(
        "margin {:?} lat {:?} fallen {}",
        sim.support_margin(),
        sim.lateral_total(),
        sim.fallen()
    );
}
