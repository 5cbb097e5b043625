//! Tokens of the derivation language, with line:column positions.

use crate::error::{Pos, VerifyError};

/// A token kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    /// Identifier or keyword (letters, digits, `_`, `.` inside claim IDs is handled by the parser).
    Ident(String),
    /// Number literal: its double, and the decimal written when the double is not it.
    Num(f64, Option<crate::ast::Decimal>),
    /// String literal.
    Str(String),
    /// Punctuation or operator: `+ - * / ^ ' ( ) [ ] , ; : = <= >= < > ..`.
    Sym(&'static str),
    /// End of file.
    Eof,
}

/// A token with its position.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// Kind.
    pub tok: Tok,
    /// Where it starts.
    pub pos: Pos,
}

const SYMS: [&str; 21] = [
    "<=", ">=", "..", "+", "-", "*", "/", "^", "'", "(", ")", "[", "]", ",", ";", ":", "=", "<",
    ">", "|", ".",
];

/// Splits a file into tokens, one at a time (the parser pulls them, so a hostile file is
/// refused at its first broken limit without first being held whole as tokens); `#` starts a
/// comment to the end of the line. All tokens share one file name.
pub struct Lexer<'a> {
    file: std::sync::Arc<str>,
    text: &'a str,
    /// Byte offset of the next character.
    i: usize,
    line: usize,
    col: usize,
}

/// The value of a decimal literal as $D \cdot 10^{k}$ with $D$ free of trailing zeros
/// (`(0, 0)` for zero); `None` beyond 38 significant digits or $|k| > 400$, which the
/// lexer refuses.
///
/// # Example
/// ```
/// use hauv_verify::decimal_parts;
/// assert_eq!(decimal_parts("0.0250"), Some((25, -3)));
/// assert_eq!(decimal_parts("1.5e3"), Some((15, 2)));
/// ```
pub fn decimal_parts(s: &str) -> Option<(u128, i64)> {
    let (mant, exp) = match s.find(['e', 'E']) {
        Some(i) => (&s[..i], s[i + 1..].parse::<i64>().ok()?),
        None => (s, 0),
    };
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let digits: String = int.chars().chain(frac.chars()).collect();
    let digits = digits.trim_start_matches('0');
    let t = digits.trim_end_matches('0');
    if t.is_empty() {
        return Some((0, 0));
    }
    let k = exp
        .checked_sub(frac.len() as i64)?
        .checked_add((digits.len() - t.len()) as i64)?;
    if t.len() > 38 || k.unsigned_abs() > 400 {
        return None;
    }
    Some((t.parse::<u128>().ok()?, k))
}

/// Is the decimal literal `s` exactly the double `x` it was parsed to? A decimal
/// $D\cdot 10^{k}$ is a double only when it is a binary fraction ($5^{-k}$ divides $D$ for
/// $k < 0$) whose odd part fits the 53-bit significand; `0.5`, `2.25` and `1e3` are exact,
/// `0.1` and `1e-3` are not.
///
/// # Example
/// ```
/// use hauv_verify::decimal_is_exact;
/// assert!(decimal_is_exact("0.375", 0.375) && decimal_is_exact("1e3", 1000.0));
/// assert!(!decimal_is_exact("0.1", 0.1) && !decimal_is_exact("9007199254740993", 9007199254740993.0));
/// // the double must be the number: not its negative, not an infinity
/// assert!(!decimal_is_exact("5", -5.0) && !decimal_is_exact("5", f64::INFINITY));
/// ```
pub fn decimal_is_exact(s: &str, x: f64) -> bool {
    let Some((mut d, k)) = decimal_parts(s) else {
        return false;
    };
    if d == 0 {
        return x == 0.0;
    }
    // value = d · 2^k · 5^k; with k < 0, 5^(−k) must divide d
    if k < 0 {
        for _ in 0..(-k) {
            if d % 5 != 0 {
                return false;
            }
            d /= 5;
        }
    } else {
        for _ in 0..k {
            match d.checked_mul(5) {
                Some(v) => d = v,
                None => return false,
            }
        }
    }
    let twos = k + d.trailing_zeros() as i64;
    d >>= d.trailing_zeros();
    // the double as odd · 2^e, compared with d · 2^twos (d odd)
    if !x.is_finite() || x <= 0.0 {
        return false;
    }
    let (m, e) = crate::exact::field::dyadic(x);
    let tz = m.trailing_zeros();
    (m >> tz) as u128 == d && e + tz as i64 == twos
}

impl<'a> Lexer<'a> {
    /// A lexer over `text`; a leading byte-order mark is skipped (as JSON inputs skip it).
    pub fn new(file: &str, text: &'a str) -> Self {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        Lexer {
            file: file.into(),
            text,
            i: 0,
            line: 1,
            col: 1,
        }
    }

    fn peek_char(&self, k: usize) -> Option<char> {
        self.text[self.i..].chars().nth(k)
    }

    /// Advances over `n` characters of one line.
    fn advance(&mut self, n: usize) {
        for _ in 0..n {
            if let Some(c) = self.text[self.i..].chars().next() {
                self.i += c.len_utf8();
                self.col += 1;
            }
        }
    }

    /// The next token (`Tok::Eof` at the end, again on every later call).
    pub fn next_token(&mut self) -> Result<Token, VerifyError> {
        loop {
            let pos = Pos {
                file: self.file.clone(),
                line: self.line,
                col: self.col,
            };
            let Some(ch) = self.peek_char(0) else {
                return Ok(Token { tok: Tok::Eof, pos });
            };
            let rest = &self.text[self.i..];
            if ch == '\n' {
                self.i += 1;
                self.line += 1;
                self.col = 1;
            } else if ch.is_whitespace() {
                self.advance(1);
            } else if ch == '#' {
                let n = rest.find('\n').unwrap_or(rest.len());
                self.i += n; // a comment does not move the column of anything after it
            } else if ch == '"' {
                let body = &rest[1..];
                match body.find(['"', '\n']) {
                    Some(j) if body.as_bytes()[j] == b'"' => {
                        let s = body[..j].to_string();
                        let n = s.chars().count() + 2;
                        self.advance(n);
                        return Ok(Token {
                            tok: Tok::Str(s),
                            pos,
                        });
                    }
                    _ => return Err(VerifyError::syntax(pos, "unterminated string")),
                }
            } else if ch.is_ascii_digit() {
                let b = rest.as_bytes();
                let mut j = 0;
                while j < b.len()
                    && (b[j].is_ascii_digit() || (b[j] == b'.' && b.get(j + 1) != Some(&b'.')))
                {
                    j += 1;
                }
                if j < b.len() && (b[j] == b'e' || b[j] == b'E') {
                    let mut k = j + 1;
                    if k < b.len() && (b[k] == b'+' || b[k] == b'-') {
                        k += 1;
                    }
                    if k < b.len() && b[k].is_ascii_digit() {
                        j = k;
                        while j < b.len() && b[j].is_ascii_digit() {
                            j += 1;
                        }
                    }
                }
                let s = &rest[..j];
                let x: f64 = s
                    .parse()
                    .map_err(|_| VerifyError::syntax(pos.clone(), format!("bad number `{s}`")))?;
                if !x.is_finite() {
                    return Err(VerifyError::syntax(
                        pos,
                        format!("number `{s}` is out of the range of f64"),
                    ));
                }
                // the number written, for exact mode, when the double is not it
                let dec = if decimal_is_exact(s, x) {
                    None
                } else {
                    let (digits, exp10) = decimal_parts(s).ok_or_else(|| {
                        VerifyError::syntax(
                            pos.clone(),
                            format!("number `{s}` has more than 38 significant digits or an exponent beyond ±400: exact mode could not hold it"),
                        )
                    })?;
                    Some(crate::ast::Decimal { digits, exp10 })
                };
                self.advance(j);
                return Ok(Token {
                    tok: Tok::Num(x, dec),
                    pos,
                });
            } else if ch.is_alphabetic() || ch == '_' {
                let n = rest
                    .find(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .unwrap_or(rest.len());
                let s = rest[..n].to_string();
                self.advance(s.chars().count());
                return Ok(Token {
                    tok: Tok::Ident(s),
                    pos,
                });
            } else if ch == '∧' {
                self.advance(1);
                return Ok(Token {
                    tok: Tok::Sym("^"),
                    pos,
                });
            } else if ch == '≤' || ch == '≥' {
                self.advance(1);
                return Ok(Token {
                    tok: Tok::Sym(if ch == '≤' { "<=" } else { ">=" }),
                    pos,
                });
            } else {
                return match SYMS.iter().find(|s| rest.starts_with(**s)) {
                    Some(s) => {
                        self.advance(s.len());
                        Ok(Token {
                            tok: Tok::Sym(s),
                            pos,
                        })
                    }
                    None => Err(VerifyError::syntax(
                        pos,
                        format!("unexpected character `{ch}`"),
                    )),
                };
            }
        }
    }
}
