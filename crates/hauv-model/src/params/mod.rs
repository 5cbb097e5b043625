//! Vehicle parameters with provenance, validation and the built-in Fòlaga set.

use crate::error::ParamError;
use crate::input::{from_json_file, from_json_str};
use crate::kinematics::skew;
use nalgebra::{Matrix3, Matrix6, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

mod physical;
mod validation;

pub(crate) use physical::CachedParams;
pub use physical::{LiftedParams, Parameter, PhysicalParams};
pub use validation::{MAX_HULL_LENGTH, MAX_JET_THRUST};

/// Where a parameter value comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Provenance {
    /// Published, with the source.
    Published {
        /// Citation.
        source: String,
    },
    /// Estimated, with the formula and its inputs.
    Estimated {
        /// How it was computed.
        formula: String,
    },
}

/// Physical parameters of a hybrid AUV, in SI units, body frame $x$ forward, $y$ starboard,
/// $z$ down, origin at the centre of buoyancy (Section II).
///
/// JSON field names use the paper's symbols where it has one. Build with
/// [`VehicleParams::folaga`], [`VehicleParams::from_json_str`] or
/// [`VehicleParams::from_file`]; the latter two validate. A hand-built value should be passed
/// through [`VehicleParams::validated`].
///
/// Mass model (Sec. III-C): the vehicle is a hull (mass $m_s - m_p$, first moment $\Lambda$)
/// carrying a battery pack (point mass $m_p$ at $\epsilon_p$) and ballast water (point mass
/// $\epsilon_b$ at $r_b$), so $m = m_s + \epsilon_b$ and $\Upsilon = \epsilon_b r_b + m_p\epsilon_p$.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// Water density $\rho$ \[kg/m³\].
    pub rho: f64,
    /// Gravitational acceleration \[m/s²\].
    pub g: f64,
    /// Hull length $L$ \[m\].
    pub length: f64,
    /// Hull diameter $D$ \[m\].
    pub diameter: f64,
    /// Displaced volume $\nabla$ \[m³\]; buoyancy $B = \rho g \nabla$ acts at the origin (COB).
    pub volume: f64,
    /// Static mass $m_s$ (hull and battery pack, tank empty) \[kg\].
    pub m_s: f64,
    /// Static first moment of mass $\Lambda$ about the COB, battery and water excluded \[kg·m\].
    #[serde(rename = "Lambda")]
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub lambda: [f64; 3],
    /// Static inertia about the COB, $I_s$ \[kg·m²\]: hull about $o$ plus the battery's own
    /// (centroidal, constant) inertia. The battery's and the water's parallel-axis terms are
    /// added by the model as they move.
    #[serde(rename = "I_s")]
    #[serde(deserialize_with = "crate::input::fixed_len::matrix")]
    pub i_s: [[f64; 3]; 3],
    /// Battery-pack mass $m_p$ \[kg\].
    pub m_p: f64,
    /// Battery position at mid-travel, $\epsilon_p$ for zero stroke \[m\]; only $x$ moves.
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub eps_p_mid: [f64; 3],
    /// Half stroke of the battery along the surge axis \[m\]: $x_p \in$ mid $\pm$ travel.
    pub eps_p_travel: f64,
    /// Position of the ballast tank $r_b$ \[m\].
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub r_b: [f64; 3],
    /// Ballast tank capacity: $0 \le \epsilon_b \le$ `eps_b_max` \[kg of water\].
    pub eps_b_max: f64,
    /// Maximum ballast mass rate $|\dot\epsilon_b|$ \[kg/s\].
    pub eps_b_rate_max: f64,
    /// Maximum battery speed $|\dot\epsilon_p|$ \[m/s\].
    pub eps_p_rate_max: f64,
    /// Time constant of the ballast pump's rate response \[s\].
    pub tau_servo_b: f64,
    /// Time constant of the battery drive's rate response \[s\].
    pub tau_servo_p: f64,
    /// Added-mass matrix $M_A$ (rows), symmetric positive semidefinite \[kg, kg·m, kg·m²\].
    #[serde(rename = "M_A")]
    #[serde(deserialize_with = "crate::input::fixed_len::matrix")]
    pub m_a: [[f64; 6]; 6],
    /// Linear damping, the diagonal of $D_l$ \[N·s/m, N·m·s/rad\].
    #[serde(rename = "D_l")]
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub d_l: [f64; 6],
    /// Quadratic damping coefficients $d_{q,i}$, $D_q = \mathrm{diag}(d_{q,i}|\nu_i|)$.
    #[serde(rename = "D_q")]
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub d_q: [f64; 6],
    /// Limits of the generalised force $|\tau_i|$ the thrusters can produce \[N, N·m\]; a zero
    /// entry means "not actuated" (the Fòlaga has no heave, roll or pitch thruster).
    #[serde(deserialize_with = "crate::input::fixed_len::array")]
    pub tau_max: [f64; 6],
    /// The jet pumps (stern, fore lateral, aft lateral): what actually produces thrust in the
    /// `allocation` actuation mode; see [`crate::folaga_jets`]. A parameter file without
    /// `jets` gets the Fòlaga's, scaled to its `length`.
    #[serde(default = "default_jets")]
    pub jets: [crate::JetPump; crate::N_JETS],
    /// Provenance of every field: published (with source) or estimated (with formula).
    #[serde(default)]
    pub provenance: BTreeMap<String, Provenance>,
}

fn default_jets() -> [crate::JetPump; crate::N_JETS] {
    crate::folaga_jets(2.0)
}

/// Names of the numeric fields, as spelled in JSON (used to check `provenance` keys).
pub const FIELD_NAMES: [&str; 23] = [
    "rho",
    "g",
    "length",
    "diameter",
    "volume",
    "m_s",
    "Lambda",
    "I_s",
    "m_p",
    "eps_p_mid",
    "eps_p_travel",
    "r_b",
    "eps_b_max",
    "eps_b_rate_max",
    "eps_p_rate_max",
    "tau_servo_b",
    "tau_servo_p",
    "M_A",
    "D_l",
    "D_q",
    "tau_max",
    "jets",
    "provenance",
];

fn published(s: &str) -> Provenance {
    Provenance::Published { source: s.into() }
}
fn estimated(s: &str) -> Provenance {
    Provenance::Estimated { formula: s.into() }
}

impl VehicleParams {
    /// The built-in Fòlaga-class parameter set (see `shared/design/parameters.md`).
    ///
    /// Only the actuator rates, the speed range and the diameter are published; every other
    /// value is estimated, and the formula is stored in [`VehicleParams::provenance`]. Neutral
    /// buoyancy holds with the tank half full and the battery at mid-travel, where the COG lies
    /// $0.02$ m straight below the COB.
    ///
    /// # Example
    /// ```
    /// let p = hauv_model::VehicleParams::folaga();
    /// assert!(p.clone().validated("built-in").is_ok());
    /// assert_eq!(p.eps_b_rate_max, 0.020);
    /// ```
    pub fn folaga() -> Self {
        let rho = 1025.0;
        let g = 9.81;
        let length = 2.0;
        let diameter = 0.155;
        let (a, b) = (length / 2.0, diameter / 2.0);
        let m_s = 30.5;
        let eps_b_max = 1.0;
        let eps_b_neutral = 0.5 * eps_b_max;
        let m_neutral = m_s + eps_b_neutral;
        let volume = m_neutral / rho;
        let m_p = 9.0;
        let eps_p_mid = [0.0, 0.0, 0.02];
        let r_b = [0.6, 0.0, 0.0];
        let bg = 0.02;
        // Λ such that r_g = (0, 0, BG) at neutral: Λ = m r_g − ε_b r_b − m_p ε_p.
        let lambda = [
            -eps_b_neutral * r_b[0] - m_p * eps_p_mid[0],
            -eps_b_neutral * r_b[1] - m_p * eps_p_mid[1],
            m_neutral * bg - eps_b_neutral * r_b[2] - m_p * eps_p_mid[2],
        ];
        // Whole-vehicle inertia about the COB at neutral (spheroid formulas), minus the moving
        // masses' parallel-axis terms at neutral, gives the static part I_s.
        let ix = 0.4 * m_neutral * b * b;
        let iy = 0.2 * m_neutral * (a * a + b * b);
        let i_total = Matrix3::from_diagonal(&Vector3::new(ix, iy, iy));
        let sp: Matrix3<f64> = skew(&Vector3::from(eps_p_mid));
        let sb: Matrix3<f64> = skew(&Vector3::from(r_b));
        let i_s_m = i_total + m_p * sp * sp + eps_b_neutral * sb * sb;
        let mut i_s = [[0.0; 3]; 3];
        for (r, row) in i_s.iter_mut().enumerate() {
            for (col, v) in row.iter_mut().enumerate() {
                *v = i_s_m[(r, col)];
            }
        }
        let (k1, k2, kp) = crate::hydro::lamb_k_factors(a, b);
        let ma_diag = [
            m_neutral * k1,
            m_neutral * k2,
            m_neutral * k2,
            0.0,
            kp * iy,
            kp * iy,
        ];
        let mut m_a = [[0.0; 6]; 6];
        for i in 0..6 {
            m_a[i][i] = ma_diag[i];
        }
        let area = std::f64::consts::PI * b * b;
        let x_uu = 0.5 * rho * 0.4 * area;
        let y_vv = 0.5 * rho * 1.2 * diameter * length;
        let n_rr = 0.5 * rho * 1.2 * diameter * (a.powi(4) / 2.0);
        let k_restore = m_neutral * g * bg;
        let d_l = [
            (m_neutral + ma_diag[0]) / 20.0,
            (m_neutral + ma_diag[1]) / 5.0,
            (m_neutral + ma_diag[2]) / 5.0,
            2.0 * 0.3 * (k_restore * ix).sqrt(),
            2.0 * 0.5 * (k_restore * (iy + ma_diag[4])).sqrt(),
            (iy + ma_diag[5]) / 5.0,
        ];
        let d_q = [x_uu, y_vv, y_vv, 0.05, n_rr, n_rr];
        let mut prov = BTreeMap::new();
        let mut put = |k: &str, p: Provenance| {
            prov.insert(k.to_string(), p);
        };
        put("rho", estimated("standard sea water, 1025 kg/m³"));
        put("g", estimated("standard gravity, 9.81 m/s²"));
        put(
            "length",
            estimated("Fòlaga III is commonly described as about 2 m long (unconfirmed)"),
        );
        put(
            "diameter",
            published("eFòlaga+ simulator code and the Fòlaga papers: 0.155 m"),
        );
        put(
            "volume",
            estimated("∇ = (m_s + eps_b_max/2)/ρ: neutral buoyancy with the tank half full"),
        );
        put(
            "m_s",
            estimated("≈ 31 kg vehicle, neutrally buoyant at mid-ballast: m_s = 31 − eps_b_max/2"),
        );
        put(
            "Lambda",
            estimated(
                "Λ = m r_g − ε_b r_b − m_p ε_p at neutral, r_g = (0, 0, 0.02) m (COG 2 cm below COB: roll passively stable, Assumption 3)",
            ),
        );
        put(
            "I_s",
            estimated(
                "spheroid I_x = (2/5) m b², I_y = I_z = (1/5) m (a² + b²), a = L/2, b = D/2 (Fossen 2021 §8.4), minus the battery's and water's parallel-axis terms at neutral",
            ),
        );
        put("m_p", estimated("battery pack of order 8–10 kg: 9 kg"));
        put(
            "eps_p_mid",
            estimated("battery on the centre line, 2 cm below it (contributes to BG)"),
        );
        put(
            "eps_p_travel",
            estimated("±0.05 m: a full stroke in 0.1/0.0007 ≈ 143 s, 'about two minutes'"),
        );
        put(
            "r_b",
            estimated("tank near the bow, 0.6 m ahead of the COB, on the centre line"),
        );
        put(
            "eps_b_max",
            estimated("1 kg of water: a full stroke in 1/0.020 = 50 s, 'about a minute'"),
        );
        put(
            "eps_b_rate_max",
            published("Caiti & Calabrò, Sec. II (citing [1]): 0.020 kg/s"),
        );
        put(
            "eps_p_rate_max",
            published("Caiti & Calabrò, Sec. II (citing [1]): 0.0007 m/s"),
        );
        put("tau_servo_b", estimated("pump spin-up of about 2 s"));
        put(
            "tau_servo_p",
            estimated("lead-screw drive response of about 1 s"),
        );
        put(
            "M_A",
            estimated(
                "prolate spheroid, Lamb's k-factors (Fossen 2021 §8.4.2) for a = L/2, b = D/2, applied to the displaced mass ρ∇: diag(m k₁, m k₂, m k₂, 0, k′ I_y, k′ I_y)",
            ),
        );
        put(
            "D_l",
            estimated(
                "surge: (m + X_u̇)/20 s; sway/heave: (m + Y_v̇)/5 s; roll: 2·0.3·√(W·BG·I_x); pitch: 2·0.5·√(W·BG·(I_y + M_q̇)); yaw: (I_z + N_ṙ)/5 s",
            ),
        );
        put(
            "D_q",
            estimated(
                "surge ½ρ·0.4·πb²; sway/heave cross-flow ½ρ·1.2·D·L; pitch/yaw strip theory ½ρ·1.2·D·∫|x|³dx = ½ρ·1.2·D·a⁴/2; roll 0.05 (small)",
            ),
        );
        put(
            "tau_max",
            estimated(
                "the jets' reach: surge 20 N (the stern jet forward; > surge drag 18.6 N at 2 m/s), sway 8 N and yaw 5.6 N·m (2 × 4 N × 0.7 m) from the lateral pump pair; heave, roll, pitch not actuated by thrusters",
            ),
        );
        put(
            "jets",
            estimated(
                "the paper's 'jet-pump propulsion along the surge and sway axes': a stern jet at x = −L/2 (−8…20 N, reversible at ~40 % backward, 20 N/s) and lateral jets at x = ±0.7 m (±4 N each, 10 N/s); all on the centre line, so none acts in heave, roll or pitch",
            ),
        );
        put("provenance", estimated("this table"));
        VehicleParams {
            rho,
            g,
            length,
            diameter,
            volume,
            m_s,
            lambda,
            i_s,
            m_p,
            eps_p_mid,
            eps_p_travel: 0.05,
            r_b,
            eps_b_max,
            eps_b_rate_max: 0.020,
            eps_p_rate_max: 0.0007,
            tau_servo_b: 2.0,
            tau_servo_p: 1.0,
            m_a,
            d_l,
            d_q,
            tau_max: [20.0, 8.0, 0.0, 0.0, 0.0, 5.6],
            jets: crate::folaga_jets(length),
            provenance: prov,
        }
    }

    /// Parses and validates a parameter JSON document; `source_name` names it in errors.
    ///
    /// # Example
    /// ```
    /// use hauv_model::VehicleParams;
    /// let text = serde_json::to_string(&VehicleParams::folaga()).unwrap();
    /// let p = VehicleParams::from_json_str(&text, "inline").unwrap();
    /// assert_eq!(*p, VehicleParams::folaga());
    /// let bad = text.replace("\"m_p\":9.0", "\"m_p\":-9.0");
    /// let e = VehicleParams::from_json_str(&bad, "inline").unwrap_err();
    /// assert_eq!(e.field(), Some("m_p"));
    /// ```
    pub fn from_json_str(text: &str, source_name: &str) -> Result<ValidParams, ParamError> {
        from_json_str::<Self>(text, source_name)?.validated(source_name)
    }

    /// Reads, parses and validates a parameter file.
    ///
    /// # Example
    /// ```
    /// let e = hauv_model::VehicleParams::from_file(std::path::Path::new("/no/params.json")).unwrap_err();
    /// assert!(e.to_string().contains("/no/params.json"));
    /// ```
    pub fn from_file(path: &std::path::Path) -> Result<ValidParams, ParamError> {
        from_json_file::<Self>(path)?.validated(&path.display().to_string())
    }

    /// Ballast mass at which weight equals buoyancy, $\epsilon_b = \rho\nabla - m_s$ (may lie
    /// outside the tank range for a parameter set that cannot be trimmed).
    ///
    /// # Example
    /// ```
    /// let p = hauv_model::VehicleParams::folaga();
    /// assert!((p.eps_b_neutral() - 0.5).abs() < 1e-12); // half the 1 kg tank
    /// ```
    pub fn eps_b_neutral(&self) -> f64 {
        self.rho * self.volume - self.m_s
    }

    /// Admissible range of the battery's surge coordinate $x_p$.
    ///
    /// # Example
    /// ```
    /// let p = hauv_model::VehicleParams::folaga();
    /// let (lo, hi) = p.eps_p_x_range();
    /// assert_eq!(hi - lo, 2.0 * p.eps_p_travel);
    /// ```
    pub fn eps_p_x_range(&self) -> (f64, f64) {
        (
            self.eps_p_mid[0] - self.eps_p_travel,
            self.eps_p_mid[0] + self.eps_p_travel,
        )
    }

    /// The static inertia $I_s$ as a matrix.
    ///
    /// # Example
    /// ```
    /// let p = hauv_model::VehicleParams::folaga();
    /// assert_eq!(p.i_s_matrix()[(1, 1)], p.i_s[1][1]);
    /// ```
    pub fn i_s_matrix(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|r, c| self.i_s[r][c])
    }

    /// The added-mass matrix $M_A$ as a matrix.
    ///
    /// # Example
    /// ```
    /// let p = hauv_model::VehicleParams::folaga();
    /// let m = p.m_a_matrix();
    /// assert_eq!(m, m.transpose());
    /// ```
    pub fn m_a_matrix(&self) -> Matrix6<f64> {
        Matrix6::from_fn(|r, c| self.m_a[r][c])
    }

    /// Checks every validation rule, returning the parameters or the first violated rule with
    /// the field's name:
    ///
    /// - every number is finite;
    /// - `rho`, `g`, `length`, `diameter`, `volume`, `m_s`, `m_p`, `eps_p_travel`, `eps_b_max`,
    ///   the rate limits, the servo time constants and `D_l` are strictly positive; `D_q` and
    ///   `tau_max` are non-negative;
    /// - the hull has mass (`m_p < m_s`), the battery travel and the tank lie inside the hull, and
    ///   the tank's water volume is smaller than the displaced volume, which fits in the hull's
    ///   bounding cylinder $\pi (D/2)^2 L$;
    /// - a neutral trim is reachable: $\epsilon_b = \rho\nabla - m_s \in [0,$ `eps_b_max`$]$;
    /// - `I_s` is symmetric and the hull's centroidal inertia $I_s + S(\Lambda)^2/(m_s - m_p)$ is
    ///   positive definite, `M_A` is symmetric positive semidefinite. Together these make
    ///   $M(\epsilon) = M_{RB}(\epsilon) + M_A \succ 0$ for **every** admissible $\epsilon$:
    ///   $M_{RB}(\epsilon)$ is the hull's (positive definite) mass matrix plus the point-mass
    ///   matrices of the battery and the water, each positive semidefinite;
    /// - `provenance` names only existing fields.
    ///
    /// # Example
    /// ```
    /// let mut p = hauv_model::VehicleParams::folaga();
    /// p.m_a[0][1] = 1.0; // M_A no longer symmetric
    /// let e = p.validated("edited").unwrap_err();
    /// assert!(e.to_string().starts_with("edited: field `M_A"), "{e}");
    /// ```
    pub fn validated(self, source_name: &str) -> Result<ValidParams, ParamError> {
        validation::validate(&self, source_name)?;
        Ok(ValidParams(self))
    }
}

/// Parameters that passed every rule of [`VehicleParams::validated`] — the only thing a
/// [`crate::Plant`] is built from, so a plant never runs on a negative mass or an indefinite
/// $M_A$. Read the values through `Deref` (`p.m_s`); to change one, take the
/// [`VehicleParams`] out ([`ValidParams::into_inner`]), edit it and validate again.
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, VehicleParams};
/// let p = ValidParams::folaga();
/// assert_eq!(p.m_p, 9.0);
/// let mut edited = p.into_inner();
/// edited.m_p = -1.0;
/// assert!(edited.validated("edited").is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct ValidParams(VehicleParams);

impl ValidParams {
    /// The built-in Fòlaga set ([`VehicleParams::folaga`]), validated (a test checks that it
    /// passes; a failure here would be a bug in the built-in values, hence the panic).
    ///
    /// # Example
    /// ```
    /// let p = hauv_model::ValidParams::folaga();
    /// assert_eq!(*p, hauv_model::VehicleParams::folaga());
    /// ```
    pub fn folaga() -> Self {
        VehicleParams::folaga()
            .validated("built-in")
            .expect("the built-in Fòlaga parameters pass validation")
    }
    /// The parameters, to edit (and validate again).
    ///
    /// # Example
    /// ```
    /// let mut p = hauv_model::ValidParams::folaga().into_inner();
    /// p.d_l[0] *= 1.1;
    /// let p = p.validated("edited").unwrap();
    /// assert!(p.d_l[0] > hauv_model::VehicleParams::folaga().d_l[0]);
    /// ```
    pub fn into_inner(self) -> VehicleParams {
        self.0
    }
}

impl std::ops::Deref for ValidParams {
    type Target = VehicleParams;
    fn deref(&self) -> &VehicleParams {
        &self.0
    }
}

impl AsRef<VehicleParams> for ValidParams {
    fn as_ref(&self) -> &VehicleParams {
        &self.0
    }
}
