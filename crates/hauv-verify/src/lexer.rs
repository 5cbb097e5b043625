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
                self.advance(j);
                return Ok(Token {
                    tok: Tok::Num(x),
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
