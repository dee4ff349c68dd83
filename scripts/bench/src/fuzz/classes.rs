//! The mutations of the fuzzer's defect classes: a soil body split into
//! layers, an extreme interface friction, the whole scene at another length
//! scale.

use super::mutate::Rng;
use toml::{Table, Value};

/// A number of a TOML tree as an `f64` (integers too).
fn float(v: &Value) -> Option<f64> {
    v.as_float().or(v.as_integer().map(|i| i as f64))
}

/// `v` (a number, or an array of numbers) times `f`, in place.
fn times(v: &mut Value, f: f64) {
    match v {
        Value::Array(a) => a.iter_mut().for_each(|w| times(w, f)),
        w => {
            if let Some(x) = float(w) {
                *w = Value::Float(x * f);
            }
        }
    }
}

/// The entry `key` of a table times `f`, when it is there.
fn scale_key(t: &mut Table, key: &str, f: f64) {
    if let Some(v) = t.get_mut(key) {
        times(v, f);
    }
}

/// The tables of the array `list` of the scene.
fn tables_of<'s>(scene: &'s mut Value, list: &str) -> Vec<&'s mut Table> {
    match scene.get_mut(list) {
        Some(Value::Array(a)) => a.iter_mut().filter_map(Value::as_table_mut).collect(),
        _ => Vec::new(),
    }
}

/// A shape's lengths (corners, vertices, centre, radius) times `f`.
fn scale_shape(shape: &mut Value, f: f64) {
    if let Value::Table(kinds) = shape {
        for (_, kind) in kinds.iter_mut() {
            if let Value::Table(t) = kind {
                for key in ["min", "max", "center", "radius", "points"] {
                    scale_key(t, key, f);
                }
            }
        }
    }
}

/// The rectangle `[x0, y0]`–`[x1, y1]` of a body, when its shape is one.
fn rectangle(body: &Table) -> Option<[f64; 4]> {
    let r = body.get("shape")?.get("rectangle")?;
    let corner = |k: &str| -> Option<[f64; 2]> {
        let a = r.get(k)?.as_array()?;
        Some([float(a.first()?)?, float(a.get(1)?)?])
    };
    let (lo, hi) = (corner("min")?, corner("max")?);
    (lo[0] < hi[0] && lo[1] < hi[1]).then_some([lo[0], lo[1], hi[0], hi[1]])
}

/// Sets the `y` of the rectangle corner `corner` of a body.
fn set_y(body: &mut Table, corner: &str, y: f64) {
    if let Some(Value::Array(a)) = body
        .get_mut("shape")
        .and_then(|s| s.get_mut("rectangle"))
        .and_then(|r| r.get_mut(corner))
    {
        if a.len() > 1 {
            a[1] = Value::Float(y);
        }
    }
}

/// A name of the array `list` not yet taken, from `stem`.
fn fresh_name(scene: &Value, list: &str, stem: &str) -> String {
    let taken = |n: &str| {
        scene.get(list).and_then(Value::as_array).is_some_and(|a| {
            a.iter()
                .any(|t| t.get("name").and_then(Value::as_str) == Some(n))
        })
    };
    (1..)
        .map(|k| format!("{stem}_layer{k}"))
        .find(|n| !taken(n))
        .unwrap_or_default()
}

/// A soil body with a rectangle shape split at a random height into two
/// bodies that share the edge: the new layer comes right after the body or
/// last (so either one owns the edge), above or below the cut, with the
/// body's material, another material of the scene, or a new variant of its
/// material (other cohesion, friction angle or model), and the body's
/// spacing or another.
pub(super) fn split_layer(scene: &mut Value, rng: &mut Rng) -> String {
    let bodies: Vec<(usize, [f64; 4])> = match scene.get("bodies").and_then(Value::as_array) {
        Some(a) => a
            .iter()
            .enumerate()
            .filter_map(|(i, b)| Some((i, rectangle(b.as_table()?)?)))
            .collect(),
        None => Vec::new(),
    };
    if bodies.is_empty() {
        return "no rectangular body to split".into();
    }
    let (i, [_, y0, _, y1]) = bodies[rng.below(bodies.len())];
    let y = y0 + (y1 - y0) * (0.05 + 0.9 * rng.unit());
    let Some(original) = scene
        .get("bodies")
        .and_then(|a| a.get(i))
        .and_then(Value::as_table)
        .cloned()
    else {
        return "gone".into();
    };
    let old_name = original
        .get("name")
        .and_then(Value::as_str)
        .unwrap_or("body");
    let mut layer = original.clone();
    layer.insert(
        "name".into(),
        Value::String(fresh_name(scene, "bodies", old_name)),
    );
    let new_above = rng.below(2) == 0;
    let mut lower = original.clone();
    let mut upper = layer;
    if !new_above {
        std::mem::swap(&mut lower, &mut upper);
    }
    set_y(&mut lower, "max", y);
    set_y(&mut upper, "min", y);
    let (kept, mut new) = if new_above {
        (lower, upper)
    } else {
        (upper, lower)
    };
    let mut what = format!(
        "bodies[{i}] split at y = {y} (new layer {})",
        if new_above { "above" } else { "below" }
    );
    match rng.below(4) {
        0 | 1 => {}
        2 => {
            let names: Vec<String> = scene
                .get("materials")
                .and_then(Value::as_array)
                .map(|a| {
                    a.iter()
                        .filter_map(|m| m.get("name")?.as_str().map(String::from))
                        .collect()
                })
                .unwrap_or_default();
            if !names.is_empty() {
                let m = names[rng.below(names.len())].clone();
                what.push_str(&format!(", material {m}"));
                new.insert("material".into(), Value::String(m));
            }
        }
        _ => {
            if let Some(m) = new_material(scene, &new, rng) {
                what.push_str(&format!(", new material {m}"));
                new.insert("material".into(), Value::String(m));
            }
        }
    }
    if rng.below(2) == 0 {
        let f = [0.5, 0.7, 1.4, 2.0][rng.below(4)];
        scale_key(&mut new, "spacing", f);
        what.push_str(&format!(", spacing × {f}"));
    }
    let at_end = rng.below(2) == 0;
    if let Some(Value::Array(a)) = scene.get_mut("bodies") {
        a[i] = Value::Table(kept);
        if at_end {
            a.push(Value::Table(new));
        } else {
            a.insert(i + 1, Value::Table(new));
        }
    }
    what.push_str(if at_end { ", last" } else { ", next" });
    what
}

/// A new material: the body's, with another cohesion, friction angle or
/// model; its name.
fn new_material(scene: &mut Value, body: &Table, rng: &mut Rng) -> Option<String> {
    let used = body.get("material")?.as_str()?.to_string();
    let mut m = scene
        .get("materials")?
        .as_array()?
        .iter()
        .find(|m| m.get("name").and_then(Value::as_str) == Some(used.as_str()))?
        .as_table()?
        .clone();
    let name = fresh_name(scene, "materials", &used);
    m.insert("name".into(), Value::String(name.clone()));
    match rng.below(3) {
        0 => scale_key(&mut m, "cohesion", [0.5, 2.0, 10.0][rng.below(3)]),
        1 => {
            let tresca = m.get("model").and_then(Value::as_str) == Some("tresca");
            if tresca {
                m.insert("model".into(), Value::String("mohr-coulomb".into()));
                m.insert("friction_angle".into(), Value::Float(25.0));
            } else {
                m.insert("model".into(), Value::String("tresca".into()));
                m.remove("friction_angle");
                m.remove("dilation_angle");
                m.remove("dilatancy_strain");
                if float(m.get("cohesion")?)? == 0.0 {
                    m.insert("cohesion".into(), Value::Float(1.0));
                }
            }
        }
        _ => {
            if m.get("model").and_then(Value::as_str) != Some("tresca") {
                let phi = [5.0, 15.0, 30.0, 40.0][rng.below(4)];
                m.insert("friction_angle".into(), Value::Float(phi));
                m.remove("dilation_angle");
            }
        }
    }
    if let Some(Value::Array(a)) = scene.get_mut("materials") {
        a.push(Value::Table(m));
    }
    Some(name)
}

/// Whether a rigid body moves: a velocity other than zero, a velocity
/// table or free motion (a footing, a pipe, a penetrator, not a wall).
pub(super) fn moves(body: &Value) -> bool {
    let v = body
        .get("velocity")
        .and_then(Value::as_array)
        .is_some_and(|a| a.iter().any(|c| float(c).is_some_and(|x| x != 0.0)));
    v || body.get("velocity_table").is_some()
        || body.get("motion").and_then(Value::as_str) == Some("free")
}

/// Friction coefficients at the edges: none, the smallest magnitude a
/// scene may hold, tiny, one, where friction must act as rough, the
/// largest of the class.
const FRICTION_EDGES: [f64; 7] = [0.0, 1e-30, 1e-15, 1e-6, 1.0, 1e7, 1e15];

/// The interface of the moving rigid bodies (a third of the time: of every
/// rigid body) set to Coulomb friction with μ an edge value or
/// log-uniform in 1e-15 … 1e15.
pub(super) fn friction(scene: &mut Value, rng: &mut Rng) -> String {
    let mu = if rng.below(4) == 0 {
        FRICTION_EDGES[rng.below(FRICTION_EDGES.len())]
    } else {
        10f64.powf(-15.0 + 30.0 * rng.unit())
    };
    let all = rng.below(3) == 0;
    let mut named = Vec::new();
    for b in tables_of(scene, "rigid_bodies") {
        if all || moves(&Value::Table(b.clone())) {
            let mut f = Table::new();
            f.insert("friction".into(), Value::Float(mu));
            b.insert("interface".into(), Value::Table(f));
            named.push(
                b.get("name")
                    .and_then(Value::as_str)
                    .unwrap_or("?")
                    .to_string(),
            );
        }
    }
    format!("interface {{ friction = {mu:e} }} on {}", named.join(", "))
}

/// The scene at length scale `10^k`, k in −18 … 18: every length
/// (coordinates, radii, spacings, `adapt.h_min`), velocity and gravity
/// (m/s², time unchanged) times `10^k`; half of the time with cohesion,
/// masses, forces, moments and inertias unchanged (the stresses of the
/// soil stay, its weight and inertia do not), half of the time scaled so
/// that the scene is similar at constant density and time (cohesion ×
/// s², mass per thickness × s², force per thickness × s³, moment and
/// rotational inertia × s⁴).
pub(super) fn scale(scene: &mut Value, rng: &mut Rng) -> String {
    let k = rng.below(37) as i32 - 18;
    let similar = rng.below(2) == 0;
    scale_by(scene, k, similar);
    if similar {
        format!("lengths × 1e{k}, similar (cohesion × 1e{})", 2 * k)
    } else {
        format!("lengths × 1e{k}, cohesion unchanged")
    }
}

/// The scene at length scale `10^k` ([`scale`]), similar or with the
/// cohesion unchanged.
pub(super) fn scale_by(scene: &mut Value, k: i32, similar: bool) {
    let s = 10f64.powi(k);
    if let Some(t) = scene.as_table_mut() {
        scale_key(t, "gravity", s);
    }
    if let Some(Value::Table(a)) = scene.get_mut("adapt") {
        scale_key(a, "h_min", s);
    }
    for b in tables_of(scene, "bodies") {
        for key in ["spacing", "velocity"] {
            scale_key(b, key, s);
        }
        if let Some(shape) = b.get_mut("shape") {
            scale_shape(shape, s);
        }
        if let Some(Value::Array(zones)) = b.get_mut("refine") {
            for z in zones.iter_mut().filter_map(Value::as_table_mut) {
                for key in ["center", "radius", "spacing"] {
                    scale_key(z, key, s);
                }
            }
        }
    }
    for r in tables_of(scene, "rigid_bodies") {
        scale_key(r, "velocity", s);
        if let Some(shape) = r.get_mut("shape") {
            scale_shape(shape, s);
        }
        if let Some(Value::Array(rows)) = r.get_mut("velocity_table") {
            for row in rows.iter_mut().filter_map(Value::as_array_mut) {
                for c in row.iter_mut().skip(1) {
                    times(c, s);
                }
            }
        }
        if similar {
            scale_key(r, "mass", s * s);
            scale_key(r, "force", s * s * s);
            scale_key(r, "moment", s.powi(4));
            scale_key(r, "inertia", s.powi(4));
        }
    }
    if similar {
        for m in tables_of(scene, "materials") {
            scale_key(m, "cohesion", s * s);
        }
    }
}
