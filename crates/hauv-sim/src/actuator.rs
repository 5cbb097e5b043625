//! What turns the controller's demand into the plant's input, with what it needs: the mode of
//! [`Actuation`], holding its allocator in `allocation` mode — so that an allocation run
//! without an allocator cannot be built.

use crate::actuation::Actuation;
use crate::mission::Mission;
use hauv_alloc::{AllocInput, Allocation, Allocator};
use hauv_control::{ControlOutput, Measurement};
use hauv_model::{EpsCommand, PlantInput, Service, ValidParams};

/// The actuation of a run ([`Actuation`]), with the allocator of the `allocation` mode.
pub enum Actuator {
    /// The paper's Sec. V: τ_d in all six DOF, ε moved by the PI loops.
    Paper,
    /// The real jets, ballast and battery, through the allocation QP.
    Allocation(Box<Allocator>),
    /// τ_d in all six DOF, ε frozen.
    Ideal,
}

impl Actuator {
    /// The mission's actuation; the allocator built from its settings and the controller's
    /// sample time (both validated with the mission).
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{Actuation, Actuator, Mission};
    /// let a = Actuator::new(&Mission::sampling_real(), &hauv_model::ValidParams::folaga());
    /// assert_eq!(a.actuation(), Actuation::Allocation);
    /// ```
    pub fn new(mission: &Mission, params: &ValidParams) -> Self {
        match mission.actuation {
            Actuation::Paper => Actuator::Paper,
            Actuation::Ideal => Actuator::Ideal,
            Actuation::Allocation => Actuator::Allocation(Box::new(
                Allocator::new(params, mission.allocation, mission.controller.sample_time)
                    .expect("validated settings and sample time"),
            )),
        }
    }

    /// The mode.
    pub fn actuation(&self) -> Actuation {
        match self {
            Actuator::Paper => Actuation::Paper,
            Actuator::Allocation(_) => Actuation::Allocation,
            Actuator::Ideal => Actuation::Ideal,
        }
    }

    /// How the actuators serve each DOF, when they are the real ones (`None` in the idealised
    /// modes, where all six are pushed).
    pub fn services(&self) -> Option<[Service; 6]> {
        match self {
            Actuator::Allocation(a) => Some(a.services()),
            Actuator::Paper | Actuator::Ideal => None,
        }
    }

    /// The plant's input for the controller's output at measurement `m`, and the allocation
    /// behind it in `allocation` mode.
    pub fn actuate(
        &mut self,
        out: &ControlOutput,
        m: &Measurement,
    ) -> (PlantInput, Option<Allocation>) {
        match self {
            Actuator::Allocation(a) => {
                let al = a.allocate(&AllocInput {
                    tau_d: out.tau,
                    eta: m.eta,
                    eps: m.eps,
                });
                let u = PlantInput {
                    tau: al.achieved,
                    eps_cmd: al.eps_rate,
                };
                (u, Some(al))
            }
            Actuator::Ideal => (
                PlantInput {
                    tau: out.tau,
                    eps_cmd: EpsCommand::default(),
                },
                None,
            ),
            Actuator::Paper => (
                PlantInput {
                    tau: out.tau,
                    eps_cmd: out.eps_cmd,
                },
                None,
            ),
        }
    }
}
