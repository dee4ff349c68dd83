//! Markdown tables in the look BENCHMARKS.md keeps: `| a | b |` lines under a
//! `|---|---|` rule, cells unpadded, one line per row.

use std::fmt;

/// A markdown table, built row by row.
pub struct Markdown {
    header: Vec<String>,
    rows: Vec<String>,
}

impl Markdown {
    /// An empty table with these column titles.
    pub fn new<S: AsRef<str>>(header: &[S]) -> Self {
        Markdown {
            header: header.iter().map(|s| s.as_ref().to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Adds a row of one cell per column; returns its line (no newline),
    /// for a benchmark that prints each row as it comes.
    pub fn row(&mut self, cells: &[String]) -> &str {
        assert_eq!(
            cells.len(),
            self.header.len(),
            "a row of {} cells in a table of {} columns",
            cells.len(),
            self.header.len()
        );
        self.rows.push(line(cells));
        self.rows.last().expect("just pushed")
    }
}

/// Header, rule and rows, each line ending in a newline.
impl fmt::Display for Markdown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}", line(&self.header))?;
        writeln!(f, "|{}", "---|".repeat(self.header.len()))?;
        for row in &self.rows {
            writeln!(f, "{row}")?;
        }
        Ok(())
    }
}

fn line(cells: &[String]) -> String {
    format!("| {} |", cells.join(" | "))
}

#[cfg(test)]
mod tests {
    use super::Markdown;

    #[test]
    fn header_rule_and_rows_in_the_old_format_string_look() {
        let mut t = Markdown::new(&["h", "N_c", "wall s"]);
        let (h, nc, wall) = (0.2, 5.38312, 0.304);
        let line = t
            .row(&[format!("{h}"), format!("{nc:.4}"), format!("{wall:.2}")])
            .to_string();
        t.row(&["–".into(), "locked".into(), String::new()]);
        assert_eq!(line, format!("| {h} | {nc:.4} | {wall:.2} |"));
        assert_eq!(
            t.to_string(),
            "| h | N_c | wall s |\n|---|---|---|\n| 0.2 | 5.3831 | 0.30 |\n| – | locked |  |\n"
        );
    }

    #[test]
    fn a_table_without_rows_is_its_header_and_rule() {
        let t = Markdown::new(&["a"]);
        assert_eq!(t.to_string(), "| a |\n|---|\n");
    }

    #[test]
    #[should_panic(expected = "a row of 1 cells in a table of 2 columns")]
    fn a_short_row_is_refused() {
        Markdown::new(&["a", "b"]).row(&["1".into()]);
    }
}
