//! Text that leaves the tool for a terminal, a one-line header or a shell: the one place where
//! names and paths from users' files are made safe for each.
//!
//! Map names and file names come from disk, so they may hold anything: an escape sequence
//! that retitles the terminal, a newline that forges an output line or ends a `// replay:`
//! header, `$(…)` that a shell would run. [`printable`] makes a name safe to print,
//! [`shell_word`] makes a word safe to paste into a bash command line or script.

use std::borrow::Cow;

/// Whether `c` would act on a terminal instead of being shown: C0 and C1 controls, DEL, and
/// the bidirectional overrides that reorder what follows them.
pub fn is_control(c: char) -> bool {
    c.is_control() || matches!(c, '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}')
}

/// `text` with every control character (newline and tab included) written as `\u{…}`, so
/// that it prints as one line of inert characters. Text without one is returned as is.
///
/// ```
/// use hybridnav::escape::printable;
/// assert_eq!(printable("maze-3"), "maze-3");
/// assert_eq!(printable("a\nb\u{1b}]0;pwned\u{7}"), "a\\u{a}b\\u{1b}]0;pwned\\u{7}");
/// ```
pub fn printable(text: &str) -> Cow<'_, str> {
    replace_controls(text, |c, out| out.push_str(&format!("\\u{{{:x}}}", u32::from(c))))
}

/// `text` with each control character written by `write`; `text` itself when it has none.
fn replace_controls(text: &str, write: impl Fn(char, &mut String)) -> Cow<'_, str> {
    if !text.chars().any(is_control) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 12);
    for c in text.chars() {
        if is_control(c) {
            write(c, &mut out);
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// [`printable`], keeping newlines: for multi-line reports whose lines the tool itself wrote.
pub fn printable_lines(text: &str) -> Cow<'_, str> {
    if !text.chars().any(|c| c != '\n' && is_control(c)) {
        return Cow::Borrowed(text);
    }
    Cow::Owned(text.split('\n').map(printable).collect::<Vec<_>>().join("\n"))
}

/// JSON text with every control character that JSON leaves raw (DEL, the C1 controls, the
/// bidirectional overrides) written as a `\uXXXX` escape: the same JSON value, inert on a
/// terminal. The C0 controls JSON escapes itself.
///
/// ```
/// use hybridnav::escape::inert_json;
/// assert_eq!(inert_json("{\"name\":\"a\u{9b}b\"}"), "{\"name\":\"a\\u009bb\"}");
/// ```
pub fn inert_json(json: &str) -> Cow<'_, str> {
    replace_controls(json, |c, out| {
        let mut units = [0u16; 2];
        for unit in c.encode_utf16(&mut units) {
            out.push_str(&format!("\\u{unit:04x}"));
        }
    })
}

/// `word` quoted for bash so that it stays one word, taken literally: words made only of
/// `[A-Za-z0-9_./:=,+@%-]` as they are, others in single quotes (a quote inside becoming
/// `'\''`), and words with a control character as ANSI-C `$'…'` with the control written as
/// `\xHH`. The result never holds a newline, `$(`, a backquote outside quotes, or anything a
/// heredoc would expand, so it can be pasted into a quoted heredoc, a one-line header or a
/// printed command.
///
/// ```
/// use hybridnav::escape::shell_word;
/// assert_eq!(shell_word("maps/a.ron"), "maps/a.ron");
/// assert_eq!(shell_word("/tmp/my run"), "'/tmp/my run'");
/// assert_eq!(shell_word("/tmp/r$(touch x)"), "'/tmp/r$(touch x)'");
/// assert_eq!(shell_word("it's"), r"'it'\''s'");
/// assert_eq!(shell_word("a\nb"), r"$'a\x0ab'");
/// assert_eq!(shell_word(""), "''");
/// ```
pub fn shell_word(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "_./:=,+@%-".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        return word.to_owned();
    }
    if !word.chars().any(is_control) {
        return format!("'{}'", word.replace('\'', r"'\''"));
    }
    let mut out = String::from("$'");
    for c in word.chars() {
        match c {
            '\\' => out.push_str(r"\\"),
            '\'' => out.push_str(r"\'"),
            c if is_control(c) => {
                let mut buf = [0u8; 4];
                for b in c.encode_utf8(&mut buf).bytes() {
                    out.push_str(&format!("\\x{b:02x}"));
                }
            }
            c => out.push(c),
        }
    }
    out.push('\'');
    out
}

/// The words of a command, each [`shell_word`]-quoted, joined by spaces.
pub fn shell_line<S: AsRef<str>>(words: &[S]) -> String {
    words.iter().map(|w| shell_word(w.as_ref())).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// bash reads every quoted word back as the word itself.
    #[test]
    fn bash_reads_each_quoted_word_back() {
        let words = [
            "plain",
            "/tmp/my run",
            "$(touch /tmp/hybridnav-pwned)",
            "`id`",
            "it's",
            "a\nb",
            "tab\there",
            "\u{1b}]0;title\u{7}",
            "back\\slash'quote",
            "100%",
            "",
            "ünïcødé",
            "*.ron",
            "~user",
            "!event",
        ];
        let script = words.iter().map(|w| format!("printf '%s\\0' {}\n", shell_word(w))).collect::<String>();
        let out = std::process::Command::new("bash").arg("-c").arg(&script).output().expect("bash runs");
        let got: Vec<String> = out.stdout.split(|&b| b == 0).map(|w| String::from_utf8_lossy(w).into_owned()).collect();
        assert_eq!(&got[..words.len()], &words.map(String::from)[..], "{}", String::from_utf8_lossy(&out.stderr));
        assert!(!std::path::Path::new("/tmp/hybridnav-pwned").exists());
    }

    #[test]
    fn printable_leaves_no_control_character() {
        for text in ["a\nb", "\u{1b}[2J", "x\u{9b}y", "r\u{202e}txt.ron", "\r\n"] {
            let p = printable(text);
            assert!(!p.chars().any(is_control), "{text:?} → {p:?}");
        }
        assert_eq!(printable_lines("line 1\nline\u{1b} 2"), "line 1\nline\\u{1b} 2");
    }
}
