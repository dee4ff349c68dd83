//! Scene files: every shipped scene loads and validates; every bad scene in
//! `tests/bad_scenes/` fails with an error naming its file, its key and the
//! offending line.

use pfem::config::SceneError;

use pfem::scene::Scene;
use std::path::{Path, PathBuf};

/// The `*.toml` files of a directory under the crate root, sorted (empty if absent).
fn scenes_in(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// Loads a scene file that must be invalid, returning its error.
fn load_err(path: &Path) -> SceneError {
    match Scene::load(path) {
        Ok(_) => panic!("{} loaded, but it should fail", path.display()),
        Err(e) => e,
    }
}

/// Bad scene → the key its error must name.
const BAD: &[(&str, &str)] = &[
    ("jitter_zero", "mesh.jitter"),
    ("soil_velocity_quasi_static", "bodies[0].velocity"),
    ("column_report_quasi_static", "report.granular_column"),
    ("penetration_pulled_away", "report.penetration"),
    ("free_inside_fixed", "rigid_bodies[0].shape"),
    ("free_zero_mass", "rigid_bodies[0].mass"),
    ("free_no_mass", "rigid_bodies[0].motion"),
    ("free_quasi_static", "rigid_bodies[0].motion"),
    ("free_overlapping_soil", "rigid_bodies[0].shape"),
    (
        "velocity_table_unordered",
        "rigid_bodies[0].velocity_table[2]",
    ),
    ("velocity_and_table", "rigid_bodies[0].velocity"),
    ("prescribed_with_mass", "rigid_bodies[0].mass"),
    ("missing_key", "materials[0].cohesion"),
    ("unknown_key", "materials[0].dilatancy"),
    ("negative_cohesion", "materials[0].cohesion"),
    ("friction_90", "materials[0].friction_angle"),
    ("spacing_zero", "bodies[0].spacing"),
    ("empty_body", "bodies[0].spacing"),
    ("rigid_touching_no_soil", "rigid_bodies[0].shape"),
    ("rigid_overlapping_soil", "rigid_bodies[0].shape"),
    ("not_toml", "materials[0].cohesion"),
    ("unknown_material", "bodies[0].material"),
    ("tresca_with_friction", "materials[0].friction_angle"),
    ("dt_negative", "time.dt"),
    ("steps_zero", "time.steps"),
    ("stop_at_rest_above_one", "time.stop_at_rest"),
    ("stop_at_rest_quasi_static", "time.stop_at_rest"),
    ("wrong_type", "time.steps"),
    ("missing_section", "time"),
    ("alpha_out_of_range", "mesh.alpha"),
    ("tolerance_zero", "solver.tolerance"),
    ("every_zero", "output.every"),
    ("unknown_interface", "rigid_bodies[0].interface"),
    ("degenerate_rectangle", "bodies[0].shape.rectangle.max"),
    ("circle_soil", "bodies[0].shape.circle"),
    (
        "self_intersecting_polygon",
        "bodies[0].shape.polygon.points",
    ),
    ("collinear_polygon", "bodies[0].shape.polygon.points"),
    ("refine_coarser", "bodies[0].refine[0].spacing"),
    ("dynamic_no_density", "materials[0].density"),
    ("dilation_above_friction", "materials[0].dilation_angle"),
    ("dilatancy_strain_davis", "materials[0].dilatancy_strain"),
    ("duplicate_name", "rigid_bodies[0].name"),
    ("bearing_capacity_unknown", "report.bearing_capacity"),
    ("bearing_capacity_fixed", "report.bearing_capacity"),
    ("friction_negative", "rigid_bodies[0].interface.friction"),
    ("gravity_three_components", "gravity"),
    ("rectangle_min_three", "bodies[0].shape.rectangle.min"),
    (
        "velocity_table_four_columns",
        "rigid_bodies[0].velocity_table[0]",
    ),
    ("name_leaves_out", "name"),
    ("rigid_name_comma", "rigid_bodies[0].name"),
    ("bearing_capacity_cohesionless", "report.bearing_capacity"),
    ("velocity_table_all_zero", "report.bearing_capacity"),
    ("spacing_lattice_unbounded", "bodies[0].spacing"),
    ("spacing_below_resolution", "bodies[0].spacing"),
    ("sliver_polygon", "bodies[0].spacing"),
    ("memory_budget", "bodies[0].spacing"),
    ("rigid_circle_huge", "rigid_bodies[0].shape.circle.radius"),
    (
        "rigid_circle_overflow",
        "rigid_bodies[0].shape.circle.center[1]",
    ),
    ("output_too_large", "output.every"),
    ("max_iter_huge", "solver.max_iter"),
    ("memory_limit_negative", "limits.memory_gib"),
    ("quasi_static_unsupported", "bodies[0].shape"),
    ("bodies_overlapping", "bodies[1].shape"),
    ("bodies_coincident", "bodies[1].shape"),
    ("cohesion_tiny_negative", "materials[0].cohesion"),
    ("cohesion_overflow", "materials[0].cohesion"),
    ("interface_two_keys", "rigid_bodies[0].interface"),
    ("shape_extra_key", "bodies[0].shape"),
    ("threads_zero", "solver.threads"),
    ("disk_limit_zero", "limits.disk_gib"),
    ("velocity_nan", "bodies[0].velocity"),
    ("polygon_too_many_points", "bodies[0].shape.polygon.points"),
    ("moment_nan", "rigid_bodies[0].moment"),
    ("adapt_dynamic", "adapt"),
    ("adapt_marking_unknown", "adapt.marking"),
    ("adapt_h_min_below_travel", "adapt.h_min"),
    ("axisymmetric_soil_across_axis", "bodies[0].shape"),
    ("axisymmetric_radial_velocity", "rigid_bodies[0].velocity"),
    ("axisymmetric_gravity_off_axis", "gravity"),
    ("axisymmetric_free_radial_force", "rigid_bodies[0].force"),
    ("pressure_passes_zero", "solver.pressure_passes"),
];

#[test]
fn shipped_and_test_scenes_load_and_validate() {
    let configs = scenes_in("configs");
    let tests = scenes_in("tests/scenes");
    assert!(!configs.is_empty(), "no scene in configs/");
    assert!(
        tests.iter().any(|p| p.ends_with("footing_small.toml")),
        "tests/scenes/footing_small.toml is missing"
    );
    for path in configs.iter().chain(&tests) {
        if let Err(e) = Scene::load(path) {
            panic!("{e}");
        }
    }
}

#[test]
fn every_bad_scene_is_listed_and_fails_at_its_key() {
    let files = scenes_in("tests/bad_scenes");
    let stems: Vec<&str> = files
        .iter()
        .map(|p| p.file_stem().and_then(|s| s.to_str()).unwrap_or(""))
        .collect();
    for (name, _) in BAD {
        assert!(
            stems.contains(name),
            "BAD lists {name}, but tests/bad_scenes/{name}.toml is missing"
        );
    }
    for path in &files {
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        let Some((_, key)) = BAD.iter().find(|(name, _)| *name == stem) else {
            panic!("{} has no expected key in BAD", path.display());
        };
        let e = load_err(path);
        let shown = e.to_string();
        let file_name = format!("{stem}.toml");
        assert_eq!(e.key, *key, "{shown}");
        assert!(shown.contains(&file_name), "no file name in:\n{shown}");
        assert!(shown.contains(key), "no key {key} in:\n{shown}");
        assert!(e.line.is_some(), "no line in:\n{shown}");
        assert!(!e.fix.is_empty() && shown.contains("fix: "), "{shown}");
    }
}

#[test]
fn display_quotes_the_offending_line_with_a_caret() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenes/negative_cohesion.toml");
    let e = load_err(&path);
    let shown = e.to_string();
    let line = e.line.expect("located");
    assert!(
        shown.contains(&format!("negative_cohesion.toml:{line}:1")),
        "{shown}"
    );
    assert!(
        shown.contains(&format!("{line} | cohesion = -1.0")),
        "{shown}"
    );
    assert!(shown.contains(" | ^^^^^^^^\n"), "{shown}");
    assert!(shown.contains("fix: use a cohesion ≥ 0"), "{shown}");
    let text = std::fs::read_to_string(&path).expect("readable");
    assert_eq!(text.lines().nth(line - 1), Some("cohesion = -1.0"));
}

#[test]
fn parse_errors_point_at_the_value_or_key() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenes/wrong_type.toml");
    let shown = load_err(&path).to_string();
    assert!(shown.contains("steps = \"five\""), "{shown}");
    assert!(shown.contains("^^^^^^"), "{shown}");
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_scenes/unknown_interface.toml");
    let e = load_err(&path);
    assert!(e.fix.contains("`smooth`"), "{e}");
}

#[test]
fn unreadable_file_is_an_error_not_a_panic() {
    let e = load_err(Path::new("tests/no_such_scene.toml"));
    assert!(e.to_string().contains("no_such_scene.toml"));
}

#[test]
fn garbage_text_is_an_error_not_a_panic() {
    for text in [
        "",
        "{ \"name\": 1 }",
        "[[bodies]]\nshape = 3",
        "name = \"x\"\nmode = 1\n\u{0}",
        "[a\n",
        "é = [1,",
    ] {
        let r = Scene::from_toml(text, Path::new("garbage.toml"));
        let e = r.expect_err("garbage must not load");
        assert!(e.to_string().contains("garbage.toml"));
    }
}

/// The valid footing scene's text.
fn footing() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/footing_small.toml");
    std::fs::read_to_string(path).expect("footing_small.toml is readable")
}

/// The key of the first error of the footing scene with `from` replaced by `to`.
fn key_after(from: &str, to: &str) -> String {
    let text = footing();
    assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once");
    let text = text.replace(from, to);
    match Scene::from_toml(&text, Path::new("edited.toml")) {
        Ok(_) => panic!("replacing `{from}` by `{to}` still validates"),
        Err(e) => {
            assert!(e.line.is_some(), "{e}");
            e.key
        }
    }
}

#[test]
fn inline_faults_name_their_keys() {
    let rigid = "shape = { rectangle = { min = [-0.5, 0.0], max = [0.5, 0.1] } }";
    let soil = "shape = { rectangle = { min = [-3.0, -3.0], max = [3.0, 0.0] } }";
    let cases: &[(&str, &str, &str)] = &[
        ("mode = \"quasi-static\"", "mode = \"quasi-static\"\ngravity = [0.0, nan]", "gravity"),
        ("alpha = 1.3", "alpha = 1.3\njitter = 0.5", "mesh.jitter"),
        ("alpha = 1.3", "alpha = 1.3\nalpha_keep = 1.2", "mesh.alpha_keep"),
        ("tolerance = 1e-8", "tolerance = 0.1", "solver.tolerance"),
        ("tolerance = 1e-8", "max_iter = 0", "solver.max_iter"),
        ("dt = 0.01", "dt = inf", "time.dt"),
        ("spacing = 0.25", "spacing = nan", "bodies[0].spacing"),
        ("spacing = 0.25", "spacing = 0.0001", "bodies[0].spacing"),
        ("cohesion = 1.0", "cohesion = 1.0\ndensity = -1.0", "materials[0].density"),
        ("cohesion = 1.0", "cohesion = 1.0\nfriction_angle = -1.0", "materials[0].friction_angle"),
        ("interface = \"smooth\"", "interface = { adhesion = 1.5 }", "rigid_bodies[0].interface.adhesion"),
        ("velocity = [0.0, -1.0]", "velocity = [0.0, inf]", "rigid_bodies[0].velocity"),
        (
            "spacing = 0.25\n",
            "spacing = 0.25\nrefine = [{ center = [0.0, 0.0], spacing = 0.1, grading = 0.0 }]\n",
            "bodies[0].refine[0].grading",
        ),
        (
            "spacing = 0.25\n",
            "spacing = 0.25\nrefine = [{ center = [0.0, 0.0], radius = -1.0, spacing = 0.1 }]\n",
            "bodies[0].refine[0].radius",
        ),
        ("alpha = 1.3", "alpha = 1.3\nfill = \"random\"", "mesh.fill"),
        (soil, "shape = { polygon = { points = [[-3.0, 0.0], [3.0, 0.0]] } }", "bodies[0].shape.polygon.points"),
        (
            soil,
            "shape = { polygon = { points = [[-3.0, 0.0], [-3.0, -3.0], [3.0, -3.0], [3.0, 0.0], [-3.0, 0.0]] } }",
            "bodies[0].shape.polygon.points",
        ),
        (rigid, "shape = { circle = { center = [0.0, 1.0], radius = 0.0 } }", "rigid_bodies[0].shape.circle.radius"),
        (rigid, "shape = { circle = { center = [0.0, 1.0], radius = 0.5 } }", "rigid_bodies[0].shape"),
        (rigid, "shape = { circle = { center = [0.0, 0.4], radius = 0.5 } }", "rigid_bodies[0].shape"),
        ("cohesion = 1.0\n", "cohesion = 1.0\n\n[[materials]]\nname = \"clay\"\nmodel = \"tresca\"\ncohesion = 2.0\n", "materials[1].name"),
    ];
    for (from, to, key) in cases {
        assert_eq!(key_after(from, to), *key, "replacing `{from}` by `{to}`");
    }
}

#[test]
fn the_random_fill_refuses_refine_zones() {
    let text = footing()
        .replace("alpha = 1.3", "alpha = 1.3\nfill = \"poisson\"\nseed = 3")
        .replace(
            "spacing = 0.25\n",
            "spacing = 0.25\nrefine = [{ center = [0.0, 0.0], radius = 0.5, spacing = 0.1 }]\n",
        );
    match Scene::from_toml(&text, Path::new("random.toml")) {
        Ok(_) => panic!("a random fill with refine zones validates"),
        Err(e) => {
            assert_eq!(e.key, "bodies[0].refine");
            assert!(e.line.is_some(), "{e}");
            let shown = e.to_string();
            assert!(shown.contains("random.toml"), "{shown}");
            assert!(shown.contains("mesh.fill"), "{shown}");
        }
    }
    // Without the zones it is a valid scene.
    let text = footing().replace("alpha = 1.3", "alpha = 1.3\nfill = \"poisson\"\nseed = 3");
    if let Err(e) = Scene::from_toml(&text, Path::new("random.toml")) {
        panic!("{e}");
    }
}

#[test]
fn a_circle_footing_resting_on_the_soil_is_valid() {
    let rigid = "shape = { rectangle = { min = [-0.5, 0.0], max = [0.5, 0.1] } }";
    assert_eq!(
        footing().matches(rigid).count(),
        1,
        "`{rigid}` must occur once"
    );
    let text = footing().replace(
        rigid,
        "shape = { circle = { center = [0.0, 0.5], radius = 0.5 } }",
    );
    if let Err(e) = Scene::from_toml(&text, Path::new("circle.toml")) {
        panic!("{e}");
    }
    // A footing within one spacing of the surface touches the soil.
    let text = footing().replace(
        rigid,
        "shape = { rectangle = { min = [-0.5, 0.2], max = [0.5, 0.3] } }",
    );
    assert!(Scene::from_toml(&text, Path::new("near.toml")).is_ok());
}

#[test]
fn a_scene_without_bodies_is_rejected() {
    let text = footing();
    let start = text.find("[[bodies]]").expect("has bodies");
    let end = text.find("[[rigid_bodies]]").expect("has rigid bodies");
    let text = format!("{}bodies = []\n{}", &text[..start], &text[end..]);
    let text = text.replacen("bodies = []\n", "", 1);
    let text = text.replacen(
        "name = \"footing-small\"",
        "name = \"footing-small\"\nbodies = []",
        1,
    );
    let e = Scene::from_toml(&text, Path::new("nobody.toml")).expect_err("no bodies");
    assert!(
        e.key == "bodies" || e.key.starts_with("rigid_bodies[0]"),
        "{e}"
    );
    let all = Scene::parse(&text, Path::new("nobody.toml"))
        .expect("parses")
        .check(Path::new("nobody.toml"), &text);
    assert!(all.iter().any(|e| e.key == "bodies"));
}

/// splitmix64, for deterministic mutations.
fn mix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[test]
fn mutated_scenes_never_panic() {
    let base: Vec<char> = footing().chars().collect();
    let junk = [
        '=', '[', ']', '{', '"', '\n', '\r', '-', '0', '9', '.', 'é', ' ', '#', ',',
    ];
    for k in 0..2000u64 {
        let mut t = base.clone();
        for m in 0..(1 + k % 3) {
            let h = mix(k * 7 + m);
            let at = (h % t.len() as u64) as usize;
            match (h >> 32) % 3 {
                0 => {
                    t.remove(at);
                }
                1 => t[at] = junk[((h >> 40) % junk.len() as u64) as usize],
                _ => t.insert(at, junk[((h >> 48) % junk.len() as u64) as usize]),
            }
        }
        let text: String = t.into_iter().collect();
        if let Err(e) = Scene::from_toml(&text, Path::new("mutant.toml")) {
            let shown = e.to_string();
            assert!(
                shown.contains("mutant.toml") && shown.contains("fix: "),
                "{shown}"
            );
        }
    }
    let crlf = footing()
        .replace('\n', "\r\n")
        .replace("cohesion = 1.0", "cohesion = x");
    let e = Scene::from_toml(&crlf, Path::new("crlf.toml")).expect_err("bad value");
    assert!(e.to_string().contains("| cohesion = x\n"), "{e}");
}
