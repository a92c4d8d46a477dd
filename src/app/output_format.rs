//! Ports no original routine: what every output file of a run shares: the step files'
//! columns, the shortest text of a number that reads back to the same bits, and the
//! name a file has while it is being written.

use std::path::{Path, PathBuf};

/// Shortest round-trip text of finite doubles, in one reused buffer.
///
/// The digits come from `zmij` (the shortest digits that parse back to the same double,
/// as Ryu's, at about 0.6 of its time); its exponent form `1e+16` is written `1e16`, so
/// the text is Ryu's character for character (the form of every earlier run file;
/// `tests/io.rs` holds the two equal over random doubles).
pub struct Shortest {
    digits: zmij::Buffer,
    text: [u8; SHORTEST_MAX],
}

/// The longest text of a finite double: sign, 17 digits, point, `e-324`.
const SHORTEST_MAX: usize = 32;

/// The longest exponent part: `e+308`.
const EXPONENT_TAIL: usize = 5;

impl Default for Shortest {
    fn default() -> Self {
        Shortest {
            digits: zmij::Buffer::new(),
            text: [0; SHORTEST_MAX],
        }
    }
}

impl Shortest {
    /// The text of the finite `v` (what it prints for a non-finite one is unspecified:
    /// use [`fmt_f64`]).
    pub fn format_finite(&mut self, v: f64) -> &str {
        let t = self.digits.format_finite(v);
        // A '+' can only follow the exponent's 'e', within the last five characters.
        let b = t.as_bytes();
        let from = b.len().saturating_sub(EXPONENT_TAIL);
        let Some(k) = b[from..].iter().position(|&c| c == b'+').map(|k| from + k) else {
            return t;
        };
        let (head, tail) = (&b[..k], &b[k + 1..]);
        let n = head.len() + tail.len();
        self.text[..head.len()].copy_from_slice(head);
        self.text[head.len()..n].copy_from_slice(tail);
        // Both parts are ASCII cut at ASCII characters.
        std::str::from_utf8(&self.text[..n]).unwrap_or_default()
    }
}

/// The shortest text that parses back to `v` exactly (`NaN`, `Inf`, `-Inf` otherwise).
pub fn fmt_f64(v: f64) -> String {
    if v.is_finite() {
        Shortest::default().format_finite(v).to_string()
    } else if v.is_nan() {
        "NaN".into()
    } else if v > 0.0 {
        "Inf".into()
    } else {
        "-Inf".into()
    }
}

/// Column names of the step files.
pub fn header(dim: usize) -> Vec<String> {
    let axes = ["x", "y", "z"];
    let mut h: Vec<String> = Vec::new();
    if dim == 1 {
        h.push("x".into());
        h.push("v".into());
    } else {
        h.extend(axes[..dim].iter().map(|a| a.to_string()));
        h.extend(axes[..dim].iter().map(|a| format!("v{a}")));
    }
    h.extend(["rho", "p", "e", "hsml"].map(String::from));
    h
}

/// The temporary name `write_atomic` uses for `path`: `path` + `.tmp~`, in the same
/// folder (a rename within one file system is atomic).
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp~");
    path.with_file_name(name)
}
