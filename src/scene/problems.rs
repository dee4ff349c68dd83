//! What the checks of a scene's values find, and the helpers they share.

/// A problem with one of a scene's values.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Dotted key path, e.g. `materials[0].cohesion`.
    pub key: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub fix: String,
}

/// The problems found so far, in the order they were found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Problems(Vec<Problem>);

impl Problems {
    /// Records a problem at `key`.
    pub fn fail(
        &mut self,
        key: impl Into<String>,
        message: impl Into<String>,
        fix: impl Into<String>,
    ) {
        self.0.push(Problem {
            key: key.into(),
            message: message.into(),
            fix: fix.into(),
        });
    }

    /// Records a problem at `key` unless `ok`.
    pub fn require(
        &mut self,
        ok: bool,
        key: &str,
        message: impl FnOnce() -> String,
        fix: impl Into<String>,
    ) {
        if !ok {
            self.fail(key, message(), fix);
        }
    }

    /// Whether none was found.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The problems, in the order they were found.
    pub fn into_vec(self) -> Vec<Problem> {
        self.0
    }
}

/// A number for a message: 4 significant digits.
pub(crate) fn num(x: f64) -> String {
    if x == 0.0 || (1e-3..1e4).contains(&x.abs()) {
        let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{x:.digits$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.')
        } else {
            &s
        };
        s.to_string()
    } else {
        format!("{x:.3e}")
    }
}

/// `x` is finite and `> 0`.
pub(crate) fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// `x` is finite and `≥ 0`.
pub(crate) fn non_negative(x: f64) -> bool {
    x.is_finite() && x >= 0.0
}
