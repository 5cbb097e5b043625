//! Reading JSON input (parameters, states, missions): bounded size, byte-order marks, exact
//! array lengths, and errors that name the file, the field and line:column.

use crate::error::InputError;
use serde::de::{self, Deserialize, Deserializer, IgnoredAny, SeqAccess, Visitor};
use std::io::Read;

/// The largest input file read (16 MiB). Every parameter, state or mission file is a few
/// kilobytes; the bound keeps `--state /dev/zero` from reading without end.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Parses JSON into `D`, reporting the path of the offending field and its line:column.
///
/// Shared by every JSON input of the workspace (parameters, states, missions). A leading UTF-8
/// byte-order mark is skipped; an empty document is reported as such.
///
/// # Example
/// ```
/// use hauv_model::{InputError, from_json_str};
/// let v: [f64; 2] = from_json_str("[1.5, 2]", "inline").unwrap();
/// assert_eq!(v, [1.5, 2.0]);
/// let e = from_json_str::<[f64; 2]>("[1.5,\n \"x\"]", "inline").unwrap_err();
/// assert!(matches!(e, InputError::Parse { line: 2, .. }), "{e}"); // the place, named
/// ```
pub fn from_json_str<D: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
) -> Result<D, InputError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(InputError::Parse {
            source_name: source_name.to_string(),
            field: ".".into(),
            line: 1,
            column: 1,
            message: "the file is empty: expected a JSON object".into(),
        });
    }
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        InputError::Parse {
            source_name: source_name.to_string(),
            field: path,
            line: inner.line(),
            column: inner.column().max(1),
            message: strip_position(&inner.to_string()),
        }
    })?;
    de.end().map_err(|e| InputError::Parse {
        source_name: source_name.to_string(),
        field: ".".into(),
        line: e.line(),
        column: e.column().max(1),
        message: strip_position(&e.to_string()),
    })?;
    Ok(value)
}

/// Reads at most [`MAX_INPUT_BYTES`] of a UTF-8 text file.
///
/// # Example
/// ```
/// let e = hauv_model::read_text_bounded(std::path::Path::new("/no/such/file")).unwrap_err();
/// assert!(e.to_string().starts_with("/no/such/file"));
/// ```
pub fn read_text_bounded(path: &std::path::Path) -> Result<String, InputError> {
    let name = path.display().to_string();
    let io = |e: std::io::Error| InputError::Io {
        source_name: name.clone(),
        message: e.to_string(),
    };
    let f = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::new();
    f.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge {
            source_name: name,
            limit: MAX_INPUT_BYTES,
        });
    }
    String::from_utf8(bytes).map_err(|e| InputError::Io {
        source_name: name,
        message: format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
    })
}

/// Reads and parses a JSON file (see [`from_json_str`]), at most [`MAX_INPUT_BYTES`].
///
/// # Example
/// ```
/// let e = hauv_model::from_json_file::<Vec<f64>>(std::path::Path::new("/no/such.json"));
/// assert!(e.is_err());
/// ```
pub fn from_json_file<D: serde::de::DeserializeOwned>(
    path: &std::path::Path,
) -> Result<D, InputError> {
    let text = read_text_bounded(path)?;
    from_json_str(&text, &path.display().to_string())
}

/// serde_json appends " at line L column C"; we print the position ourselves.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}

/// An array of exactly `N` elements whose length error reads the same whether the JSON array
/// is too short or too long ("invalid length 7, expected an array of length 6"); serde's own
/// `[T; N]` reports an over-long array as "trailing characters".
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedLen<T, const N: usize>(pub [T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for FixedLen<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T, const N: usize>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for V<T, N> {
            type Value = FixedLen<T, N>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                write!(f, "an array of length {N}")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut items = Vec::with_capacity(N);
                while items.len() < N {
                    match seq.next_element::<T>()? {
                        Some(x) => items.push(x),
                        None => return Err(de::Error::invalid_length(items.len(), &self)),
                    }
                }
                let mut n = N;
                while seq.next_element::<IgnoredAny>()?.is_some() {
                    n += 1;
                }
                if n != N {
                    return Err(de::Error::invalid_length(n, &self));
                }
                match items.try_into() {
                    Ok(a) => Ok(FixedLen(a)),
                    Err(_) => Err(de::Error::invalid_length(N, &self)),
                }
            }
        }
        d.deserialize_seq(V::<T, N>(std::marker::PhantomData))
    }
}

/// `#[serde(deserialize_with = "hauv_model::fixed_len::array")]` for `[f64; N]` fields.
pub mod fixed_len {
    use super::FixedLen;
    use serde::{Deserialize, Deserializer};

    /// An `[f64; N]` of exactly `N` numbers.
    ///
    /// # Example
    /// ```
    /// #[derive(serde::Deserialize)]
    /// struct S {
    ///     #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    ///     v: [f64; 3],
    /// }
    /// let s: S = serde_json::from_str(r#"{"v": [1, 2, 3]}"#).unwrap();
    /// assert_eq!(s.v, [1.0, 2.0, 3.0]);
    /// assert!(serde_json::from_str::<S>(r#"{"v": [1, 2]}"#).is_err()); // exactly three
    /// ```
    pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
        Ok(FixedLen::<f64, N>::deserialize(d)?.0)
    }

    /// An optional `[f64; N]` (use with `#[serde(default)]`).
    ///
    /// # Example
    /// ```
    /// #[derive(serde::Deserialize)]
    /// struct S {
    ///     #[serde(default, deserialize_with = "hauv_model::fixed_len::option_array")]
    ///     v: Option<[f64; 2]>,
    /// }
    /// assert_eq!(serde_json::from_str::<S>("{}").unwrap().v, None);
    /// assert_eq!(serde_json::from_str::<S>(r#"{"v": [1, 2]}"#).unwrap().v, Some([1.0, 2.0]));
    /// ```
    pub fn option_array<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<[f64; N]>, D::Error> {
        Ok(Option::<FixedLen<f64, N>>::deserialize(d)?.map(|e| e.0))
    }

    /// An `[[f64; C]; R]` matrix given as `R` rows of exactly `C` numbers.
    ///
    /// # Example
    /// ```
    /// #[derive(serde::Deserialize)]
    /// struct S {
    ///     #[serde(deserialize_with = "hauv_model::fixed_len::matrix")]
    ///     m: [[f64; 2]; 2],
    /// }
    /// let s: S = serde_json::from_str(r#"{"m": [[1, 0], [0, 1]]}"#).unwrap();
    /// assert_eq!(s.m, [[1.0, 0.0], [0.0, 1.0]]);
    /// assert!(serde_json::from_str::<S>(r#"{"m": [[1, 0], [0]]}"#).is_err());
    /// ```
    pub fn matrix<'de, D: Deserializer<'de>, const R: usize, const C: usize>(
        d: D,
    ) -> Result<[[f64; C]; R], D::Error> {
        Ok(FixedLen::<FixedLen<f64, C>, R>::deserialize(d)?
            .0
            .map(|r| r.0))
    }
}

/// A number for a message: plain for ordinary magnitudes, scientific beyond them (`1e308`,
/// not 309 digits), always the shortest text that reads back as the same `f64`.
///
/// # Example
/// ```
/// use hauv_model::fmt_num;
/// assert_eq!(fmt_num(0.25), "0.25");
/// assert_eq!(fmt_num(1e308), "1e308");
/// assert_eq!(fmt_num(-0.0), "0");
/// ```
pub fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&a) {
        format!("{}", x + 0.0)
    } else {
        format!("{x:e}")
    }
}
