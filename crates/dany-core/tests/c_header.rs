//! The exported C header of the control surface compiles with `cc` and evaluates to
//! the same numbers as the Rust table (to f32 precision).

use dany_core::fuzzy::ControlSurface;
use std::process::Command;

#[test]
fn c_header_compiles_and_agrees() {
    let surface = ControlSurface::new(1.0, 21, 17, 1.0, 1.0).unwrap();
    let dir = std::env::temp_dir().join(format!("dany_c_header_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("dany_surface.h"),
        surface.to_c_header("dany_surface").unwrap(),
    )
    .unwrap();
    let points = [
        (0.3, 0.1),
        (-0.7, 0.45),
        (2.0, -0.2),
        (-0.05, -3.0),
        (0.999, 0.999),
    ];
    let mut main =
        String::from("#include <stdio.h>\n#include \"dany_surface.h\"\nint main(void) {\n");
    for (e, r) in points {
        main.push_str(&format!(
            "    printf(\"%.9g\\n\", (double)dany_surface_eval({e:?}f, {r:?}f));\n"
        ));
    }
    main.push_str("    return 0;\n}\n");
    std::fs::write(dir.join("main.c"), main).unwrap();
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    // `cc -c` on the header alone, as a microcontroller build would include it.
    let status = Command::new(&cc)
        .args([
            "-std=c99",
            "-Wall",
            "-Werror",
            "-c",
            "-x",
            "c",
            "dany_surface.h",
            "-o",
            "header.o",
        ])
        .current_dir(&dir)
        .status();
    let Ok(status) = status else {
        panic!("no C compiler `{cc}` found: install one (Debian: gcc) or set CC");
    };
    assert!(status.success(), "the header does not compile");
    let status = Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Werror", "main.c", "-o", "main"])
        .current_dir(&dir)
        .status()
        .unwrap();
    assert!(status.success(), "the test program does not compile");
    let out = Command::new(dir.join("main")).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    for ((e, r), line) in points.iter().zip(text.lines()) {
        let c: f64 = line.trim().parse().unwrap();
        let rust = surface.eval(*e, *r).unwrap();
        assert!((c - rust).abs() < 1e-5, "({e}, {r}): C {c} vs Rust {rust}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
