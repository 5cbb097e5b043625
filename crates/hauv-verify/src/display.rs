//! The display form a declaration gives a name (`let Fstar display "F^*" = …`): how the
//! reports write it. The checker parses and checks the form where it is declared; rendering
//! it (MathML) is `hauv_report::verify::mathml`'s.

/// A declared display form: `BASE`, `BASE_SUB`, `BASE^SUP` or `BASE_SUB^SUP`, each part
/// plain text (Unicode: `ε̇`, `F^*`, `M_RB`, `T_act^printed`). A part of more than one letter
/// is set upright, as a label.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DisplayForm {
    /// The symbol.
    pub base: String,
    /// Its subscript.
    pub sub: Option<String>,
    /// Its superscript.
    pub sup: Option<String>,
}

impl DisplayForm {
    /// Parses a form, or says what is wrong with it.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::display::DisplayForm;
    /// let f = DisplayForm::parse("T_act^printed").unwrap();
    /// assert_eq!((f.base.as_str(), f.sub.as_deref(), f.sup.as_deref()), ("T", Some("act"), Some("printed")));
    /// assert!(DisplayForm::parse("_x").is_err() && DisplayForm::parse("a_b_c").is_err());
    /// ```
    pub fn parse(s: &str) -> Result<DisplayForm, String> {
        const MAX: usize = 64;
        if s.chars().count() > MAX {
            return Err(format!("longer than {MAX} characters"));
        }
        let (head, sup) = match s.split_once('^') {
            Some((h, t)) => (h, Some(t)),
            None => (s, None),
        };
        let (base, sub) = match head.split_once('_') {
            Some((b, t)) => (b, Some(t)),
            None => (head, None),
        };
        let bad = |p: &str| p.is_empty() || p.contains(['_', '^']) || p.trim() != p;
        if bad(base) || sub.is_some_and(bad) || sup.is_some_and(bad) {
            return Err(
                "expected BASE, BASE_SUB, BASE^SUP or BASE_SUB^SUP, each part non-empty text without spaces at its ends"
                    .into(),
            );
        }
        Ok(DisplayForm {
            base: base.into(),
            sub: sub.map(Into::into),
            sup: sup.map(Into::into),
        })
    }
}
