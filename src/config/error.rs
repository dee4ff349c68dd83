//! Scene errors: file, key, message, fix, and where in the file.
//!
//! [`SceneError`] renders as a rustc diagnostic, through annotate-snippets:
//! the message, the file with line and column, the offending line quoted
//! with carets under the key, and the fix. Locations come from the toml crate's spans, mapped
//! to dotted key paths such as `materials[0].cohesion` by [`KeyIndex`].

use annotate_snippets::{AnnotationKind, Level, Origin, Renderer, Snippet};
use std::fmt;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// An invalid scene file. Rendered for the user by `Display`; `pfem` exits 2.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// Dotted key path, e.g. `materials[0].cohesion` (empty for whole-file errors).
    pub key: String,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub fix: String,
    /// 1-based line of the offending key in the file, when known.
    pub line: Option<usize>,
    /// 1-based column (in characters) of the offending key, when known.
    pub column: Option<usize>,
    /// The text of the offending line, when known.
    pub snippet: Option<String>,
    /// Number of characters to underline from `column` (≥ 1).
    pub width: usize,
}

impl SceneError {
    /// An error without a location in the file.
    pub fn new(
        file: &Path,
        key: impl Into<String>,
        message: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        Self {
            file: file.to_path_buf(),
            key: key.into(),
            message: message.into(),
            fix: fix.into(),
            line: None,
            column: None,
            snippet: None,
            width: 1,
        }
    }

    /// The same error located at byte range `span` of `text` (ignored when out of range).
    pub fn at(mut self, text: &str, span: Range<usize>) -> Self {
        let start = span.start.min(text.len());
        if !text.is_char_boundary(start) {
            return self;
        }
        let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
        let line_text = text[line_start..line_end].trim_end_matches('\r');
        let line_stop = (line_start + line_text.len()).max(start);
        let end = span.end.clamp(start, line_stop);
        self.line = Some(text[..start].matches('\n').count() + 1);
        self.column = Some(text[line_start..start].chars().count() + 1);
        self.width = text.get(start..end).map_or(1, |s| s.chars().count().max(1));
        self.snippet = Some(line_text.to_string());
        self
    }
}

impl std::error::Error for SceneError {}

impl fmt::Display for SceneError {
    /// Rendered by annotate-snippets (rustc's renderer), without colour:
    ///
    /// ```text
    /// error: materials[0].cohesion: cohesion must be ≥ 0, got -1
    ///   --> scene.toml:23:1
    ///    |
    /// 23 | cohesion = -1.0
    ///    | ^^^^^^^^
    ///    |
    ///    = fix: use a cohesion ≥ 0
    /// ```
    ///
    /// Without a location the file is named on the `-->` line alone.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let title = if self.key.is_empty() {
            self.message.clone()
        } else {
            format!("{}: {}", self.key, self.message)
        };
        let file = self.file.display().to_string();
        let fix = Level::HELP
            .with_name(Some("fix"))
            .message(self.fix.as_str());
        let title = Level::ERROR.primary_title(title);
        let report = match (self.line, self.column, &self.snippet) {
            (Some(line), Some(column), Some(snippet)) => {
                let span = char_span(snippet, column - 1, self.width);
                title
                    .element(
                        Snippet::source(snippet.as_str())
                            .line_start(line)
                            .path(file.as_str())
                            .annotation(AnnotationKind::Primary.span(span)),
                    )
                    .element(fix)
            }
            _ => title.element(Origin::path(file.as_str())).element(fix),
        };
        f.write_str(&Renderer::plain().render(&[report]))
    }
}

/// Byte range of `width` characters (at least one, where the line has
/// one) from character `column` of `line`, clamped to the line.
fn char_span(line: &str, column: usize, width: usize) -> Range<usize> {
    let byte = |chars: usize| {
        line.char_indices()
            .nth(chars)
            .map_or(line.len(), |(i, _)| i)
    };
    let start = byte(column);
    start..byte(column + width.max(1)).max(start)
}

/// One key of a parsed document: its dotted path and the spans of the key and value.
#[derive(Debug, Clone)]
struct Entry {
    path: String,
    key: Range<usize>,
    value: Range<usize>,
}

/// Every key path of a TOML document with its spans, for locating errors.
#[derive(Debug, Clone, Default)]
pub(crate) struct KeyIndex {
    entries: Vec<Entry>,
}

impl KeyIndex {
    /// Indexes `text`; an unparsable document gives an empty index.
    pub(crate) fn new(text: &str) -> Self {
        let mut index = Self::default();
        if let Ok(root) = DeTable::parse(text) {
            index.add_table("", root.get_ref());
        }
        index
    }

    fn add_table(&mut self, prefix: &str, table: &DeTable<'_>) {
        for (k, v) in table.iter() {
            let path = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            self.entries.push(Entry {
                path: path.clone(),
                key: k.span(),
                value: v.span(),
            });
            self.add_value(&path, v);
        }
    }

    fn add_value(&mut self, path: &str, v: &Spanned<DeValue<'_>>) {
        match v.get_ref() {
            DeValue::Table(t) => self.add_table(path, t),
            DeValue::Array(a) => {
                for (i, e) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    self.entries.push(Entry {
                        path: p.clone(),
                        key: e.span(),
                        value: e.span(),
                    });
                    self.add_value(&p, e);
                }
            }
            _ => {}
        }
    }

    /// Span of the key at `path`, or of its nearest present ancestor (a
    /// defaulted key points at its table); `None` when nothing matches.
    pub(crate) fn span_of(&self, path: &str) -> Option<Range<usize>> {
        let mut p = path;
        loop {
            if let Some(e) = self.entries.iter().find(|e| e.path == p) {
                return Some(e.key.clone());
            }
            if p.is_empty() {
                return None;
            }
            p = parent(p);
        }
    }

    /// The most specific key path whose key or value span contains byte `pos`
    /// (empty when none does).
    pub(crate) fn path_at(&self, pos: usize) -> String {
        let inside = |r: &Range<usize>| (r.start <= pos && pos < r.end) || r.start == pos;
        self.entries
            .iter()
            .filter(|e| inside(&e.key) || inside(&e.value))
            .max_by_key(|e| e.path.matches(['.', '[']).count())
            .map(|e| e.path.clone())
            .unwrap_or_default()
    }
}

/// The parent of a dotted key path: `a[0].b` → `a[0]` → `a` → ``.
pub(crate) fn parent(path: &str) -> &str {
    match path.rfind(['.', '[']) {
        Some(i) => &path[..i],
        None => "",
    }
}

/// Converts a toml parse or deserialisation error into a located [`SceneError`].
pub(crate) fn from_toml_error(e: &toml::de::Error, text: &str, file: &Path) -> SceneError {
    let message = e.message().to_string();
    let span = e.span();
    let pos = span.as_ref().map_or(0, |s| s.start);
    let syntax = DeTable::parse(text).is_err();
    let index = KeyIndex::new(text);
    let mut key = if syntax {
        key_by_line(text, pos)
    } else {
        index.path_at(pos)
    };
    if let Some(name) = quoted(&message).filter(|_| message.starts_with("missing field")) {
        key = join(&key, &name);
    }
    let (message, fix) = match (message.starts_with("wanted exactly 1 element"), &span) {
        (true, Some(s)) => one_key_table(&key, &text[s.clone()]),
        _ => {
            let fix = fix_for(&message, syntax);
            (message, fix)
        }
    };
    let err = SceneError::new(file, key, message, fix);
    match span {
        Some(s) => err.at(text, s),
        None => err,
    }
}

/// Message and fix for a table that must have exactly one key (an enum:
/// `shape = { rectangle = … }`, `interface = { friction = … }`) but has
/// several; `value` is the table's text in the file.
fn one_key_table(key: &str, value: &str) -> (String, String) {
    let keys: Vec<String> = toml::from_str::<toml::Table>(&format!("x = {value}"))
        .ok()
        .and_then(|t| t.get("x").and_then(|v| v.as_table()).cloned())
        .map(|t| t.keys().map(|k| format!("`{k}`")).collect())
        .unwrap_or_default();
    let last = key.rsplit('.').next().unwrap_or(key);
    let variants = match last {
        "shape" => "one of `rectangle = { min, max }`, `polygon = { points }`, `circle = { center, radius }`",
        "interface" => "\"smooth\", \"rough\", `{ friction = μ }` or `{ adhesion = a }`",
        _ => "one key naming its kind",
    };
    let got = if keys.is_empty() {
        "several".to_string()
    } else {
        keys.join(", ")
    };
    (
        format!("`{last}` takes exactly one key, its kind, but has {got}"),
        format!("keep only the kind's key: {variants}"),
    )
}

/// `prefix.name`, or `name` when the prefix is empty.
fn join(prefix: &str, name: &str) -> String {
    if prefix.is_empty() {
        name.to_string()
    } else {
        format!("{prefix}.{name}")
    }
}

/// The first `backquoted` word of a toml/serde message.
fn quoted(message: &str) -> Option<String> {
    let start = message.find('`')? + 1;
    let len = message[start..].find('`')?;
    Some(message[start..start + len].to_string())
}

/// All `backquoted` words after "expected" in a serde message.
fn expected_words(message: &str) -> Vec<String> {
    let Some(i) = message.find("expected") else {
        return Vec::new();
    };
    message[i..]
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// A fix line for a toml error message.
fn fix_for(message: &str, syntax: bool) -> String {
    if syntax {
        return "write TOML: `key = value`, strings in double quotes, tables as `[table]` or \
                `[[array]]` (see the scene-file reference in README.md)"
            .into();
    }
    let name = quoted(message).unwrap_or_default();
    if message.starts_with("missing field") {
        return format!(
            "add `{name} = …` (or a `[{name}]` table) here; \
             see the scene-file reference in README.md"
        );
    }
    if message.starts_with("unknown field") || message.starts_with("unknown variant") {
        let options = expected_words(message);
        return match closest(&name, &options) {
            Some(best) => format!("did you mean `{best}`?"),
            None => format!("remove `{name}`, or use one of: {}", options.join(", ")),
        };
    }
    if message.starts_with("invalid") {
        let expected = message
            .rsplit("expected ")
            .next()
            .unwrap_or("a valid value");
        return format!("use {} here", humane_type(expected));
    }
    "see the scene-file reference in README.md".into()
}

/// Plain words for a serde type name.
fn humane_type(t: &str) -> &str {
    match t {
        "usize" | "u32" | "u64" => "a whole number ≥ 0 (no quotes)",
        "f64" | "f32" => "a number (no quotes)",
        "a boolean" | "bool" => "true or false",
        "a string" => "a string in double quotes",
        other => other,
    }
}

/// The option closest to `word` by Levenshtein distance ([`strsim`]), if
/// within a third of its length (≥ 2); the first of equally close options.
fn closest(word: &str, options: &[String]) -> Option<String> {
    let limit = (word.chars().count() / 3).max(2);
    options
        .iter()
        .map(|o| (strsim::levenshtein(word, o), o))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, o)| o.clone())
}

/// Key path of the line holding byte `pos`, for text that does not parse:
/// the nearest `[table]` / `[[array]]` header above it, then the bare key
/// starting the line.
fn key_by_line(text: &str, pos: usize) -> String {
    let pos = pos.min(text.len());
    let upto = text.get(..pos).unwrap_or("");
    let line_no = upto.matches('\n').count();
    let lines: Vec<&str> = text.lines().collect();
    let Some(line) = lines.get(line_no) else {
        return String::new();
    };
    let header = header_path(&lines[..line_no]);
    let t = line.trim_start();
    if t.starts_with('[') {
        return header_path(&lines[..=line_no]);
    }
    let bare: String = t
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        .collect();
    if bare.is_empty() {
        header
    } else {
        join(&header, &bare)
    }
}

/// Path of the last table header among `lines` (`[[x]]` headers get their index).
fn header_path(lines: &[&str]) -> String {
    let header = |l: &&str| {
        let t = l.trim();
        (t.starts_with('[') && t.contains(']')).then(|| t.to_string())
    };
    let Some(last) = lines.iter().rev().find_map(header) else {
        return String::new();
    };
    if let Some(inner) = last.strip_prefix("[[").and_then(|s| s.split("]]").next()) {
        let name = inner.trim();
        let count = lines
            .iter()
            .filter_map(header)
            .filter(|h| {
                h.strip_prefix("[[")
                    .and_then(|s| s.split("]]").next())
                    .map(str::trim)
                    == Some(name)
            })
            .count();
        return format!("{name}[{}]", count.saturating_sub(1));
    }
    last.trim_start_matches('[')
        .split(']')
        .next()
        .unwrap_or("")
        .trim()
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "name = \"x\"\n[[materials]]\nname = \"clay\"\ncohesion = -1.0\n";

    #[test]
    fn key_index_finds_keys_and_defaults() {
        let ix = KeyIndex::new(TEXT);
        let s = ix.span_of("materials[0].cohesion").unwrap();
        assert_eq!(&TEXT[s], "cohesion");
        let s = ix.span_of("materials[0].density").unwrap();
        assert_eq!(&TEXT[s], "[[materials]]");
        assert_eq!(
            ix.path_at(TEXT.find("-1.0").unwrap()),
            "materials[0].cohesion"
        );
    }

    #[test]
    fn display_quotes_line_with_caret() {
        let ix = KeyIndex::new(TEXT);
        let e = SceneError::new(
            Path::new("s.toml"),
            "materials[0].cohesion",
            "bad",
            "use c ≥ 0",
        )
        .at(TEXT, ix.span_of("materials[0].cohesion").unwrap());
        let shown = e.to_string();
        assert_eq!(e.line, Some(4));
        assert_eq!(e.column, Some(1));
        assert_eq!(
            shown,
            "error: materials[0].cohesion: bad\n \
             --> s.toml:4:1\n  \
             |\n\
             4 | cohesion = -1.0\n  \
             | ^^^^^^^^\n  \
             |\n  \
             = fix: use c ≥ 0"
        );
    }

    /// Tabs and non-ASCII text before the key keep the carets under it;
    /// the column counts characters.
    #[test]
    fn carets_follow_tabs_and_wide_characters() {
        let text = "a = 1\n\tcohésion = é\r\nb = 2\n";
        let at = text.find("coh").unwrap();
        let e = SceneError::new(Path::new("t.toml"), "k", "m", "f").at(text, at..at + 9);
        assert_eq!((e.line, e.column, e.width), (Some(2), Some(2), 8));
        assert_eq!(e.snippet.as_deref(), Some("\tcohésion = é"));
        let shown = e.to_string();
        assert!(shown.contains("--> t.toml:2:2\n"), "{shown}");
        assert!(
            shown.contains("2 |     cohésion = é\n  |     ^^^^^^^^\n"),
            "{shown}"
        );
        let value = text.rfind('é').unwrap();
        let e = SceneError::new(Path::new("t.toml"), "k", "m", "f").at(text, value..text.len());
        assert_eq!((e.line, e.column, e.width), (Some(2), Some(13), 1));
        assert!(e.to_string().contains("--> t.toml:2:13\n"), "{e}");
    }

    /// An error without a location still names the file and the fix.
    #[test]
    fn display_without_location_names_file_and_fix() {
        let e = SceneError::new(Path::new("dir/s.toml"), "", "cannot read", "check the path");
        assert_eq!(
            e.to_string(),
            "error: cannot read\n--> dir/s.toml\n = fix: check the path"
        );
        let e = SceneError::new(Path::new("s.toml"), "time", "bad", "add it");
        assert!(e.to_string().starts_with("error: time: bad\n"), "{e}");
    }

    #[test]
    fn header_paths_and_parents() {
        assert_eq!(key_by_line("[[a]]\nx = 1\n[[a]]\ny: 2\n", 19), "a[1].y");
        assert_eq!(key_by_line("[time]\ndt 3\n", 8), "time.dt");
        assert_eq!(parent("a[0].b"), "a[0]");
        assert_eq!(parent("a[0]"), "a");
        assert_eq!(parent("a"), "");
    }

    #[test]
    fn suggestions_are_close_options_only() {
        let options: Vec<String> = ["smooth", "rough", "friction", "adhesion"]
            .map(String::from)
            .to_vec();
        assert_eq!(closest("smoth", &options).as_deref(), Some("smooth"));
        assert_eq!(closest("adheison", &options).as_deref(), Some("adhesion"));
        assert_eq!(closest("glued", &options), None);
    }
}
