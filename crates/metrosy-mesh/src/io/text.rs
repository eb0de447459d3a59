//! Byte-level tokenising shared by the text readers: no UTF-8 requirement, no allocation.

use super::error::{ParseError, ParseErrorKind};

/// The lines of `bytes` with their 1-based numbers, cut at `#` comments.
pub(crate) fn lines(bytes: &[u8]) -> impl Iterator<Item = (usize, &[u8])> {
    bytes.split(|&b| b == b'\n').enumerate().map(|(i, l)| {
        let l = match l.iter().position(|&b| b == b'#') {
            Some(p) => &l[..p],
            None => l,
        };
        (i + 1, l)
    })
}

/// The whitespace-separated tokens of a line.
pub(crate) fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace()).filter(|t| !t.is_empty())
}

pub(crate) fn lossy(token: &[u8]) -> String {
    String::from_utf8_lossy(&token[..token.len().min(64)]).into_owned()
}

/// Parses a float token; `what` names the field in the error.
#[inline]
pub(crate) fn float(token: Option<&[u8]>, what: &'static str, line: usize) -> Result<f64, ParseError> {
    let t = token.ok_or(ParseError::at(line, ParseErrorKind::MissingField { what }))?;
    std::str::from_utf8(t)
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .ok_or_else(|| ParseError::at(line, ParseErrorKind::BadNumber { what, token: lossy(t) }))
}

/// Parses a decimal integer token (optional sign); `None` when it is not one or overflows i64.
#[inline]
pub(crate) fn integer(t: &[u8]) -> Option<i64> {
    let (neg, digits) = match t.first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    if digits.is_empty() {
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v.checked_mul(10)?.checked_sub(i64::from(d - b'0'))?;
    }
    // Accumulated negatively so that i64::MIN parses.
    if neg { Some(v) } else { v.checked_neg() }
}

/// Parses an integer token; `what` names the field in the error.
#[inline]
pub(crate) fn int_field(token: Option<&[u8]>, what: &'static str, line: usize) -> Result<i64, ParseError> {
    let t = token.ok_or(ParseError::at(line, ParseErrorKind::MissingField { what }))?;
    integer(t).ok_or_else(|| ParseError::at(line, ParseErrorKind::BadNumber { what, token: lossy(t) }))
}

#[cfg(test)]
mod tests {
    use super::integer;

    #[test]
    fn integers() {
        assert_eq!(integer(b"0"), Some(0));
        assert_eq!(integer(b"-12"), Some(-12));
        assert_eq!(integer(b"+7"), Some(7));
        assert_eq!(integer(b"-9223372036854775808"), Some(i64::MIN));
        assert_eq!(integer(b"9223372036854775808"), None);
        assert_eq!(integer(b"1.5"), None);
        assert_eq!(integer(b"-"), None);
        assert_eq!(integer(b""), None);
    }
}
