//! Loading derivation files: parsing, scoping and a probe evaluation of every claim, so that a
//! broken file is reported before any sampling (file, line:column, both shapes).

use crate::ast::{Claim, File, Let, Override, Symbol};
use crate::error::{Pos, VerifyError};
use crate::eval::Env;
use crate::matrix::Mat;
use crate::parser::parse_file;
use crate::sample::{draw_sample, rng_for};
use std::collections::HashMap;
use std::path::Path;

/// One derivation file, ready to check: its symbols, definitions and claims.
#[derive(Debug, Clone)]
pub struct Unit {
    /// File name as given.
    pub file: String,
    /// Declared symbols.
    pub symbols: Vec<Symbol>,
    /// Definitions by name.
    pub lets: HashMap<String, Let>,
    /// Claims in file order.
    pub claims: Vec<Claim>,
}

/// All loaded files.
#[derive(Debug, Clone, Default)]
pub struct Program {
    /// Files in load order.
    pub units: Vec<Unit>,
}

impl Program {
    /// Every claim with its unit, in load order.
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol x : vec3 in [-2, 2]
    /// symbol y : vec3 in [-2, 2]
    /// let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
    /// claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
    ///   evidence independent \"the printed matrix against the cross product\"
    ///   corrected: S(x) * y = x ^ y
    ///   because \"the printed matrix swaps x1 and x3\"
    /// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
    /// ";
    /// let prog = hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap();
    /// let ids: Vec<&str> = prog.claims().map(|(_, c)| c.id.as_str()).collect();
    /// assert_eq!(ids, ["S.cross", "jacobi"]);
    /// ```
    pub fn claims(&self) -> impl Iterator<Item = (&Unit, &Claim)> {
        self.units
            .iter()
            .flat_map(|u| u.claims.iter().map(move |c| (u, c)))
    }
}

/// Parses one file's text into a [`Unit`], checking names and probing every claim.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 in [-2, 2]
/// symbol y : vec3 in [-2, 2]
/// let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
/// claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
///   evidence independent \"the printed matrix against the cross product\"
///   corrected: S(x) * y = x ^ y
///   because \"the printed matrix swaps x1 and x3\"
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// assert_eq!(unit.claims.len(), 2);
/// // a syntax error names the file, line and column
/// let e = hauv_verify::load_text("bad.hauv", "claim c \"x\": 1 = = 2").unwrap_err();
/// assert!(e.to_string().starts_with("bad.hauv:1:"), "{e}");
/// ```
pub fn load_text(file: &str, text: &str) -> Result<Unit, VerifyError> {
    crate::limits::with_eval_stack(|| load_text_here(file, text))
}

/// The body of [`load_text`], on a thread with the evaluator's stack.
fn load_text_here(file: &str, text: &str) -> Result<Unit, VerifyError> {
    let File {
        symbols,
        lets,
        claims,
    } = parse_file(file, text)?;
    // borrowed names and positions: a file of many lets is not copied once more here
    let mut names: HashMap<&str, &Pos> = HashMap::with_capacity(symbols.len() + lets.len());
    for (n, p) in symbols
        .iter()
        .map(|s| (&s.name, &s.pos))
        .chain(lets.iter().map(|l| (&l.name, &l.pos)))
    {
        if let Some(first) = names.insert(n.as_str(), p) {
            return Err(VerifyError::invalid(
                p,
                format!("`{n}` is already defined at {first}"),
            ));
        }
        if crate::builtins::is_builtin(n) {
            return Err(VerifyError::invalid(
                p,
                format!("`{n}` is the name of a builtin function"),
            ));
        }
    }
    if claims.is_empty() {
        return Err(VerifyError::invalid(
            &Pos {
                file: file.into(),
                line: 1,
                col: 1,
            },
            "the file has no `claim`: nothing to check",
        ));
    }
    drop(names);
    let lets: HashMap<String, Let> = lets.into_iter().map(|l| (l.name.clone(), l)).collect();
    let unit = Unit {
        file: file.into(),
        symbols,
        lets,
        claims,
    };
    for c in &unit.claims {
        if let Some((w, wpos)) = &c.refuted_by
            && (w == &c.id || !unit.claims.iter().any(|o| &o.id == w))
        {
            return Err(VerifyError::invalid(
                wpos,
                format!("`refuted_by {w}`: expected another claim of this file as the witness"),
            ));
        }
    }
    for c in &unit.claims {
        crate::ddt_order::check(&unit, c)?;
        probe(&unit, c)?;
    }
    Ok(unit)
}

/// Evaluates every relation of a claim once, to report shape and name errors at load time.
fn probe(unit: &Unit, c: &Claim) -> Result<(), VerifyError> {
    let mut rng = rng_for(0, &c.id);
    let base = draw_sample(&mut rng, &unit.symbols);
    let variants = std::iter::once(&c.printed)
        .chain(&c.readings)
        .chain(&c.corrected);
    for v in variants {
        for o in c.with.iter().chain(&v.with) {
            let name = match o {
                Override::Const(n) | Override::Rate(n, _) => n,
            };
            if !unit.symbols.iter().any(|s| &s.name == name) {
                return Err(VerifyError::Unknown {
                    pos: v.pos.clone(),
                    what: "symbol in `with`",
                    name: name.clone(),
                });
            }
        }
        let sample = crate::check::apply_overrides(unit, &base, c.with.iter().chain(&v.with))?;
        let env = Env::new(&sample, &unit.lets);
        for rel in std::iter::once(&v.relation).chain(&c.assume) {
            for w in rel.terms.windows(2) {
                let (a, b) = (env.eval(&w[0])?, env.eval(&w[1])?);
                let scalar_ineq = rel.rels.iter().any(|r| *r != crate::ast::Rel::Eq);
                if a.shape() != b.shape() && !(scalar_ineq && (a.is_scalar() || b.is_scalar())) {
                    return Err(VerifyError::shape(
                        w[1].pos(),
                        "comparison",
                        a.shape(),
                        b.shape(),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Loads every `*.hauv` file under the given directories (sorted by path), rejecting duplicate
/// claim IDs.
///
/// # Example
/// ```
/// let d = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
/// let prog = hauv_verify::load_dirs(&[&d.join("derivations"), &d.join("proofs")]).unwrap();
/// assert!(prog.claims().count() >= 59);
/// ```
pub fn load_dirs(dirs: &[&Path]) -> Result<Program, VerifyError> {
    let mut files = Vec::new();
    for d in dirs {
        let rd = std::fs::read_dir(d).map_err(|e| VerifyError::Io {
            path: d.display().to_string(),
            msg: e.to_string(),
        })?;
        for entry in rd {
            let p = entry
                .map_err(|e| VerifyError::Io {
                    path: d.display().to_string(),
                    msg: e.to_string(),
                })?
                .path();
            if p.extension().is_some_and(|x| x == "hauv") {
                files.push(p);
            }
        }
    }
    files.sort();
    if files.is_empty() {
        let names: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
        return Err(VerifyError::NothingToCheck {
            path: names.join(", "),
        });
    }
    let texts: Vec<(String, String)> = files
        .iter()
        .map(|f| {
            hauv_model::read_text_bounded(f)
                .map(|t| (f.display().to_string(), t))
                .map_err(|e| VerifyError::Io {
                    path: f.display().to_string(),
                    msg: match e {
                        hauv_model::InputError::Io { message, .. } => message,
                        other => other.to_string(),
                    },
                })
        })
        .collect::<Result<_, _>>()?;
    let refs: Vec<(&str, &str)> = texts
        .iter()
        .map(|(a, b)| (a.as_str(), b.as_str()))
        .collect();
    load_texts(&refs)
}

/// The symbols an expression depends on, through `let` definitions (in declaration order).
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 varying in ball(2)
/// symbol y : vec3 in [-2, 2]
/// let n2(a) = a' * a
/// claim c \"with x fixed\": n2(x) = x' * x
///   reading \"x at rest\" with x const: ddt(n2(x)) = 0
/// claim k \"a constant\": 2 * pi = pi + pi
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// use hauv_verify::program::symbols_used;
/// let t = &unit.claims[0].printed.relation.terms;
/// assert_eq!(symbols_used(&unit, &[&t[0]]), ["x"]); // through the let n2
/// ```
pub fn symbols_used(unit: &Unit, exprs: &[&crate::ast::Expr]) -> Vec<String> {
    use crate::ast::Expr;
    fn walk(
        unit: &Unit,
        e: &Expr,
        bound: &[String],
        seen_lets: &mut Vec<String>,
        out: &mut Vec<String>,
    ) {
        let rec = |x: &Expr, seen: &mut Vec<String>, out: &mut Vec<String>| {
            walk(unit, x, bound, seen, out)
        };
        match e {
            Expr::Num(..) => {}
            Expr::Var(n, _) => {
                if bound.contains(n) {
                    return;
                }
                if unit.symbols.iter().any(|s| &s.name == n) {
                    if !out.contains(n) {
                        out.push(n.clone());
                    }
                } else if let Some(l) = unit.lets.get(n)
                    && !seen_lets.contains(n)
                {
                    seen_lets.push(n.clone());
                    walk(unit, &l.body, &l.params, seen_lets, out);
                }
            }
            Expr::Call(f, args, _) => {
                if f != "par" {
                    for a in args {
                        rec(a, seen_lets, out);
                    }
                }
                if let Some(l) = unit.lets.get(f)
                    && !seen_lets.contains(f)
                {
                    seen_lets.push(f.clone());
                    walk(unit, &l.body, &l.params, seen_lets, out);
                }
            }
            Expr::Bin(_, a, b, _) => {
                rec(a, seen_lets, out);
                rec(b, seen_lets, out);
            }
            Expr::Neg(a, _) | Expr::Transpose(a, _) => rec(a, seen_lets, out),
            Expr::Index(a, idx, _) => {
                rec(a, seen_lets, out);
                for i in idx {
                    rec(i, seen_lets, out);
                }
            }
            Expr::Matrix(rows, _) => {
                for r in rows {
                    for x in r {
                        rec(x, seen_lets, out);
                    }
                }
            }
            Expr::Sum {
                var,
                from,
                to,
                body,
                ..
            } => {
                rec(from, seen_lets, out);
                rec(to, seen_lets, out);
                let mut b = bound.to_vec();
                b.push(var.clone());
                walk(unit, body, &b, seen_lets, out);
            }
        }
    }
    let mut out = Vec::new();
    let mut seen = Vec::new();
    for e in exprs {
        walk(unit, e, &[], &mut seen, &mut out);
    }
    unit.symbols
        .iter()
        .map(|s| s.name.clone())
        .filter(|n| out.contains(n))
        .collect()
}

/// The transcriptions shipped with the crate (`derivations/` and `proofs/` of the workspace),
/// compiled in so that `hauv verify` works from any directory.
pub const BUILTIN_FILES: &[(&str, &str)] = &[
    (
        "derivations/sec2_notation.hauv",
        include_str!("../derivations/sec2_notation.hauv"),
    ),
    (
        "derivations/sec3a_linear.hauv",
        include_str!("../derivations/sec3a_linear.hauv"),
    ),
    (
        "derivations/sec3b_angular.hauv",
        include_str!("../derivations/sec3b_angular.hauv"),
    ),
    (
        "derivations/sec3c_actuation.hauv",
        include_str!("../derivations/sec3c_actuation.hauv"),
    ),
    (
        "proofs/sec4_lyapunov.hauv",
        include_str!("../proofs/sec4_lyapunov.hauv"),
    ),
    (
        "proofs/sec4_closed_loop.hauv",
        include_str!("../proofs/sec4_closed_loop.hauv"),
    ),
];

/// Loads named texts (in the given order), rejecting duplicate claim IDs.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 in [-2, 2]
/// symbol y : vec3 in [-2, 2]
/// let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
/// claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
///   evidence independent \"the printed matrix against the cross product\"
///   corrected: S(x) * y = x ^ y
///   because \"the printed matrix swaps x1 and x3\"
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// ";
/// let prog = hauv_verify::load_texts(&[("a.hauv", SRC)]).unwrap();
/// assert_eq!(prog.units.len(), 1);
/// ```
pub fn load_texts(files: &[(&str, &str)]) -> Result<Program, VerifyError> {
    let mut prog = Program::default();
    let mut ids: HashMap<String, Pos> = HashMap::new();
    for (name, text) in files {
        let unit = load_text(name, text)?;
        for c in &unit.claims {
            if let Some(first) = ids.insert(c.id.clone(), c.pos.clone()) {
                return Err(VerifyError::invalid(
                    &c.pos,
                    format!("claim ID `{}` already used at {first}", c.id),
                ));
            }
        }
        prog.units.push(unit);
    }
    for (_, c) in prog.claims() {
        if let Some(u) = c.uses.iter().find(|u| !ids.contains_key(*u)) {
            return Err(VerifyError::Unknown {
                pos: c.pos.clone(),
                what: "claim in `uses`",
                name: u.clone(),
            });
        }
    }
    Ok(prog)
}

/// The built-in transcriptions ([`BUILTIN_FILES`]).
///
/// # Example
/// ```
/// let prog = hauv_verify::program::builtin().unwrap(); // the whole transcription, compiled in
/// assert!(prog.claims().any(|(_, c)| c.id == "S.cross"));
/// ```
pub fn builtin() -> Result<Program, VerifyError> {
    load_texts(BUILTIN_FILES)
}
