//! Tokens of the derivation language, with line:column positions.

use crate::error::{Pos, VerifyError};

/// A token kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Tok {
    /// Identifier or keyword (letters, digits, `_`, `.` inside claim IDs is handled by the parser).
    Ident(String),
    /// Number literal.
    Num(f64),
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

/// Splits a file into tokens; `#` starts a comment to the end of the line.
pub fn lex(file: &str, text: &str) -> Result<Vec<Token>, VerifyError> {
    let chars: Vec<char> = text.chars().collect();
    let (mut i, mut line, mut col) = (0usize, 1usize, 1usize);
    let mut out = Vec::new();
    while i < chars.len() {
        let ch = chars[i];
        let pos = Pos {
            file: file.to_string(),
            line,
            col,
        };
        let advance = |n: usize, i: &mut usize, col: &mut usize| {
            *i += n;
            *col += n;
        };
        if ch == '\n' {
            i += 1;
            line += 1;
            col = 1;
        } else if ch.is_whitespace() {
            advance(1, &mut i, &mut col);
        } else if ch == '#' {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if ch == '"' {
            let mut s = String::new();
            let mut j = i + 1;
            while j < chars.len() && chars[j] != '"' {
                if chars[j] == '\n' {
                    return Err(VerifyError::syntax(pos, "unterminated string"));
                }
                s.push(chars[j]);
                j += 1;
            }
            if j >= chars.len() {
                return Err(VerifyError::syntax(pos, "unterminated string"));
            }
            let n = j + 1 - i;
            out.push(Token {
                tok: Tok::Str(s),
                pos,
            });
            advance(n, &mut i, &mut col);
        } else if ch.is_ascii_digit() {
            let mut j = i;
            while j < chars.len()
                && (chars[j].is_ascii_digit()
                    || (chars[j] == '.' && chars.get(j + 1) != Some(&'.')))
            {
                j += 1;
            }
            if j < chars.len() && (chars[j] == 'e' || chars[j] == 'E') {
                let mut k = j + 1;
                if k < chars.len() && (chars[k] == '+' || chars[k] == '-') {
                    k += 1;
                }
                if k < chars.len() && chars[k].is_ascii_digit() {
                    j = k;
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                }
            }
            let s: String = chars[i..j].iter().collect();
            let x: f64 = s
                .parse()
                .map_err(|_| VerifyError::syntax(pos.clone(), format!("bad number `{s}`")))?;
            if !x.is_finite() {
                return Err(VerifyError::syntax(
                    pos,
                    format!("number `{s}` is out of the range of f64"),
                ));
            }
            out.push(Token {
                tok: Tok::Num(x),
                pos,
            });
            advance(j - i, &mut i, &mut col);
        } else if ch.is_alphabetic() || ch == '_' {
            let mut j = i;
            while j < chars.len() && (chars[j].is_alphanumeric() || chars[j] == '_') {
                j += 1;
            }
            let s: String = chars[i..j].iter().collect();
            out.push(Token {
                tok: Tok::Ident(s),
                pos,
            });
            advance(j - i, &mut i, &mut col);
        } else if ch == '∧' {
            out.push(Token {
                tok: Tok::Sym("^"),
                pos,
            });
            advance(1, &mut i, &mut col);
        } else if ch == '≤' || ch == '≥' {
            out.push(Token {
                tok: Tok::Sym(if ch == '≤' { "<=" } else { ">=" }),
                pos,
            });
            advance(1, &mut i, &mut col);
        } else {
            let rest: String = chars[i..(i + 2).min(chars.len())].iter().collect();
            match SYMS.iter().find(|s| rest.starts_with(**s)) {
                Some(s) => {
                    out.push(Token {
                        tok: Tok::Sym(s),
                        pos,
                    });
                    advance(s.len(), &mut i, &mut col);
                }
                None => {
                    return Err(VerifyError::syntax(
                        pos,
                        format!("unexpected character `{ch}`"),
                    ));
                }
            }
        }
    }
    out.push(Token {
        tok: Tok::Eof,
        pos: Pos {
            file: file.to_string(),
            line,
            col,
        },
    });
    Ok(out)
}
