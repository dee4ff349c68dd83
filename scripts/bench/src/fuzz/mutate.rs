//! The mutations of a scene's TOML tree and the seeded stream that picks them.

use toml::Value;

/// splitmix64 stream.
pub(super) struct Rng(pub(super) u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub(super) fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    pub(super) fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Paths of the values of `v` that `keep` selects, in pre-order (a
/// table or array before what it holds).
fn paths(v: &Value, keep: fn(&Value) -> bool) -> Vec<Vec<Step>> {
    fn walk(v: &Value, keep: fn(&Value) -> bool, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
        if keep(v) {
            out.push(path.clone());
        }
        let children: Vec<(Step, &Value)> = match v {
            Value::Table(t) => t.iter().map(|(k, w)| (Step::Key(k.clone()), w)).collect(),
            Value::Array(a) => a
                .iter()
                .enumerate()
                .map(|(i, w)| (Step::Index(i), w))
                .collect(),
            _ => Vec::new(),
        };
        for (step, w) in children {
            path.push(step);
            walk(w, keep, path, out);
            path.pop();
        }
    }
    let mut out = Vec::new();
    walk(v, keep, &mut Vec::new(), &mut out);
    out
}

/// A number, string or boolean.
fn is_leaf(v: &Value) -> bool {
    !v.is_table() && !v.is_array()
}

/// One step of a path into a TOML tree.
#[derive(Debug, Clone)]
enum Step {
    Key(String),
    Index(usize),
}

fn show(path: &[Step]) -> String {
    let mut s = String::new();
    for p in path {
        match p {
            Step::Key(k) if s.is_empty() => s.push_str(k),
            Step::Key(k) => {
                s.push('.');
                s.push_str(k);
            }
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn at<'v>(v: &'v mut Value, path: &[Step]) -> Option<&'v mut Value> {
    let mut cur = v;
    for p in path {
        cur = match p {
            Step::Key(k) => cur.as_table_mut()?.get_mut(k)?,
            Step::Index(i) => cur.as_array_mut()?.get_mut(*i)?,
        };
    }
    Some(cur)
}

/// Applies one random mutation; returns what it did.
pub(super) fn mutate(scene: &mut Value, rng: &mut Rng) -> String {
    match rng.below(10) {
        0..=3 => number(scene, rng),
        4 => array_length(scene, rng),
        5 => retype(scene, rng),
        6 => key(scene, rng),
        7 => geometry(scene, rng),
        8 => tables(scene, rng),
        _ => enum_string(scene, rng),
    }
}

/// A number replaced by an edge value.
fn number(scene: &mut Value, rng: &mut Rng) -> String {
    let nums = paths(scene, |v| v.is_float() || v.is_integer());
    if nums.is_empty() {
        return "no number".into();
    }
    let path = &nums[rng.below(nums.len())];
    let Some(v) = at(scene, path) else {
        return "gone".into();
    };
    let x = match v {
        Value::Float(x) => *x,
        Value::Integer(i) => *i as f64,
        _ => 0.0,
    };
    let new = match rng.below(16) {
        0 => Value::Float(0.0),
        1 => Value::Float(-0.0),
        2 => Value::Float(-x),
        3 => Value::Float(f64::NAN),
        4 => Value::Float(if rng.below(2) == 0 {
            f64::INFINITY
        } else {
            f64::NEG_INFINITY
        }),
        5 => Value::Float(1e-300 * if rng.below(2) == 0 { 1.0 } else { -1.0 }),
        6 => Value::Float(1e300),
        7 => Value::Integer(0),
        8 => Value::Integer(-1),
        9 => Value::Integer([i64::MAX, 1 << 32, 1 << 31, 1_000_000][rng.below(4)]),
        10 => Value::Float(x * 2.0 + 1e-3),
        11 => Value::Float(x * (0.5 + rng.unit())),
        _ => {
            let k = rng.below(31) as i32 - 15;
            Value::Float(x * 10f64.powi(k))
        }
    };
    let shown = format!("{} = {new}", show(path));
    *v = new;
    shown
}

/// An array grown, shrunk or emptied.
fn array_length(scene: &mut Value, rng: &mut Rng) -> String {
    let arrays = paths(scene, Value::is_array);
    if arrays.is_empty() {
        return "no array".into();
    }
    let path = &arrays[rng.below(arrays.len())];
    let Some(Value::Array(a)) = at(scene, path) else {
        return "gone".into();
    };
    let what = match rng.below(4) {
        0 if !a.is_empty() => {
            let last = a[a.len() - 1].clone();
            a.push(last);
            "grown by one"
        }
        1 if !a.is_empty() => {
            a.pop();
            "shrunk by one"
        }
        2 => {
            a.clear();
            "emptied"
        }
        _ if !a.is_empty() => {
            let first = a[0].clone();
            for _ in 0..10 {
                a.push(first.clone());
            }
            "grown by ten"
        }
        _ => "left empty",
    };
    format!("{} {what}", show(path))
}

/// A leaf of another type.
fn retype(scene: &mut Value, rng: &mut Rng) -> String {
    let all = paths(scene, is_leaf);
    if all.is_empty() {
        return "no leaf".into();
    }
    let path = &all[rng.below(all.len())];
    let Some(v) = at(scene, path) else {
        return "gone".into();
    };
    let new = match rng.below(4) {
        0 => Value::String("x".into()),
        1 => Value::Boolean(true),
        2 => Value::Table(toml::Table::new()),
        _ => Value::Array(vec![v.clone(), v.clone()]),
    };
    let shown = format!("{} retyped to {}", show(path), new.type_str());
    *v = new;
    shown
}

/// A key removed, added or misspelt.
fn key(scene: &mut Value, rng: &mut Rng) -> String {
    let tables = paths(scene, Value::is_table);
    let path = &tables[rng.below(tables.len())];
    let Some(Value::Table(t)) = at(scene, path) else {
        return "gone".into();
    };
    let keys: Vec<String> = t.keys().cloned().collect();
    match rng.below(3) {
        0 if !keys.is_empty() => {
            let k = &keys[rng.below(keys.len())];
            t.remove(k);
            format!("{}.{k} removed", show(path))
        }
        1 if !keys.is_empty() => {
            let k = keys[rng.below(keys.len())].clone();
            if let Some(v) = t.remove(&k) {
                let mut m = k.clone();
                m.push('s');
                t.insert(m.clone(), v);
                return format!("{}.{k} misspelt {m}", show(path));
            }
            "gone".into()
        }
        _ => {
            t.insert("extra".into(), Value::Integer(1));
            format!("{}.extra added", show(path))
        }
    }
}

/// A shape moved, scaled, inverted or replaced by a reordered polygon.
fn geometry(scene: &mut Value, rng: &mut Rng) -> String {
    let mut shapes = Vec::new();
    for list in ["bodies", "rigid_bodies"] {
        if let Some(Value::Array(a)) = scene.get(list) {
            for i in 0..a.len() {
                shapes.push(vec![
                    Step::Key(list.into()),
                    Step::Index(i),
                    Step::Key("shape".into()),
                ]);
            }
        }
    }
    if shapes.is_empty() {
        return "no shape".into();
    }
    let path = &shapes[rng.below(shapes.len())];
    let Some(Value::Table(shape)) = at(scene, path) else {
        return "gone".into();
    };
    let scale = [1e-6, 0.1, 0.5, 2.0, 10.0, 1e6][rng.below(6)];
    let shift =
        [0.01, 0.5, 1.0, 10.0, 1e6][rng.below(5)] * if rng.below(2) == 0 { 1.0 } else { -1.0 };
    let axis = rng.below(2);
    let how = rng.below(4);
    let point = |p: &mut Value, f: &dyn Fn(f64, usize) -> f64| {
        if let Value::Array(xy) = p {
            for (k, c) in xy.iter_mut().enumerate() {
                if let Some(x) = c.as_float().or(c.as_integer().map(|i| i as f64)) {
                    *c = Value::Float(f(x, k));
                }
            }
        }
    };
    let apply = |shape: &mut toml::Table, f: &dyn Fn(f64, usize) -> f64| {
        for (_, kind) in shape.iter_mut() {
            if let Value::Table(t) = kind {
                for (k, v) in t.iter_mut() {
                    match k.as_str() {
                        "min" | "max" | "center" => point(v, f),
                        "points" => {
                            if let Value::Array(ps) = v {
                                for p in ps {
                                    point(p, f);
                                }
                            }
                        }
                        "radius" => {
                            if let Some(r) = v.as_float() {
                                *v = Value::Float(r * scale);
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
    };
    match how {
        0 => {
            apply(shape, &|x, k| if k == axis { x + shift } else { x });
            format!("{} moved by {shift} along axis {axis}", show(path))
        }
        1 => {
            apply(shape, &|x, _| x * scale);
            format!("{} scaled by {scale}", show(path))
        }
        2 => {
            if let Some(Value::Table(r)) = shape.get_mut("rectangle") {
                let min = r.remove("min");
                let max = r.remove("max");
                if let (Some(a), Some(b)) = (min, max) {
                    r.insert("min".into(), b);
                    r.insert("max".into(), a);
                }
            }
            format!("{} turned inside out", show(path))
        }
        _ => {
            let corners = shape.get("rectangle").and_then(|r| {
                Some((
                    r.get("min")?.as_array()?.clone(),
                    r.get("max")?.as_array()?.clone(),
                ))
            });
            let corner = |a: &[Value], k: usize| {
                a.get(k)
                    .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
            };
            let corners = corners.and_then(|(lo, hi)| {
                Some((
                    corner(&lo, 0)?,
                    corner(&lo, 1)?,
                    corner(&hi, 0)?,
                    corner(&hi, 1)?,
                ))
            });
            if let Some((x0, y0, x1, y1)) = corners {
                let mut pts = vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]];
                let order = rng.below(3);
                match order {
                    0 => pts.reverse(),
                    1 => pts.swap(1, 2),
                    _ => pts.push([0.5 * (x0 + x1), y1 + (y1 - y0) * rng.unit()]),
                }
                let arr = Value::Array(
                    pts.iter()
                        .map(|p| Value::Array(vec![Value::Float(p[0]), Value::Float(p[1])]))
                        .collect(),
                );
                let mut poly = toml::Table::new();
                poly.insert("points".into(), arr);
                shape.clear();
                shape.insert("polygon".into(), Value::Table(poly));
                format!("{} as a polygon (order {order})", show(path))
            } else {
                apply(shape, &|x, k| if k == axis { -x } else { x });
                format!("{} mirrored", show(path))
            }
        }
    }
}

/// A body, rigid body or material duplicated or removed.
fn tables(scene: &mut Value, rng: &mut Rng) -> String {
    let list = ["bodies", "rigid_bodies", "materials"][rng.below(3)];
    let Some(Value::Array(a)) = scene.get_mut(list) else {
        return format!("no {list}");
    };
    if a.is_empty() {
        return format!("{list} empty");
    }
    let i = rng.below(a.len());
    match rng.below(3) {
        0 => {
            a.remove(i);
            format!("{list}[{i}] removed")
        }
        1 => {
            let copy = a[i].clone();
            a.push(copy);
            format!("{list}[{i}] duplicated")
        }
        _ => {
            let mut copy = a[i].clone();
            if let Some(Value::String(n)) = copy.get_mut("name") {
                n.push_str("_copy");
            }
            a.push(copy);
            format!("{list}[{i}] copied under a new name")
        }
    }
}

/// An enum string changed.
fn enum_string(scene: &mut Value, rng: &mut Rng) -> String {
    let choices: [(&[&str], &[&str]); 5] = [
        (&["mode"], &["dynamic", "quasi-static", "static"]),
        (&["mesh", "element"], &["t3", "t6", "t10"]),
        (
            &["materials", "0", "model"],
            &["tresca", "mohr-coulomb", "drucker-prager", "cam-clay"],
        ),
        (
            &["rigid_bodies", "0", "interface"],
            &["smooth", "rough", "sticky"],
        ),
        (
            &["rigid_bodies", "0", "motion"],
            &["free", "prescribed", "fixed"],
        ),
    ];
    let (path, values) = choices[rng.below(choices.len())];
    let steps: Vec<Step> = path
        .iter()
        .map(|p| match p.parse::<usize>() {
            Ok(i) => Step::Index(i),
            Err(_) => Step::Key((*p).into()),
        })
        .collect();
    let value = values[rng.below(values.len())];
    let (parent, last) = steps.split_at(steps.len() - 1);
    match (at(scene, parent), &last[0]) {
        (Some(Value::Table(t)), Step::Key(k)) => {
            t.insert(k.clone(), Value::String(value.into()));
            format!("{} = \"{value}\"", show(&steps))
        }
        _ => format!("no {}", show(parent)),
    }
}
