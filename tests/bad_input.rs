//! Bad input is an error that names the field and what is allowed, never a panic.

use rockcut::math::Vec2;
use rockcut::scene::ucs::{UcsParams, run_ucs};
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use rockcut::{Error, Material, SimConfig, Simulation};
use std::path::PathBuf;

const R: f64 = 0.4e-3;

fn basalt() -> Material {
    Material::load("idaho-basalt").unwrap()
}

/// Two touching bonded disks with the given material, radii, first position and settings.
fn pair(
    material: &Material,
    radii: [f64; 2],
    first: Vec2,
    config: SimConfig,
) -> rockcut::Result<Simulation> {
    Simulation::new(
        material,
        vec![first, Vec2::new(2.0 * R, 0.0)],
        radii.to_vec(),
        &[(0, 1)],
        vec![],
        config,
    )
}

/// `result` is `Error::InvalidInput` for `field`, and its message names the field and says
/// what is allowed.
fn assert_invalid<T>(result: rockcut::Result<T>, field: &str) {
    match result {
        Ok(_) => panic!("bad `{field}` was accepted"),
        Err(e) => {
            let message = e.to_string();
            println!("{field}: {message}");
            match &e {
                Error::InvalidInput {
                    field: f, allowed, ..
                } => {
                    assert_eq!(f, field, "wrong field named: {message}");
                    assert!(!allowed.is_empty(), "no allowed range: {message}");
                }
                other => panic!("expected InvalidInput for `{field}`, got {other:?}"),
            }
            assert!(
                message.contains(field),
                "message does not name `{field}`: {message}"
            );
            assert!(
                message.contains("allowed"),
                "message does not say what is allowed: {message}"
            );
        }
    }
}

fn assert_parse_error<T>(result: rockcut::Result<T>, what: &str) {
    match result {
        Err(e @ Error::Parse { .. }) => println!("{what}: {e}"),
        Err(other) => panic!("{what}: expected Error::Parse, got {other:?}"),
        Ok(_) => panic!("{what}: accepted"),
    }
}

fn temp_file(name: &str, contents: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rockcut-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path
}

fn remove(paths: &[PathBuf]) {
    for p in paths {
        let _ = std::fs::remove_file(p);
    }
}

#[test]
fn non_positive_radius_is_rejected() {
    let m = basalt();
    let origin = Vec2::zeros();
    assert_invalid(pair(&m, [-R, R], origin, SimConfig::default()), "radius[0]");
    assert_invalid(
        pair(&m, [0.0, R], origin, SimConfig::default()),
        "radius[0]",
    );
    assert_invalid(
        pair(&m, [R, f64::NAN], origin, SimConfig::default()),
        "radius[1]",
    );
    assert!(pair(&m, [R, R], origin, SimConfig::default()).is_ok());
}

#[test]
fn non_finite_position_is_rejected() {
    let m = basalt();
    let nan = Vec2::new(f64::NAN, 0.0);
    assert_invalid(pair(&m, [R, R], nan, SimConfig::default()), "position[0]");
    let inf = Vec2::new(0.0, f64::INFINITY);
    assert_invalid(pair(&m, [R, R], inf, SimConfig::default()), "position[0]");
}

#[test]
fn bad_material_values_are_rejected() {
    let origin = Vec2::zeros();
    let with = |edit: &dyn Fn(&mut Material)| {
        let mut m = basalt();
        edit(&mut m);
        m
    };
    let zero_modulus = with(&|m| m.contact_modulus_pa = 0.0);
    assert_invalid(zero_modulus.validate(), "contact_modulus_pa");
    assert_invalid(
        pair(&zero_modulus, [R, R], origin, SimConfig::default()),
        "contact_modulus_pa",
    );
    for porosity in [0.0, 1.0, 1.5, f64::NAN] {
        let m = with(&|m| m.porosity = porosity);
        assert_invalid(m.validate(), "porosity");
        assert_invalid(pair(&m, [R, R], origin, SimConfig::default()), "porosity");
        let shape = Shape::Rectangle {
            width_m: 0.01,
            height_m: 0.01,
        };
        assert_invalid(
            Specimen::generate(&m, &GenerationParams::new(shape, 1)),
            "porosity",
        );
    }
    let nan_density = with(&|m| m.density_kg_per_m3 = f64::NAN);
    assert_invalid(nan_density.validate(), "density_kg_per_m3");
    assert_invalid(
        pair(&nan_density, [R, R], origin, SimConfig::default()),
        "density_kg_per_m3",
    );
    let nan_friction = with(&|m| m.friction = f64::NAN);
    assert_invalid(nan_friction.validate(), "friction");
    assert_invalid(
        pair(&nan_friction, [R, R], origin, SimConfig::default()),
        "friction",
    );
    assert!(basalt().validate().is_ok());
}

#[test]
fn bad_settings_are_rejected() {
    let m = basalt();
    let origin = Vec2::zeros();
    let cases: [(&str, SimConfig); 7] = [
        (
            "damping",
            SimConfig {
                damping: 1.0,
                ..SimConfig::default()
            },
        ),
        (
            "damping",
            SimConfig {
                damping: -0.1,
                ..SimConfig::default()
            },
        ),
        (
            "safety_factor",
            SimConfig {
                safety_factor: 0.0,
                ..SimConfig::default()
            },
        ),
        (
            "safety_factor",
            SimConfig {
                safety_factor: 1.5,
                ..SimConfig::default()
            },
        ),
        (
            "threads",
            SimConfig {
                threads: 0,
                ..SimConfig::default()
            },
        ),
        (
            "timestep_s",
            SimConfig {
                timestep_s: Some(f64::NAN),
                ..SimConfig::default()
            },
        ),
        (
            "timestep_s",
            SimConfig {
                // Positive, but some 290 orders of magnitude below any disk's critical step.
                timestep_s: Some(1e-300),
                ..SimConfig::default()
            },
        ),
    ];
    for (field, config) in cases {
        assert_invalid(config.validate(), field);
        assert_invalid(pair(&m, [R, R], origin, config), field);
    }
}

#[test]
fn unknown_material_lists_the_built_in_ones() {
    match Material::load("granite-x") {
        Err(e @ Error::UnknownMaterial { .. }) => {
            let message = e.to_string();
            println!("{message}");
            assert!(message.contains("granite-x"), "{message}");
            assert!(message.contains("idaho-basalt"), "{message}");
        }
        Err(other) => panic!("expected UnknownMaterial, got {other:?}"),
        Ok(_) => panic!("`granite-x` is not a material"),
    }
}

#[test]
fn malformed_material_files_are_parse_errors() {
    let good = basalt().to_toml();
    assert!(Material::from_toml(&good).is_ok());
    assert_parse_error(
        Material::from_toml("name = \"x\"\ndensity = ["),
        "malformed TOML",
    );
    assert_parse_error(Material::from_toml("this is not toml"), "not TOML at all");
    let unknown_field = format!("{good}\ncolour = \"grey\"\n");
    assert_parse_error(
        Material::from_toml(&unknown_field),
        "TOML with an unknown field",
    );
    let missing = good
        .lines()
        .filter(|l| !l.starts_with("porosity"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_parse_error(Material::from_toml(&missing), "TOML without `porosity`");

    // The same through Material::load of a file, TOML and JSON.
    let toml_path = temp_file("bad.toml", &unknown_field);
    assert_parse_error(
        Material::load(toml_path.to_str().unwrap()),
        "material file (TOML)",
    );
    let json_path = temp_file("bad.json", "{\"name\": \"x\", \"density_kg_per_m3\": ");
    assert_parse_error(
        Material::load(json_path.to_str().unwrap()),
        "material file (JSON)",
    );
    remove(&[toml_path, json_path]);
}

#[test]
fn malformed_specimen_file_is_a_parse_error() {
    let garbage = temp_file(
        "garbage.json",
        "{\"format_version\": 1, \"positions\": [[0.0, ",
    );
    assert_parse_error(Specimen::load(&garbage), "garbage specimen JSON");
    let not_json = temp_file("not-json.json", "\u{0}\u{1}binary junk");
    assert_parse_error(Specimen::load(&not_json), "non-JSON specimen");
    let wrong_type = temp_file("wrong-type.json", "[1, 2, 3]");
    assert_parse_error(
        Specimen::load(&wrong_type),
        "specimen JSON of the wrong type",
    );
    remove(&[garbage, not_json, wrong_type]);
}

#[test]
fn specimen_smaller_than_six_largest_radii_is_rejected() {
    let m = basalt();
    let tiny = 5.0 * m.radius_max_m;
    let narrow = Shape::Rectangle {
        width_m: tiny,
        height_m: 0.01,
    };
    assert_invalid(
        Specimen::generate(&m, &GenerationParams::new(narrow, 1)),
        "width_m",
    );
    let low = Shape::Rectangle {
        width_m: 0.01,
        height_m: tiny,
    };
    assert_invalid(
        Specimen::generate(&m, &GenerationParams::new(low, 1)),
        "height_m",
    );
    let small_disk = Shape::Disk { diameter_m: tiny };
    assert_invalid(
        Specimen::generate(&m, &GenerationParams::new(small_disk, 1)),
        "diameter_m",
    );
    let nan_width = Shape::Rectangle {
        width_m: f64::NAN,
        height_m: 0.01,
    };
    assert_invalid(
        Specimen::generate(&m, &GenerationParams::new(nan_width, 1)),
        "width_m",
    );
}

#[test]
fn bad_ucs_parameters_are_rejected_before_running() {
    let m = basalt();
    // A specimen just above the minimum size: the parameters are checked before any step.
    let shape = Shape::Rectangle {
        width_m: 0.004,
        height_m: 0.004,
    };
    let specimen = Specimen::generate(&m, &GenerationParams::new(shape, 1)).unwrap();
    let nan_speed = UcsParams {
        platen_speed_m_per_s: f64::NAN,
        ..UcsParams::default()
    };
    assert_invalid(
        run_ucs(&m, &specimen, &nan_speed, &mut |_| {}),
        "platen_speed_m_per_s",
    );
    let bad_damping = UcsParams {
        sim: SimConfig {
            damping: 1.0,
            ..SimConfig::default()
        },
        ..UcsParams::default()
    };
    assert_invalid(run_ucs(&m, &specimen, &bad_damping, &mut |_| {}), "damping");
    // Settings that are each in range but would run for weeks, or hold the load near zero.
    let crawling = UcsParams {
        platen_speed_m_per_s: 1e-6,
        max_axial_strain: 0.5,
        ..UcsParams::default()
    };
    assert_invalid(
        run_ucs(&m, &specimen, &crawling, &mut |_| {}),
        "platen_speed_m_per_s",
    );
    let endless_ramp = UcsParams {
        ramp_steps: 100_000_000,
        ..UcsParams::default()
    };
    assert_invalid(
        run_ucs(&m, &specimen, &endless_ramp, &mut |_| {}),
        "ramp_steps",
    );
    for record_every_steps in [0, 100_000_000] {
        let rare_records = UcsParams {
            record_every_steps,
            ..UcsParams::default()
        };
        assert_invalid(
            run_ucs(&m, &specimen, &rare_records, &mut |_| {}),
            "record_every_steps",
        );
    }
    let disk = Specimen::generate(
        &m,
        &GenerationParams::new(Shape::Disk { diameter_m: 0.004 }, 1),
    )
    .unwrap();
    assert_invalid(
        run_ucs(&m, &disk, &UcsParams::default(), &mut |_| {}),
        "specimen.shape",
    );
}
