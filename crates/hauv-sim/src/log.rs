//! The time series of a run.

use hauv_control::{ControlOutput, RefPoint};
use hauv_model::PlantState;
use nalgebra::Vector6;

/// One logged sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Time \[s\].
    pub t: f64,
    /// $\eta$.
    pub eta: Vector6<f64>,
    /// $\eta_d$.
    pub eta_d: Vector6<f64>,
    /// $\tilde\eta$.
    pub eta_tilde: Vector6<f64>,
    /// $\dot{\tilde\eta}$.
    pub eta_tilde_dot: Vector6<f64>,
    /// $\nu$.
    pub nu: Vector6<f64>,
    /// Battery position along x \[m\].
    pub eps_p: f64,
    /// Ballast water \[kg\].
    pub eps_b: f64,
    /// Battery speed \[m/s\].
    pub eps_p_dot: f64,
    /// Ballast rate \[kg/s\].
    pub eps_b_dot: f64,
    /// $z_1$.
    pub z1: Vector6<f64>,
    /// $z_2$.
    pub z2: Vector6<f64>,
    /// $\beta$, row-major 6 × L.
    pub beta: Vec<f64>,
    /// $\tau$.
    pub tau: Vector6<f64>,
    /// $\mathcal F$.
    pub fuzzy: Vector6<f64>,
    /// The disturbance the controller's model sees, $\tau - (\hat M\dot\nu + \hat C\nu + \hat D\nu + \hat g + \hat T\dot\epsilon)$.
    pub d: Vector6<f64>,
    /// Which DOF an actuator serves (the Lyapunov bookkeeping's: $V_1$, $V_2$ and the
    /// right-hand sides run over them; all six in the `paper` and `ideal` modes).
    pub actuated: [bool; 6],
    /// $V_1$ over the actuated DOF.
    pub v1: f64,
    /// $\tfrac12 z_2^T\hat M z_2$ over the actuated DOF.
    pub v2: f64,
    /// The passive DOF's share, internal dynamics outside the argument
    /// ([`hauv_control::ControlOutput::v_internal`]).
    pub v_internal: f64,
    /// Right-hand side of Eq. 9.
    pub rhs9: f64,
    /// Right-hand side of Eq. 12 without the $\tilde\beta$ term (which needs the unknown $\beta^*$).
    pub rhs12: f64,
    /// Right-hand side of Eq. 15 with $\omega_i = |\mathcal F_i - d_i|$.
    pub rhs15: f64,
    /// Right-hand side of Eq. 16, $\|z\|(\varphi - \varrho\|z\|)$, $\varphi = 6\max_i\omega_i$.
    pub rhs16: f64,
    /// Any thruster-actuated DOF beyond its limit.
    pub saturated: bool,
    /// ε-loop saturation (depth, pitch).
    pub eps_saturated: (bool, bool),
    /// The generalised force the plant actually received: $\tau_d$ (`paper`, `ideal`) or
    /// $B u$ (`allocation`).
    pub tau_applied: Vector6<f64>,
    /// Jet thrusts (`allocation` only; zero otherwise) \[N\].
    pub thrust: [f64; 3],
    /// ε-rate commands sent to the servos (battery, ballast).
    pub eps_cmd: [f64; 2],
    /// $\tau_d - B u$ (`allocation` only; zero otherwise).
    pub unmet: Vector6<f64>,
    /// The part of $\tau_d$ the actuators could not deliver, as the anti-windup read it
    /// ([`hauv_alloc::Allocation::shortfall`]; zero outside `allocation`).
    pub shortfall: Vector6<f64>,
    /// The allocation fell back to clipped least squares, or clarabel's iterate had to be
    /// clamped into the box by more than 10⁻⁶, at this sample.
    pub flagged: bool,
    /// clarabel solved this sample at reduced accuracy (`AlmostSolved`, used).
    pub almost_solved: bool,
    /// How far clarabel's raw iterate lay outside the box (scaled units; 0 outside `allocation`).
    pub box_excess: f64,
    /// Integral components the anti-windup held at this sample (earth frame).
    pub held_integral: [bool; 6],
    /// DOF whose consequents β the anti-windup held (passive DOF included).
    pub held_beta: [bool; 6],
}

impl Record {
    /// Builds a record from the controller's output and the plant state.
    pub fn new(
        t: f64,
        r: &RefPoint,
        x: &PlantState,
        o: &ControlOutput,
        beta: &[f64],
        d: &Vector6<f64>,
        tau_max: &[f64; 6],
    ) -> Self {
        // ω_i: the approximation error the proof assumes bounded, |F_i − d_i| (F in place of F*)
        let omega = (o.fuzzy - d).abs();
        Record {
            t,
            eta: x.eta,
            eta_d: r.eta,
            eta_tilde: o.eta_tilde,
            eta_tilde_dot: o.eta_tilde_dot,
            nu: x.nu,
            eps_p: x.eps.p.x,
            eps_b: x.eps.b,
            eps_p_dot: x.eps_dot.p.x,
            eps_b_dot: x.eps_dot.b,
            z1: o.z1,
            z2: o.z2,
            beta: beta.to_vec(),
            tau: o.tau,
            fuzzy: o.fuzzy,
            d: *d,
            actuated: o.actuated,
            v1: o.v1,
            v2: o.v2,
            v_internal: o.v_internal,
            rhs9: o.rhs9,
            rhs12: o.rhs12(d),
            rhs15: o.rhs15(&omega),
            rhs16: o.rhs16(&omega),
            saturated: (0..6).any(|i| tau_max[i] > 0.0 && o.tau[i].abs() > tau_max[i]),
            eps_saturated: o.eps_saturated,
            tau_applied: o.tau,
            thrust: [0.0; 3],
            eps_cmd: [o.eps_cmd.p_rate, o.eps_cmd.b_rate],
            unmet: Vector6::zeros(),
            shortfall: Vector6::zeros(),
            flagged: false,
            almost_solved: false,
            box_excess: 0.0,
            held_integral: [false; 6],
            held_beta: [false; 6],
        }
    }

    /// $(z_1, z_2)$ over the actuated DOF, stacked: the $z$ the Lyapunov argument covers
    /// (the passive DOF's entries zero).
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{ClosedLoop, Mission};
    /// let mut cl = ClosedLoop::new(&Mission::sampling_real(), &hauv_model::ValidParams::folaga());
    /// let mut rec = cl.step(true).unwrap().unwrap();
    /// rec.z1[3] = 1.0; // roll: passive on the Fòlaga
    /// assert_eq!(rec.z_actuated()[3], 0.0);
    /// ```
    pub fn z_actuated(&self) -> nalgebra::SVector<f64, 12> {
        self.z_where(true)
    }
    /// $(z_1, z_2)$ over the passive DOF, stacked (zero when every DOF is actuated).
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{ClosedLoop, Mission};
    /// let mut cl = ClosedLoop::new(&Mission::sampling(), &hauv_model::ValidParams::folaga());
    /// let rec = cl.step(true).unwrap().unwrap();
    /// assert_eq!(rec.z_internal().norm(), 0.0); // the paper's mode: all six actuated
    /// ```
    pub fn z_internal(&self) -> nalgebra::SVector<f64, 12> {
        self.z_where(false)
    }

    /// $(z_1, z_2)$ stacked, kept where the DOF's `actuated` flag equals `actuated`.
    fn z_where(&self, actuated: bool) -> nalgebra::SVector<f64, 12> {
        nalgebra::SVector::<f64, 12>::from_fn(|j, _| {
            let (v, i) = if j < 6 {
                (&self.z1, j)
            } else {
                (&self.z2, j - 6)
            };
            if self.actuated[i] == actuated {
                v[i]
            } else {
                0.0
            }
        })
    }
}

impl Record {
    /// Whether every number of the record is finite (a record that is not is never logged).
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{ClosedLoop, Mission};
    /// let m = Mission::sampling();
    /// let mut cl = ClosedLoop::new(&m, &hauv_model::ValidParams::folaga());
    /// let mut rec = cl.step(true).unwrap().unwrap();
    /// assert!(rec.is_finite());
    /// rec.nu[0] = f64::NAN;
    /// assert!(!rec.is_finite());
    /// ```
    pub fn is_finite(&self) -> bool {
        // 0·x is ±0 for a finite x and NaN for ±∞ and NaN: the record is finite when these
        // products sum to 0, with no branch per number (~120, at every logged sample). `vecs`
        // is an array of Vector6, so the six lanes of `acc` meet every element of each (the
        // plant's `all_finite` over slices, called here, cost 60 % more instructions).
        let vecs = [
            &self.eta,
            &self.eta_d,
            &self.eta_tilde,
            &self.eta_tilde_dot,
            &self.nu,
            &self.z1,
            &self.z2,
            &self.tau,
            &self.fuzzy,
            &self.d,
            &self.tau_applied,
            &self.unmet,
            &self.shortfall,
        ];
        let mut acc = [0.0f64; 6];
        for v in vecs {
            for (a, x) in acc.iter_mut().zip(v.iter()) {
                *a += x * 0.0;
            }
        }
        let scalars = [
            self.t,
            self.eps_p,
            self.eps_b,
            self.eps_p_dot,
            self.eps_b_dot,
            self.v1,
            self.v2,
            self.v_internal,
            self.box_excess,
            self.rhs9,
            self.rhs12,
            self.rhs15,
            self.rhs16,
        ];
        let rest = self
            .beta
            .iter()
            .chain(&self.thrust)
            .chain(&self.eps_cmd)
            .chain(&scalars)
            .fold(0.0, |a, x| a + x * 0.0);
        acc.iter().sum::<f64>() + rest == 0.0
    }
}

/// The logged time series.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Log {
    /// Records in time order.
    pub records: Vec<Record>,
}

impl Log {
    /// The columns of the time series, in the order of [`Record::values`]: the header of
    /// `timeseries.csv` and the keys of the Python package's `simulate()["timeseries"]`.
    /// `beta{i}_{j}` (rule `j` of DOF `i`) takes the rule count of the first record.
    ///
    /// # Example
    /// ```
    /// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
    /// let names = run.log.column_names();
    /// assert_eq!(names[0], "t");
    /// assert_eq!(names.len(), run.log.records[0].values().len());
    /// ```
    pub fn column_names(&self) -> Vec<String> {
        let l = self.records.first().map(|r| r.beta.len() / 6).unwrap_or(0);
        let six = |p: &str| -> Vec<String> { (1..=6).map(|i| format!("{p}{i}")).collect() };
        let mut header: Vec<String> = vec!["t".into()];
        for p in ["eta", "eta_d", "nu"] {
            header.extend(six(p));
        }
        header.extend(["eps_p", "eps_b", "eps_p_dot", "eps_b_dot"].map(String::from));
        header.extend(six("z1_"));
        header.extend(six("z2_"));
        for i in 1..=6 {
            for j in 1..=l {
                header.push(format!("beta{i}_{j}"));
            }
        }
        header.extend(six("tau"));
        header.extend(["V1", "V2", "V", "rhs9", "rhs12", "rhs15", "rhs16"].map(String::from));
        header.extend(six("d"));
        header.extend(six("F"));
        header.extend(six("tau_applied"));
        header
            .extend(["thrust1", "thrust2", "thrust3", "eps_p_cmd", "eps_b_cmd"].map(String::from));
        header.extend(six("unmet"));
        header.push("flagged".into());
        header.extend(["V_internal", "almost_solved", "box_excess"].map(String::from));
        header.extend(six("shortfall"));
        header.extend(six("held_integral"));
        header.extend(six("held_beta"));
        header
    }
}

impl Record {
    /// The record's numbers in the order of [`Log::column_names`], flags as 0 or 1 and −0
    /// written as 0.
    ///
    /// # Example
    /// ```
    /// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
    /// let r = &run.log.records[1];
    /// assert_eq!(r.values()[0], r.t);
    /// ```
    pub fn values(&self) -> Vec<f64> {
        let r = self;
        let bit = |b: bool| if b { 1.0 } else { 0.0 };
        let mut row: Vec<f64> = vec![r.t];
        row.extend(r.eta.iter().chain(r.eta_d.iter()).chain(r.nu.iter()));
        row.extend([r.eps_p, r.eps_b, r.eps_p_dot, r.eps_b_dot]);
        row.extend(r.z1.iter().chain(r.z2.iter()));
        row.extend(&r.beta);
        row.extend(r.tau.iter());
        row.extend([r.v1, r.v2, r.v1 + r.v2, r.rhs9, r.rhs12, r.rhs15, r.rhs16]);
        row.extend(r.d.iter().chain(r.fuzzy.iter()));
        row.extend(r.tau_applied.iter());
        row.extend(r.thrust.iter().chain(&r.eps_cmd));
        row.extend(r.unmet.iter());
        row.push(bit(r.flagged));
        row.extend([r.v_internal, bit(r.almost_solved), r.box_excess]);
        row.extend(r.shortfall.iter());
        row.extend(r.held_integral.map(bit).iter().chain(&r.held_beta.map(bit)));
        for x in &mut row {
            *x += 0.0; // −0 → 0
        }
        row
    }
}

#[cfg(test)]
mod tests {
    use crate::{ClosedLoop, Mission};

    /// A run keeps a record every `sim.log_every` seconds from t = 0 (every 25th controller
    /// sample at 2 Hz and 50 Hz): the short mission's 74.8 s give 150 records 0.5 s apart.
    #[test]
    fn a_run_logs_every_log_every_seconds() {
        let (m, _, run) = crate::doc_fixture::short_run();
        let recs = &run.log.records;
        assert_eq!(recs[0].t, 0.0);
        let n = (run.t_end / m.sim.log_every).floor() as usize + 1;
        assert_eq!(recs.len(), n, "t_end = {}", run.t_end);
        for w in recs.windows(2) {
            // t accumulates 25 sample times a record: rounding of a few ulps of 75 s
            assert!(
                (w[1].t - w[0].t - m.sim.log_every).abs() < 1e-9,
                "{}",
                w[1].t
            );
        }
    }

    /// Each column of [`super::Log::column_names`] holds the field its name says (read here
    /// field by field, not through `values`), flags as 0/1, −0 as +0; the row is as long as
    /// the header for every record.
    #[test]
    fn each_column_holds_the_field_it_names() {
        let mut cl = ClosedLoop::new(&Mission::sampling(), &hauv_model::ValidParams::folaga());
        let mut log = super::Log::default();
        for _ in 0..40 {
            if let Some(r) = cl.step(true).unwrap() {
                log.records.push(r);
            }
        }
        let mut r = log.records.last().unwrap().clone();
        r.flagged = true;
        r.held_beta[4] = true;
        r.eta_d[1] = -0.0;
        r.v1 = 0.25;
        r.v2 = 0.5;
        log.records.push(r.clone());
        let names = log.column_names();
        let l = r.beta.len() / 6;
        assert!(l > 1, "more than one rule per DOF");
        assert_eq!(
            names.len(),
            1 + 18 + 4 + 12 + 6 * l + 6 + 7 + 12 + 6 + 5 + 6 + 1 + 3 + 18
        );
        for rec in &log.records {
            assert_eq!(rec.values().len(), names.len());
        }
        let v = r.values();
        let bit = |b: bool| f64::from(u8::from(b));
        let mut want = std::collections::HashMap::new();
        want.insert("t".to_string(), r.t);
        for i in 0..6 {
            let k = i + 1;
            for (p, x) in [
                ("eta", r.eta[i]),
                ("eta_d", r.eta_d[i]),
                ("nu", r.nu[i]),
                ("z1_", r.z1[i]),
                ("z2_", r.z2[i]),
                ("tau", r.tau[i]),
                ("d", r.d[i]),
                ("F", r.fuzzy[i]),
                ("tau_applied", r.tau_applied[i]),
                ("unmet", r.unmet[i]),
                ("shortfall", r.shortfall[i]),
                ("held_integral", bit(r.held_integral[i])),
                ("held_beta", bit(r.held_beta[i])),
            ] {
                want.insert(format!("{p}{k}"), x);
            }
            for j in 0..l {
                want.insert(format!("beta{k}_{}", j + 1), r.beta[i * l + j]);
            }
        }
        for (n, x) in [
            ("eps_p", r.eps_p),
            ("eps_b", r.eps_b),
            ("eps_p_dot", r.eps_p_dot),
            ("eps_b_dot", r.eps_b_dot),
            ("V1", 0.25),
            ("V2", 0.5),
            ("V", 0.75),
            ("rhs9", r.rhs9),
            ("rhs12", r.rhs12),
            ("rhs15", r.rhs15),
            ("rhs16", r.rhs16),
            ("thrust1", r.thrust[0]),
            ("thrust2", r.thrust[1]),
            ("thrust3", r.thrust[2]),
            ("eps_p_cmd", r.eps_cmd[0]),
            ("eps_b_cmd", r.eps_cmd[1]),
            ("flagged", 1.0),
            ("V_internal", r.v_internal),
            ("almost_solved", bit(r.almost_solved)),
            ("box_excess", r.box_excess),
        ] {
            want.insert(n.to_string(), x);
        }
        assert_eq!(want.len(), names.len(), "every column named once");
        for (n, x) in names.iter().zip(&v) {
            assert_eq!(x.to_bits(), (want[n] + 0.0).to_bits(), "column {n}");
        }
        assert_eq!(want["held_beta5"], 1.0);
        let k = names.iter().position(|n| n == "eta_d2").unwrap();
        assert!(v[k] == 0.0 && v[k].is_sign_positive(), "−0 is written as 0");
        assert!(
            super::Log::default()
                .column_names()
                .iter()
                .all(|n| !n.starts_with("beta"))
        );
    }

    /// A record is finite until any one of its numbers is not: one from each group of
    /// fields (vectors, β, thrusts, ε commands, scalars), each spoiled alone.
    #[test]
    fn one_non_finite_number_anywhere_makes_a_record_non_finite() {
        let mut cl = ClosedLoop::new(&Mission::sampling(), &hauv_model::ValidParams::folaga());
        let good = cl.step(true).unwrap().expect("recorded");
        assert!(good.is_finite());
        type Spoil = fn(&mut super::Record);
        let spoil: [Spoil; 9] = [
            |r| r.eta[2] = f64::NAN,
            |r| r.unmet[5] = f64::INFINITY,
            |r| r.d[0] = f64::NAN,
            |r| r.beta[0] = f64::NAN,
            |r| r.thrust[2] = f64::INFINITY,
            |r| r.eps_cmd[1] = f64::NAN,
            |r| r.t = f64::NAN,
            |r| r.rhs16 = f64::NEG_INFINITY,
            |r| r.eps_b_dot = f64::NAN,
        ];
        for (k, f) in spoil.iter().enumerate() {
            let mut r = good.clone();
            f(&mut r);
            assert!(!r.is_finite(), "spoil {k}");
        }
    }
}
