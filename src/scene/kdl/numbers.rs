//! Numbers: decimal (`_` between digits, a fraction, an exponent) and
//! `0x`/`0o`/`0b` integers, each with an optional sign. Integers are what
//! an `i128` holds; anything with a fraction or an exponent is an `f64`.

use std::borrow::Cow;

use super::ast::Value;

/// The value of a token that starts like a number (a digit, maybe after a
/// sign). `Err` says why it is not one.
pub fn number(token: &str) -> Result<Value<'static>, String> {
    let (negative, unsigned) = match token.as_bytes().first() {
        Some(b'-') => (true, &token[1..]),
        Some(b'+') => (false, &token[1..]),
        _ => (false, token),
    };
    let radix = [("0x", 16), ("0o", 8), ("0b", 2)]
        .into_iter()
        .find_map(|(prefix, radix)| Some((unsigned.strip_prefix(prefix)?, radix)));
    let magnitude = match radix {
        Some((digits, radix)) => integer(digits, radix),
        None => match scan_decimal(unsigned.as_bytes()) {
            Some(Decimal::Float) => return Ok(Value::Float(float(token))),
            Some(Decimal::Integer) => integer(unsigned, 10),
            None => None,
        },
    }
    .ok_or_else(|| not_a_number(token))?;
    let value = if negative { -magnitude } else { magnitude };
    Ok(Value::Integer(value))
}

fn not_a_number(token: &str) -> String {
    let digits = token.trim_start_matches(['+', '-']);
    if scan_decimal(digits.as_bytes()) == Some(Decimal::Integer) {
        return format!("the integer `{token}` does not fit in 128 bits");
    }
    format!(
        "`{token}` is not a number (numbers are written like `12`, `-3.5`, `1_000`, \
         `2.5e-3`, `0xff`, `0o17` or `0b101`)"
    )
}

/// `digit (digit | '_')*` in `radix`, as a non-negative `i128`; `None` if
/// malformed or too large.
fn integer(digits: &str, radix: u32) -> Option<i128> {
    if !digits.starts_with(|c: char| c.is_digit(radix)) {
        return None;
    }
    let mut value: i128 = 0;
    for c in digits.chars().filter(|&c| c != '_') {
        let d = c.to_digit(radix)?;
        value = value.checked_mul(radix as i128)?.checked_add(d as i128)?;
    }
    Some(value)
}

#[derive(PartialEq, Eq)]
enum Decimal {
    Integer,
    /// With a fraction or an exponent.
    Float,
}

/// What an unsigned `integer ('.' integer)? exponent?` is, in one pass;
/// `None` if it is not one.
fn scan_decimal(s: &[u8]) -> Option<Decimal> {
    let mut i = digits(s, 0)?;
    let mut kind = Decimal::Integer;
    if s.get(i) == Some(&b'.') {
        i = digits(s, i + 1)?;
        kind = Decimal::Float;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(s.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        i = digits(s, i)?;
        kind = Decimal::Float;
    }
    (i == s.len()).then_some(kind)
}

/// The end of `digit (digit | '_')*` starting at `start`.
fn digits(s: &[u8], start: usize) -> Option<usize> {
    if !s.get(start)?.is_ascii_digit() {
        return None;
    }
    let run = s[start..]
        .iter()
        .take_while(|b| b.is_ascii_digit() || **b == b'_')
        .count();
    Some(start + run)
}

/// A well-formed decimal with a fraction or an exponent, as the nearest
/// `f64` (beyond its range, an infinity).
fn float(token: &str) -> f64 {
    let plain = if token.contains('_') {
        Cow::Owned(token.replace('_', ""))
    } else {
        Cow::Borrowed(token)
    };
    plain.parse().unwrap_or(f64::NAN)
}
