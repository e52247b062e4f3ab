//! Bad input: model files and simulation parameters give errors that say where, never a
//! panic; numerical blow-up stops with an error.

use dany_sim::model::{DANY_WALKER_URDF, Robot};
use dany_sim::{Error, HoldPose, Push, SimConfig, Simulation};

fn model_error(text: &str) -> (String, String, String) {
    match Robot::from_urdf_str(text, "test.urdf") {
        Err(Error::Model {
            file,
            element,
            message,
        }) => (file, element, message),
        other => panic!("expected a model error, got {other:?}"),
    }
}

#[test]
fn malformed_xml_names_the_file() {
    let (file, element, message) = model_error("<robot name=\"x\"><link></robot>");
    assert_eq!(file, "test.urdf");
    assert_eq!(element, "XML");
    assert!(message.contains("malformed"), "{message}");
}

#[test]
fn a_link_with_two_parents_is_not_a_tree() {
    let bad = DANY_WALKER_URDF.replacen(
        "<child link=\"left_hip_roll_link\"/>",
        "<child link=\"left_thigh\"/>",
        1,
    );
    let (_, element, message) = model_error(&bad);
    assert!(message.contains("not a tree"), "{element}: {message}");
}

#[test]
fn a_cycle_is_not_a_tree() {
    // The pelvis becomes a child of the left foot: no root is left.
    let bad = DANY_WALKER_URDF.replacen(
        "<robot name=\"dany_walker\" xmlns:dany=\"https://example.invalid/dany/urdf\">",
        "<robot name=\"dany_walker\" xmlns:dany=\"https://example.invalid/dany/urdf\"><joint name=\"loop\" type=\"fixed\"><parent link=\"left_foot\"/><child link=\"pelvis\"/></joint>",
        1,
    );
    let (_, _, message) = model_error(&bad);
    assert!(message.contains("not a tree"), "{message}");
}

#[test]
fn zero_or_negative_mass_names_the_link() {
    for m in ["0", "-0.1"] {
        let bad = DANY_WALKER_URDF.replacen(
            "<mass value=\"0.15\"/>",
            &format!("<mass value=\"{m}\"/>"),
            1,
        );
        let (_, element, message) = model_error(&bad);
        assert_eq!(element, "link \"left_thigh\"");
        assert!(message.contains("mass"), "{message}");
    }
}

#[test]
fn missing_sensors_are_reported_per_foot() {
    let bad = DANY_WALKER_URDF
        .replacen(
            "<dany:sensor name=\"right_heel\"",
            "<!-- <dany:sensor name=\"right_heel\"",
            1,
        )
        .replacen(
            "radius=\"0.004\"/>\n  <dany:sensor name=\"right_toe_out\"",
            "radius=\"0.004\"/> -->\n  <dany:sensor name=\"right_toe_out\"",
            1,
        );
    let (_, element, message) = model_error(&bad);
    assert_eq!(element, "link \"right_foot\"");
    assert!(message.contains("missing sensors"), "{message}");
    let none: String = DANY_WALKER_URDF
        .lines()
        .filter(|l| !l.contains("<dany:sensor"))
        .collect::<Vec<_>>()
        .join("\n");
    let (_, _, message) = model_error(&none);
    assert!(message.contains("missing sensors"), "{message}");
}

#[test]
fn unknown_joint_names_are_errors() {
    let bad = DANY_WALKER_URDF.replacen(
        "<dany:home joint=\"left_knee\"",
        "<dany:home joint=\"left_kne\"",
        1,
    );
    let (_, element, message) = model_error(&bad);
    assert!(
        element.contains("left_kne") && message.contains("unknown joint"),
        "{element}: {message}"
    );
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    match sim.set_target("left_elbow", 0.1) {
        Err(Error::Unknown { kind, name, known }) => {
            assert_eq!((kind, name.as_str()), ("joint", "left_elbow"));
            assert!(known.contains("left_knee"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn reading_a_missing_file_names_it() {
    match Robot::from_file("/nonexistent/robot.urdf") {
        Err(Error::Io { path, .. }) => assert_eq!(path, "/nonexistent/robot.urdf"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_simulation_parameters_are_rejected() {
    for dt in [0.0, -1e-3, f64::NAN, 0.1] {
        assert!(
            Simulation::dany_walker(SimConfig {
                dt,
                ..SimConfig::default()
            })
            .is_err(),
            "dt {dt}"
        );
    }
    let e = Simulation::dany_walker(SimConfig {
        control_period: 0.0105,
        ..SimConfig::default()
    })
    .err()
    .unwrap();
    assert!(e.to_string().contains("control_period"), "{e}");
    assert!(
        Simulation::dany_walker(SimConfig {
            control_period: 0.0,
            ..SimConfig::default()
        })
        .is_err()
    );
    assert!(
        Simulation::dany_walker(SimConfig {
            control_period: 0.002,
            dt: 5e-4,
            ..SimConfig::default()
        })
        .is_ok()
    );
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    assert!(sim.set_targets(&[f64::NAN; 10]).is_err());
    assert!(sim.set_targets(&[0.0; 9]).is_err());
    assert!(sim.set_target("left_knee", f64::INFINITY).is_err());
    let mut hold = HoldPose::new(vec![0.0; 10]);
    assert!(sim.run(-1.0, &mut hold, None).is_err());
}

#[test]
fn a_controller_writing_nan_is_an_error() {
    struct Bad;
    impl dany_sim::Controller for Bad {
        fn tick(&mut self, _: &dany_sim::ControlInput<'_>, t: &mut [f64]) -> dany_sim::Result<()> {
            t[3] = f64::NAN;
            Ok(())
        }
    }
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    assert!(sim.run(0.05, &mut Bad, None).is_err());
}

#[test]
fn numerical_blow_up_stops_with_an_error_saying_when_and_where() {
    let mut sim = Simulation::dany_walker(SimConfig {
        stop_on_fall: false,
        ..SimConfig::default()
    })
    .unwrap();
    let foot = sim.robot().link_index("left_foot").unwrap();
    sim.add_push(Push {
        link: foot,
        point: [0.0; 3],
        force: [0.0, 0.0, 1e12],
        start: 0.01,
        duration: 1.0,
    })
    .unwrap();
    let mut hold = HoldPose::new(sim.targets().to_vec());
    match sim.run(0.5, &mut hold, None) {
        Err(Error::Unstable { time, location, .. }) => {
            assert!(time > 0.0 && time < 0.5);
            assert!(!location.is_empty());
        }
        other => panic!("expected a blow-up error, got {other:?}"),
    }
    // Nothing non-finite was logged before the error.
    for name in ["base_z", "q/left_knee", "force/left_heel"] {
        assert!(
            sim.log()
                .column(name)
                .unwrap()
                .iter()
                .all(|v| v.is_finite()),
            "{name}"
        );
    }
}

/// Regression: a huge or infinite duration made the loop reserve ~10^311 log rows (a
/// capacity-overflow panic); durations beyond MAX_RUN_STEPS physics steps are a range
/// error naming `duration`, and nothing was simulated.
#[test]
fn an_endless_run_is_a_range_error() {
    let mut sim = Simulation::dany_walker(SimConfig::default()).unwrap();
    let mut hold = HoldPose::new(vec![0.0; 10]);
    let too_long = (dany_sim::run::MAX_RUN_STEPS as f64 + 10.0) * sim.config().dt;
    for d in [f64::INFINITY, f64::NAN, 1e308, too_long] {
        match sim.run(d, &mut hold, None) {
            Err(Error::Core(dany_core::Error::OutOfRange { parameter, .. }))
            | Err(Error::Core(dany_core::Error::NotFinite { parameter, .. })) => {
                assert_eq!(parameter, "duration")
            }
            other => panic!("duration {d}: {other:?}"),
        }
    }
    assert_eq!(sim.steps(), 0);
}
