//! Ports no original routine: an error message made fit to print: a value a user wrote
//! that is too long to echo (a 10 MB string) is shown by its first characters and its
//! length.
//!
//! Input: a message. Output: the message with every quoted string longer than
//! [`LONGEST_QUOTED`] characters, and every word longer than [`LONGEST_WORD`], cut to
//! its first [`SHOWN`] characters and "... (N characters)".

/// The longest quoted string (`"..."`) echoed whole.
pub const LONGEST_QUOTED: usize = 100;
/// The longest word (a run of characters without white space) echoed whole: longer
/// than any path a run writes to.
pub const LONGEST_WORD: usize = 400;
/// The characters of a cut string or word that are shown.
pub const SHOWN: usize = 60;

/// `text` with its long quoted strings and words cut (see the module doc).
pub fn shortened(text: &str) -> String {
    let quoted = cut_quoted(text);
    let mut out = String::with_capacity(quoted.len());
    let mut word = String::new();
    for c in quoted.chars().chain(std::iter::once(' ')) {
        if c.is_whitespace() {
            out.push_str(&cut(&word, LONGEST_WORD));
            word.clear();
            out.push(c);
        } else {
            word.push(c);
        }
    }
    out.pop();
    out
}

/// `s` itself, or its first [`SHOWN`] characters and its length when it has more than
/// `longest`.
fn cut(s: &str, longest: usize) -> String {
    let n = s.chars().count();
    if n <= longest {
        return s.to_string();
    }
    let head: String = s.chars().take(SHOWN).collect();
    format!("{head}... ({n} characters)")
}

/// `text` with each quoted string (between two `"`, a `\"` inside it kept) of more than
/// [`LONGEST_QUOTED`] characters cut.
fn cut_quoted(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(1 << 16));
    let mut rest = text;
    while let Some(open) = rest.find('"') {
        out.push_str(&rest[..=open]);
        let after = &rest[open + 1..];
        let mut escaped = false;
        let close = after.char_indices().find_map(|(k, c)| {
            let end = c == '"' && !escaped;
            escaped = c == '\\' && !escaped;
            end.then_some(k)
        });
        let Some(close) = close else {
            out.push_str(&cut(after, LONGEST_QUOTED));
            return out;
        };
        out.push_str(&cut(&after[..close], LONGEST_QUOTED));
        out.push('"');
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_values_are_cut_to_their_head_and_length() {
        let long = "x".repeat(10_000_000);
        let m = shortened(&format!("engine = \"{long}\" is not allowed: \"fast\""));
        assert_eq!(
            m,
            format!(
                "engine = \"{}... (10000000 characters)\" is not allowed: \"fast\"",
                "x".repeat(SHOWN)
            )
        );
        let m = shortened(&format!("in {long} here"));
        assert!(m.ends_with("x... (10000000 characters) here"), "{m}");
        assert!(m.len() < 120);
        // Short messages, escaped quotes and white space stay as they are.
        for s in [
            "a \"b\\\"c\" d",
            "two  spaces\nand a line",
            "\"unclosed",
            "",
        ] {
            assert_eq!(shortened(s), s);
        }
    }
}
