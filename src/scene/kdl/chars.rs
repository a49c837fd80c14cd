//! The character classes of KDL v2: whitespace, newlines, the characters an
//! identifier may hold, and the code points a document may not contain.

/// `unicode-space`: whitespace that is not a newline.
pub fn is_space(c: char) -> bool {
    matches!(
        c,
        '\t' | ' ' | '\u{A0}' | '\u{1680}' | '\u{2000}'
            ..='\u{200A}' | '\u{202F}' | '\u{205F}' | '\u{3000}'
    )
}

/// `newline`, one character of it (CRLF is two, read as one by the
/// callers that need it).
pub fn is_newline(c: char) -> bool {
    matches!(
        c,
        '\r' | '\n' | '\u{85}' | '\u{B}' | '\u{C}' | '\u{2028}' | '\u{2029}'
    )
}

/// Code points that may not appear literally anywhere in a document (the
/// byte order mark is allowed as the very first one, by the caller).
pub fn is_disallowed(c: char) -> bool {
    matches!(
        c,
        '\u{0}'..='\u{8}'
            | '\u{E}'..='\u{1F}'
            | '\u{7F}'
            | '\u{200E}'..='\u{200F}'
            | '\u{202A}'..='\u{202E}'
            | '\u{2066}'..='\u{2069}'
            | '\u{FEFF}'
    )
}

/// Byte offset of the first code point the document may not contain (a
/// byte order mark is allowed as the first one).
pub fn first_disallowed(text: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut i = 0;
    while let Some(&b) = bytes.get(i) {
        if b.is_ascii() {
            // Most of a document: control characters but the whitespace
            // and newline ones, and DEL.
            let control = b < 0x20 && !matches!(b, b'\t' | b'\n' | 0x0B | 0x0C | b'\r');
            if control || b == 0x7F {
                return Some(i);
            }
            i += 1;
            continue;
        }
        let c = text[i..].chars().next().unwrap_or_default();
        if is_disallowed(c) && !(i == 0 && c == '\u{FEFF}') {
            return Some(i);
        }
        i += c.len_utf8();
    }
    None
}

/// `identifier-char`: anything but whitespace, newlines, the punctuation of
/// the syntax and the disallowed code points.
pub fn is_identifier_char(c: char) -> bool {
    if c.is_ascii() {
        return is_identifier_byte(c as u8);
    }
    !(is_space(c) || is_newline(c) || is_disallowed(c))
}

/// [`is_identifier_char`] of an ASCII byte (false for the others).
pub fn is_identifier_byte(b: u8) -> bool {
    IDENTIFIER_ASCII.get(b as usize).copied().unwrap_or(false)
}

/// [`is_identifier_char`] of each ASCII character, looked up because
/// identifiers and numbers are most of a scene's bytes.
static IDENTIFIER_ASCII: [bool; 128] = identifier_ascii();

const fn identifier_ascii() -> [bool; 128] {
    let mut table = [false; 128];
    let mut b = 0x21; // after the control characters and space
    while b < 0x7F {
        table[b] = !matches!(
            b as u8,
            b'\\' | b'/' | b'(' | b')' | b'{' | b'}' | b';' | b'[' | b']' | b'"' | b'#' | b'='
        );
        b += 1;
    }
    table
}

/// A character as an error message shows it.
pub fn describe(c: Option<char>) -> String {
    match c {
        None => "the end of the input".to_string(),
        Some(c) if is_newline(c) => "a newline".to_string(),
        Some(c) if c.is_control() || is_space(c) || is_disallowed(c) => {
            format!("U+{:04X}", c as u32)
        }
        Some(c) => format!("`{c}`"),
    }
}
