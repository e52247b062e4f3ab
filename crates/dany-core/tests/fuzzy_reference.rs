//! The closed form [4.44], the four rules evaluated directly, and the general engine
//! against golden data from an independent library (pyfuzzylite 8.0.6, Takagi-Sugeno
//! engine with Minimum conjunction, BoundedSum aggregation, WeightedAverage), stored
//! in tests/data/fuzzy_pd_pyfuzzylite.json at the repository root.

use dany_core::fuzzy::{Engine, fuzzy_pd, fuzzy_pd_rules_direct};

#[test]
fn matches_pyfuzzylite_golden_data() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/fuzzy_pd_pyfuzzylite.json"
    );
    let text = std::fs::read_to_string(path).expect("golden data file");
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let cases = json["cases"].as_array().unwrap();
    assert!(cases.len() > 200);
    let mut worst: f64 = 0.0;
    for case in cases {
        let (l, e, r, u) = (
            case["L"].as_f64().unwrap(),
            case["E"].as_f64().unwrap(),
            case["R"].as_f64().unwrap(),
            case["u"].as_f64().unwrap(),
        );
        let mut engine = Engine::fuzzy_pd(l).unwrap();
        let mut out = [0.0];
        engine.evaluate(&[e, r], &mut out).unwrap();
        for got in [
            fuzzy_pd(e, r, l),
            fuzzy_pd_rules_direct(e, r, l).unwrap(),
            out[0],
        ] {
            worst = worst.max((got - u).abs());
            assert!((got - u).abs() < 1e-12, "L={l} E={e} R={r}: {got} vs {u}");
        }
    }
    eprintln!(
        "worst |dany - pyfuzzylite| = {worst:e} over {} cases",
        cases.len()
    );
}
