//! Syntax tree of the derivation language.

use crate::error::Pos;

/// Binary operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`: matrix product, or scalar times anything.
    Mul,
    /// `/`: division by a scalar.
    Div,
    /// `^` or `∧`: cross product of 3-vectors.
    Cross,
}

/// A decimal literal's exact value $D\cdot 10^{k}$ (`digits` $= D$, `exp10` $= k$), kept
/// where the double it parses to is another number (`0.1`): exact mode evaluates this one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decimal {
    /// $D$, without trailing zeros.
    pub digits: u128,
    /// $k$.
    pub exp10: i64,
}

/// An expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// Number literal: its double, and the decimal written when that is another number.
    Num(f64, Option<Decimal>, Pos),
    /// Symbol, `let` name, or function parameter.
    Var(String, Pos),
    /// Builtin or `let` function call.
    Call(String, Vec<Expr>, Pos),
    /// Binary operation.
    Bin(Op, Box<Expr>, Box<Expr>, Pos),
    /// Unary minus.
    Neg(Box<Expr>, Pos),
    /// Postfix `'`: transpose.
    Transpose(Box<Expr>, Pos),
    /// `x[i]` or `M[i, j]`, 1-based as in the paper.
    Index(Box<Expr>, Vec<Expr>, Pos),
    /// `[a, b; c, d]`: block matrix, `,` joins horizontally and `;` vertically.
    Matrix(Vec<Vec<Expr>>, Pos),
    /// `sum(i = a..b, body)`.
    Sum {
        /// Index variable.
        var: String,
        /// First index.
        from: Box<Expr>,
        /// Last index (inclusive).
        to: Box<Expr>,
        /// Summand.
        body: Box<Expr>,
        /// Where.
        pos: Pos,
    },
}

impl Expr {
    /// Position of the expression's first token.
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol x : vec3 varying in ball(2)
    /// symbol y : vec3 in [-2, 2]
    /// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
    /// claim same \"identical sides\": x + y = x + y
    ///   evidence independent \"(declared, but the sides are the same expression)\"
    /// ";
    /// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
    /// let e = &unit.claims[0].printed.relation.terms[0];
    /// assert_eq!(e.pos().line, 4);
    /// ```
    pub fn pos(&self) -> &Pos {
        match self {
            Expr::Num(_, _, p)
            | Expr::Var(_, p)
            | Expr::Call(_, _, p)
            | Expr::Bin(_, _, _, p)
            | Expr::Neg(_, p)
            | Expr::Transpose(_, p)
            | Expr::Index(_, _, p)
            | Expr::Matrix(_, p) => p,
            Expr::Sum { pos, .. } => pos,
        }
    }
}

/// A comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rel {
    /// `=`
    Eq,
    /// `<=`
    Le,
    /// `>=`
    Ge,
    /// `<`
    Lt,
    /// `>`
    Gt,
}

/// `e0 rel e1 rel e2 …`: a single relation or a chain (each link checked on its own).
#[derive(Debug, Clone, PartialEq)]
pub struct Relation {
    /// The expressions.
    pub terms: Vec<Expr>,
    /// The comparisons between consecutive terms.
    pub rels: Vec<Rel>,
}

/// A change to the sampled symbols for one variant of a claim.
#[derive(Debug, Clone, PartialEq)]
pub enum Override {
    /// `with x const`: the symbol does not vary in time (all its derivatives are zero).
    Const(String),
    /// `with ddt(x) = expr`: impose the rate of `x` at the sampled instant.
    Rate(String, Expr),
}

/// One relation of a claim with its own overrides: as printed, an alternative reading, or the
/// corrected form.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Which form: printed, a reading (by its name), or corrected.
    pub form: crate::verdict::Form,
    /// Overrides for this variant.
    pub with: Vec<Override>,
    /// The relation.
    pub relation: Relation,
    /// Where.
    pub pos: Pos,
}

/// A claim: one displayed equation or stated identity of the paper.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Stable ID, e.g. `eq2.matrix`.
    pub id: String,
    /// The paper's label, e.g. `Eq. (2)`.
    pub equation: String,
    /// As printed (with the reading chosen for the transcription).
    pub printed: Variant,
    /// Alternative readings of the printed text.
    pub readings: Vec<Variant>,
    /// The corrected form, where the printed one fails.
    pub corrected: Option<Variant>,
    /// One-line reason for the correction.
    pub because: Option<String>,
    /// Note on the transcription (reading chosen, …).
    pub note: Option<String>,
    /// Conditions on the samples (others are rejected).
    pub assume: Vec<Relation>,
    /// Overrides for every variant.
    pub with: Vec<Override>,
    /// Claims this step of the argument rests on (`uses eq11, eq15`).
    pub uses: Vec<String>,
    /// Declared evidence level and its reason (`evidence independent "…"`).
    pub evidence: Option<(crate::evidence::Evidence, Option<String>)>,
    /// A claim of the same file whose exact certificate contradicts this one
    /// (`refuted_by mass.rank.null`), and where it is named; checked by [`crate::witness`].
    pub refuted_by: Option<(String, Pos)>,
    /// Where.
    pub pos: Pos,
}

/// Where a symbol's samples come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// Every entry uniform in `[a, b]`.
    Interval(f64, f64),
    /// Entry `i` uniform in `[lo_i, hi_i]`.
    Box(Vec<f64>, Vec<f64>),
    /// A vector uniform in the ball of radius `r`.
    Ball(f64),
    /// Symmetric positive definite, eigenvalues uniform in `[a, b]`.
    Spd(f64, f64),
    /// Symmetric, entries uniform in `[-r, r]`.
    Sym(f64),
    /// Diagonal, entries uniform in `[a, b]`.
    Diag(f64, f64),
}

/// `symbol name : shape [varying] [in domain] [rates domain]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Symbol {
    /// Name.
    pub name: String,
    /// How the report writes it (`display "ε̇"`): see [`crate::display::DisplayForm`].
    pub display: Option<String>,
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Does it vary in time?
    pub varying: bool,
    /// Values at the sampled instant.
    pub domain: Domain,
    /// Derivatives at the sampled instant (default: like the values, centred on zero).
    pub rates: Option<Domain>,
    /// The domains' constant expressions whose double is another number (`0.02` is $1/50$,
    /// not its double), keyed by the double's bits: exact mode folds them in each point's
    /// field ([`crate::exact::fold`]) and draws a fixed entry at the number written.
    pub exact_bounds: Vec<(u64, Expr)>,
    /// A domain that fixes entries to a constant the field cannot hold (`[sqrt(2),
    /// sqrt(2)]`, `pi`): where, and which. Exact mode then evaluates another number than
    /// the one written, and reports a refutation as `inexact-input`.
    pub inexact_fixed: Option<(Pos, String)>,
    /// Where.
    pub pos: Pos,
}

/// `let name[(params)] = body`.
#[derive(Debug, Clone, PartialEq)]
pub struct Let {
    /// Name.
    pub name: String,
    /// How the report writes it (`display "T_act^printed"`): see
    /// [`crate::display::DisplayForm`].
    pub display: Option<String>,
    /// Parameters (empty for a plain definition).
    pub params: Vec<String>,
    /// Definition.
    pub body: Expr,
    /// Where.
    pub pos: Pos,
}

/// One parsed derivation file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct File {
    /// Symbols.
    pub symbols: Vec<Symbol>,
    /// Definitions.
    pub lets: Vec<Let>,
    /// Claims.
    pub claims: Vec<Claim>,
}

impl Expr {
    /// The expression as text without positions (a canonical key for grouping).
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol x : vec3 varying in ball(2)
    /// symbol y : vec3 in [-2, 2]
    /// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
    /// claim same \"identical sides\": x + y = x + y
    ///   evidence independent \"(declared, but the sides are the same expression)\"
    /// ";
    /// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
    /// let e = &unit.claims[1].printed.relation.terms;
    /// assert_eq!(e[0].canon(), e[1].canon()); // the same expression, wherever it is written
    /// ```
    pub fn canon(&self) -> String {
        match self {
            Expr::Num(x, None, _) => format!("{x}"),
            Expr::Num(_, Some(d), _) => format!("{}e{}", d.digits, d.exp10),
            Expr::Var(n, _) => n.clone(),
            Expr::Call(f, a, _) => format!(
                "{f}({})",
                a.iter().map(|x| x.canon()).collect::<Vec<_>>().join(",")
            ),
            Expr::Bin(op, a, b, _) => format!("({}{:?}{})", a.canon(), op, b.canon()),
            Expr::Neg(a, _) => format!("-({})", a.canon()),
            Expr::Transpose(a, _) => format!("({})'", a.canon()),
            Expr::Index(a, i, _) => format!(
                "{}[{}]",
                a.canon(),
                i.iter().map(|x| x.canon()).collect::<Vec<_>>().join(",")
            ),
            Expr::Matrix(rows, _) => format!(
                "[{}]",
                rows.iter()
                    .map(|r| r.iter().map(|x| x.canon()).collect::<Vec<_>>().join(","))
                    .collect::<Vec<_>>()
                    .join(";")
            ),
            Expr::Sum {
                var,
                from,
                to,
                body,
                ..
            } => format!(
                "sum({var}={}..{},{})",
                from.canon(),
                to.canon(),
                body.canon()
            ),
        }
    }
}

impl Override {
    /// Canonical text of the override.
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
    /// let with = &unit.claims[0].readings[0].with[0];
    /// assert_eq!(with.canon(), "x const");
    /// ```
    pub fn canon(&self) -> String {
        match self {
            Override::Const(n) => format!("{n} const"),
            Override::Rate(n, e) => format!("ddt({n})={}", e.canon()),
        }
    }
}
