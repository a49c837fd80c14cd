//! Scene errors name the file, line, column and key.

use std::fmt;
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    pub file: PathBuf,
    /// 1-based; 0 when the error has no position (e.g. unreadable file).
    pub line: usize,
    pub col: usize,
    /// The key (node or property name) the error is about, if any.
    pub key: Option<String>,
    pub message: String,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.col)?;
        }
        match &self.key {
            Some(k) => write!(f, ": `{k}`: {}", self.message),
            None => write!(f, ": {}", self.message),
        }
    }
}

impl std::error::Error for SceneError {}

impl SceneError {
    /// The error followed by the line of `source` it points at and a caret
    /// under the column (as wide as the key where the key stands there):
    ///
    /// ```text
    /// scene.kdl:3:8: `radus`: unknown key `radus` in `sphere`; ...; did you mean `radius`?
    ///   |
    /// 3 | sphere radus=1
    ///   |        ^^^^^
    /// ```
    ///
    /// `source` is the text of [`SceneError::file`]; without a position, or
    /// when the line is not in it, the error alone.
    ///
    /// Written here rather than through `miette`: that crate reaches this
    /// tree only as a dependency of the `kdl` crate the differential tests
    /// use, and its graphical handler would bring textwrap's Unicode
    /// line-breaking stack into the command line for these few lines.
    pub fn with_snippet(&self, source: &str) -> String {
        let mut out = self.to_string();
        let Some(line) = (self.line > 0)
            .then(|| source.lines().nth(self.line - 1))
            .flatten()
        else {
            return out;
        };
        let line = line.trim_end_matches('\r');
        let before: String = line
            .chars()
            .take(self.col.saturating_sub(1))
            .map(|c| if c == '\t' { '\t' } else { ' ' })
            .collect();
        let at: String = line.chars().skip(self.col.saturating_sub(1)).collect();
        // The key where it stands at the column, else the word there.
        let width = match &self.key {
            Some(k) if at.starts_with(k.as_str()) => k.chars().count(),
            _ => at
                .chars()
                .take_while(|c| !c.is_whitespace() && !";{}=()\"".contains(*c))
                .count(),
        };
        let number = self.line.to_string();
        let gutter = " ".repeat(number.len());
        out += &format!(
            "\n{gutter} |\n{number} | {line}\n{gutter} | {before}{}",
            "^".repeat(width.max(1))
        );
        out
    }
}

/// The candidate nearest to a misspelt `word`, if one is near enough to be
/// what was meant: at most one edit per three characters (at least one),
/// edits being insertions, deletions, substitutions and swaps of
/// neighbours (optimal string alignment distance).
pub fn did_you_mean<'c>(word: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .iter()
        .map(|c| (edit_distance(word, c), *c))
        .filter(|&(d, _)| d > 0 && d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// Optimal string alignment distance between `a` and `b`, in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let w = b.len() + 1;
    let mut d: Vec<usize> = vec![0; (a.len() + 1) * w];
    for i in 0..=a.len() {
        d[i * w] = i;
    }
    for (j, cell) in d.iter_mut().enumerate().take(w) {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[(i - 1) * w + j] + 1)
                .min(d[i * w + j - 1] + 1)
                .min(d[(i - 1) * w + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[(i - 2) * w + j - 2] + 1);
            }
            d[i * w + j] = v;
        }
    }
    d[a.len() * w + b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_misses_are_suggested_and_far_ones_not() {
        let keys = ["center", "radius", "material"];
        assert_eq!(did_you_mean("radus", &keys), Some("radius"));
        assert_eq!(did_you_mean("raidus", &keys), Some("radius"));
        assert_eq!(did_you_mean("centre", &keys), Some("center"));
        assert_eq!(did_you_mean("colour", &keys), None);
        assert_eq!(did_you_mean("radius", &keys), None);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("ab", "ba"), 1);
    }

    #[test]
    fn the_snippet_puts_a_caret_under_the_column() {
        let e = SceneError {
            file: "s.kdl".into(),
            line: 2,
            col: 9,
            key: Some("radus".into()),
            message: "unknown key".into(),
        };
        let text = "camera { }\n\tsphere radus=1\n";
        assert_eq!(
            e.with_snippet(text),
            "s.kdl:2:9: `radus`: unknown key\n  |\n2 | \tsphere radus=1\n  | \t       ^^^^^"
        );
        let no_line = SceneError {
            line: 0,
            ..e.clone()
        };
        assert_eq!(no_line.with_snippet(text), no_line.to_string());
    }
}
