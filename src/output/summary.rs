//! `summary.json`: the scene's headline numbers.

use super::{write_bytes_atomic, OutputError};
use std::path::Path;

/// Writes `value` to `path` as pretty-printed JSON with a trailing newline,
/// atomically.
///
/// Object keys come out in the order `serde_json` keeps them: sorted, unless
/// the `preserve_order` feature is enabled somewhere in the build, in which
/// case insertion order. Either way the output is deterministic.
///
/// # Errors
/// [`OutputError::Json`] if serialisation fails; [`OutputError::Io`] on I/O
/// failure.
pub fn write_json_atomic(path: &Path, value: &serde_json::Value) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|source| OutputError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    text.push('\n');
    write_bytes_atomic(path, text.as_bytes())
}

/// Turns every `-0.0` in `v` into `0.0`, for a report: a quantity that is
/// zero (a force on a body never touched, a displacement of a fixed one)
/// reads `0.0` whatever the sign of the rounding that produced it. Not for
/// checkpoints, which keep every bit.
pub fn positive_zeros(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Number(n) if n.as_f64() == Some(0.0) && n.is_f64() => {
            *n = serde_json::Number::from_f64(0.0).expect("0 is finite");
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(positive_zeros),
        serde_json::Value::Object(o) => o.values_mut().for_each(positive_zeros),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_is_written_as_zero() {
        let d = std::env::temp_dir().join(format!("pfem-json-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let path = d.join("s.json");
        let mut v =
            serde_json::json!({"a": -0.0, "b": [1.5, -0.0, -2.0], "c": {"d": -0.0}, "e": 0});
        positive_zeros(&mut v);
        write_json_atomic(&path, &v).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(!text.contains("-0"), "{text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["b"][2], -2.0);
        assert_eq!(back["a"].as_f64().unwrap().to_bits(), 0.0f64.to_bits());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
