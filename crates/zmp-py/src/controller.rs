//! `zmp.MomentumController` (paper eq. 14 with gain k) and its per-tick `zmp.StepResult`.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use serde::Deserialize;
use zmp_core::any::{AnyChain, AnyController};
use zmp_core::{
    Calibration, ControllerConfig, ControllerSettings, MomentumController as Core, TangentialForce,
    TickInput, TickOutput, any_n,
};

use crate::arrays::{Rows, Width, broadcast, chunked, output, rows};
use crate::errors::{self, Kind};
use crate::leg::Leg;
use crate::pickle;
use crate::shared::{Guard, Shared};
use crate::step_result::FIELDS;
pub use crate::step_result::StepResult;

fn tick<const N: usize>(
    c: &mut Core<f64, N>,
    q: &Rows,
    qd: &Rows,
    f: &Rows,
    torques: &Rows,
    k_ref: f64,
    i: usize,
) -> TickOutput<f64> {
    c.tick(&TickInput {
        q: q.arr(i),
        qd: qd.arr(i),
        corner_forces: f.arr(i),
        k_ref,
        torques: torques.arr(i),
    })
}

/// The momentum controller (paper Section 4, eq. 14 with gain k, our sign convention):
/// delta'_cmd = (g sum m_i x_i + k (K_Psi - K_ref)) / F_N, so that dK/dt = k (K_ref - K)
/// (eq. 15); the ZMP it asks for is clamped into the sole less a margin, and the ankle torque
/// tau = m_0 g x_0 - phi1 F_T - F_N delta' (eq. 6) saturated at the torque limit.
///
/// `MomentumController(leg, *, gain, phi1, sole_margin, torque_limit, min_normal_force, dt,
/// tangential_force, ft_cutoff, calibration_gain, calibration_offset)`; every keyword left out
/// takes zmp-core's default (`ControllerSettings::default`, resolved for the leg with a 1 ms
/// tick and a 2 N m torque limit, as `ControllerConfig::for_chain`):
///
/// - gain k (1/s), phi1 (m, depth of Psi below the ankle; default h), sole_margin (m),
///   torque_limit (N m), min_normal_force (N), dt (s, the tick period);
/// - tangential_force: "momentum_derivative" (F_T = dP_x/dt, low-pass at ft_cutoff Hz) or
///   "zero" (quasi-static F_T = 0);
/// - calibration_gain (N per raw unit, each finite and > 0) and calibration_offset (raw units,
///   finite), 4 each: the corner cells' f_k = gain_k (raw_k - offset_k);
/// - the additions to the paper's law, each a dict (`{}` for its defaults) or None (off):
///   posture (`x_ref` m, `rate` 1/s: K_ref from the lean), estimator (`angle_noise` rad,
///   `acceleration_noise` rad/s², `friction` {`coulomb` N m, `viscous` N m s/rad per joint,
///   `stiction_rate` rad/s} or None: the joint state from the dynamics, which then needs the
///   `torques` of `step`/`run`), observer (`rate` 1/s: the disturbance observer);
///   tangential_force="model" takes F_T from the estimator's dynamics;
/// - fault_detection: True (the default thresholds), False/None (off) or a dict of
///   thresholds (`cell_tolerance` N, `cell_relative`, `stale_time` s, `clear_time` s,
///   `max_angle_step` rad, `stale_motion` rad, `rate_cutoff` Hz): sensor-fault detection.
///
/// A refused configuration raises `zmp.ConfigError`, naming the keyword (a refused model
/// `zmp.ModelError`).
/// Pickling keeps the leg, the configuration and every filter's state: an unpickled
/// controller ticks on exactly as the original.
///
/// One controller may be used from several threads: each `step`, `run` or `reset` runs whole,
/// one at a time, in the order the threads get the lock (the others wait with the GIL
/// released).
#[pyclass(module = "zmp", frozen)]
pub struct MomentumController {
    ctl: Shared<AnyController<f64>>,
    /// The configuration in force (fixed at construction), a copy of the controller's.
    cfg: ControllerConfig<f64>,
    leg: Py<Leg>,
}

/// The keywords of `MomentumController` (and the dict of its `config`): zmp-core's
/// [`ControllerSettings`] with Python's flat form of the F_T source (`tangential_force`
/// and `ft_cutoff`), plus the host's parts (`dt`, the calibration). `None` is "left out".
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Keywords {
    gain: Option<f64>,
    phi1: Option<f64>,
    sole_margin: Option<f64>,
    torque_limit: Option<f64>,
    min_normal_force: Option<f64>,
    dt: Option<f64>,
    tangential_force: Option<Source>,
    ft_cutoff: Option<f64>,
    calibration_gain: Option<[f64; 4]>,
    calibration_offset: Option<[f64; 4]>,
    posture: Option<zmp_core::PostureConfig<f64>>,
    estimator: Option<zmp_core::EstimatorConfig<f64>>,
    observer: Option<zmp_core::ObserverConfig<f64>>,
    fault_detection: Option<FaultToggle>,
}

/// `fault_detection=True` (the default thresholds), `False` (off) or a dict of thresholds.
#[derive(Deserialize)]
#[serde(untagged)]
enum FaultToggle {
    Flag(bool),
    Table(zmp_core::FaultConfig<f64>),
}

/// `tangential_force="momentum_derivative"` or `"zero"`.
#[derive(Deserialize)]
#[serde(rename_all = "snake_case")]
enum Source {
    MomentumDerivative,
    Zero,
    Model,
}

/// The configuration of the keywords `kw` for `chain`: zmp-core's settings with their
/// defaults, resolved with the desktop tick period and torque limit when not given.
fn parse_config(chain: &AnyChain<f64>, kw: &Bound<'_, PyDict>) -> PyResult<ControllerConfig<f64>> {
    let kw: Keywords = errors::from_python(kw, Kind::Config, "controller")?;
    let defaults = ControllerSettings::<f64>::default();
    let tangential_force = match (kw.tangential_force, kw.ft_cutoff) {
        (Some(Source::Zero | Source::Model), Some(_)) => {
            return Err(errors::err(
                Kind::Config,
                "ft_cutoff is only used with tangential_force=\"momentum_derivative\"",
            ));
        }
        (Some(Source::Zero), None) => TangentialForce::Zero,
        (Some(Source::Model), None) => TangentialForce::Model,
        (_, Some(cutoff)) => TangentialForce::MomentumDerivative { cutoff },
        (_, None) => TangentialForce::default(),
    };
    let settings = ControllerSettings {
        gain: kw.gain.unwrap_or(defaults.gain),
        phi1: kw.phi1,
        sole_margin: kw.sole_margin.unwrap_or(defaults.sole_margin),
        torque_limit: kw.torque_limit,
        min_normal_force: kw.min_normal_force.unwrap_or(defaults.min_normal_force),
        tangential_force,
        posture: kw.posture,
        estimator: kw.estimator,
        observer: kw.observer,
        fault_detection: match kw.fault_detection {
            Some(FaultToggle::Flag(on)) => on.then(zmp_core::FaultConfig::default),
            Some(FaultToggle::Table(t)) => Some(t),
            None => None,
        },
    };
    let identity = Calibration::identity();
    if let Some(gains) = kw.calibration_gain {
        // A cell's gain converts its raw reading into newtons (f_k = gain_k (raw_k - offset_k)):
        // zero would read every load as none, a negative one a push as a pull. zmp-core checks
        // only finiteness.
        if let Some((k, g)) = gains
            .iter()
            .enumerate()
            .find(|(_, g)| !(g.is_finite() && **g > 0.0))
        {
            return Err(errors::err(
                Kind::Config,
                format!(
                    "`calibration_gain[{k}]` is {g}: each cell's gain (N per raw unit) must be finite and > 0"
                ),
            ));
        }
    }
    let calibration = Calibration {
        gain: kw.calibration_gain.unwrap_or(identity.gain),
        offset: kw.calibration_offset.unwrap_or(identity.offset),
    };
    Ok(settings.resolve(
        chain.foot(),
        kw.dt.unwrap_or(ControllerConfig::<f64>::DESKTOP_DT),
        calibration,
        ControllerConfig::<f64>::DESKTOP_TORQUE_LIMIT,
    ))
}

impl MomentumController {
    fn build(leg: Py<Leg>, kw: &Bound<'_, PyDict>) -> PyResult<Self> {
        let chain = leg.get().chain;
        let cfg = parse_config(&chain, kw)?;
        let ctl = AnyController::new(chain, cfg).map_err(errors::config)?;
        Ok(Self {
            cfg: *ctl.config(),
            ctl: Shared::new(ctl),
            leg,
        })
    }

    /// The controller, locked for this call.
    fn lock(&self, py: Python<'_>) -> PyResult<Guard<'_, AnyController<f64>>> {
        self.ctl.lock(py, "this MomentumController")
    }

    fn n(&self) -> usize {
        self.leg.get().chain.n()
    }

    /// The `torques` argument as rows of n (zeros when not given).
    fn torques(&self, torques: Option<&Bound<'_, PyAny>>) -> PyResult<Rows> {
        let n = self.n();
        match torques {
            Some(t) if !t.is_none() => rows(t, Width::Vector(n), "torques"),
            _ => Ok(Rows::single(&vec![0.0; n], "torques")),
        }
    }
}

#[pymethods]
impl MomentumController {
    #[new]
    #[pyo3(signature = (leg, **config))]
    fn py_new(py: Python<'_>, leg: Py<Leg>, config: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        errors::guard(|| {
            let empty = PyDict::new(py);
            Self::build(leg, config.unwrap_or(&empty))
        })
    }

    /// A controller for `leg` from a configuration dict as returned by `config`.
    #[staticmethod]
    fn from_config(leg: Py<Leg>, config: &Bound<'_, PyDict>) -> PyResult<Self> {
        errors::guard(|| Self::build(leg, config))
    }

    /// Unpickling: the controller of `from_config` with its filter state restored (`state`:
    /// zmp-core's `FilterState` as a dict, the joint estimate padded to 6 joints), checked
    /// against the pickle's `version` and `digest` (see `pickle.rs`).
    #[staticmethod]
    fn _from_state(
        py: Python<'_>,
        leg: Py<Leg>,
        config: &Bound<'_, PyDict>,
        state: &Bound<'_, PyAny>,
        version: &Bound<'_, PyAny>,
        digest: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        errors::guard(|| {
            let this = Self::build(leg, config)?;
            let state = errors::from_python_finite(state, Kind::Config, "filter state")?;
            let expected = pickle::digest(&this.leg.get().dict(), &this.cfg, &state)?;
            pickle::check(version, digest, expected)?;
            this.lock(py)?.set_filter_state(state);
            Ok(this)
        })
    }

    /// The leg the controller uses.
    #[getter]
    fn leg(&self, py: Python<'_>) -> Py<Leg> {
        self.leg.clone_ref(py)
    }

    /// The configuration in force as a dict (the keywords of the constructor), SI units.
    #[getter]
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        errors::guard(|| {
            let c = self.cfg;
            let d = PyDict::new(py);
            d.set_item("gain", c.gain)?;
            d.set_item("phi1", c.phi1)?;
            d.set_item("sole_margin", c.sole_margin)?;
            d.set_item("torque_limit", c.torque_limit)?;
            d.set_item("min_normal_force", c.min_normal_force)?;
            d.set_item("dt", c.dt)?;
            match c.tangential_force {
                TangentialForce::Zero => d.set_item("tangential_force", "zero")?,
                TangentialForce::Model => d.set_item("tangential_force", "model")?,
                TangentialForce::MomentumDerivative { cutoff } => {
                    d.set_item("tangential_force", "momentum_derivative")?;
                    d.set_item("ft_cutoff", cutoff)?;
                }
            }
            d.set_item("calibration_gain", c.calibration.gain.to_vec())?;
            d.set_item("calibration_offset", c.calibration.offset.to_vec())?;
            d.set_item("posture", pythonize::pythonize(py, &c.posture)?)?;
            d.set_item("estimator", pythonize::pythonize(py, &c.estimator)?)?;
            d.set_item("observer", pythonize::pythonize(py, &c.observer)?)?;
            d.set_item(
                "fault_detection",
                pythonize::pythonize(py, &c.fault_detection)?,
            )?;
            Ok(d)
        })
    }

    /// Forgets the F_T filter state, as after power-up.
    fn reset(&self, py: Python<'_>) -> PyResult<()> {
        errors::guard(|| {
            self.lock(py)?.reset();
            Ok(())
        })
    }

    /// One control tick (paper eq. 14). q (rad) and qd (rad/s): the n encoder angles and
    /// rates; corner_forces: the 4 raw corner cell readings (calibrated by the
    /// configuration, N); k_ref: the momentum reference K_ref, N m s; torques (N m, (n,),
    /// default zeros): the joint torques commanded over the last hold, read by the estimator.
    /// NaN or inf inputs are allowed and give the safe zero torque with `invalid_*` flags.
    /// Returns a `StepResult`.
    #[pyo3(signature = (q, qd, corner_forces, k_ref = 0.0, torques = None))]
    fn step(
        &self,
        py: Python<'_>,
        q: &Bound<'_, PyAny>,
        qd: &Bound<'_, PyAny>,
        corner_forces: &Bound<'_, PyAny>,
        k_ref: f64,
        torques: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<StepResult> {
        errors::guard(|| {
            let n = self.n();
            let q = rows(q, Width::Vector(n), "q")?;
            let qd = rows(qd, Width::Vector(n), "qd")?;
            let f = rows(corner_forces, Width::Vector(4), "corner_forces")?;
            let tau = self.torques(torques)?;
            if broadcast(&[q.view(), qd.view(), f.view(), tau.view()])?.is_some() {
                return Err(errors::input(
                    "step() takes one tick: q, qd of shape (n,) and corner_forces of shape (4,); use run() for a trajectory",
                ));
            }
            let out = any_n!(&mut *self.lock(py)?, c => tick(c, &q, &qd, &f, &tau, k_ref, 0));
            Ok(out.into())
        })
    }

    /// Runs the controller tick by tick over a trajectory of sensor readings, in Rust (the
    /// GIL released for long runs), continuing from the current state. q (rad), qd (rad/s):
    /// (T, n); corner_forces (N): (T, 4); k_ref (N m s): a float or (T,); torques (N m):
    /// (n,) or (T, n), the torques commanded over the hold before each tick (default zeros).
    /// Returns a dict of (T,) float arrays named as the `StepResult` fields, `status` as
    /// uint32.
    #[pyo3(signature = (q, qd, corner_forces, k_ref = None, torques = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        corner_forces: &Bound<'py, PyAny>,
        k_ref: Option<&Bound<'py, PyAny>>,
        torques: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        errors::guard(|| {
            let n = self.n();
            let q = rows(q, Width::Vector(n), "q")?;
            let qd = rows(qd, Width::Vector(n), "qd")?;
            let f = rows(corner_forces, Width::Vector(4), "corner_forces")?;
            let k = match k_ref {
                Some(k) if !k.is_none() => rows(k, Width::Scalar, "k_ref")?,
                _ => Rows::single(&[0.0], "k_ref"),
            };
            let tau = self.torques(torques)?;
            let t = match broadcast(&[q.view(), qd.view(), f.view(), k.view(), tau.view()])? {
                Some(t) if q.batch.is_some() && qd.batch.is_some() && f.batch.is_some() => t,
                _ => {
                    return Err(errors::input(
                        "run() takes trajectories: q, qd of shape (T, n), corner_forces of shape (T, 4); use step() for one tick",
                    ));
                }
            };
            // The run works on a copy, written back at the end: an interrupted run (Ctrl-C) leaves
            // the controller as it was.
            let mut guard = self.lock(py)?;
            let mut ctl = *guard;
            let mut values = vec![0.0; t * FIELDS.len()];
            let mut status = vec![0u32; t];
            chunked(py, t, |range| {
                let (a, b) = (range.start, range.end);
                let rows = values.get_mut(a * FIELDS.len()..b * FIELDS.len());
                let bits = status.get_mut(a..b);
                let (Some(rows), Some(bits)) = (rows, bits) else {
                    return;
                };
                for ((i, chunk), s) in range
                    .zip(rows.chunks_exact_mut(FIELDS.len()))
                    .zip(bits.iter_mut())
                {
                    let o = any_n!(&mut ctl, c => tick(c, &q, &qd, &f, &tau, k.scalar(i), i));
                    chunk.copy_from_slice(&o.values());
                    *s = o.status.bits();
                }
            })?;
            *guard = ctl;
            drop(guard);
            let d = PyDict::new(py);
            for (j, name) in FIELDS.iter().enumerate() {
                let column: Vec<f64> = values.chunks_exact(FIELDS.len()).map(|r| r[j]).collect();
                d.set_item(*name, output(py, Some(t), &[], column)?)?;
            }
            d.set_item("status", numpy::PyArray1::from_vec(py, status))?;
            Ok(d)
        })
    }

    fn __reduce__<'py>(
        slf: &Bound<'py, Self>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        errors::guard(|| {
            let py = slf.py();
            let this = slf.get();
            let ctor = py.get_type::<Self>().getattr("_from_state")?;
            let state = this.lock(py)?.filter_state();
            let digest = pickle::digest(&this.leg.get().dict(), &this.cfg, &state)?;
            let args = PyTuple::new(
                py,
                [
                    this.leg.clone_ref(py).into_any().into_bound(py),
                    this.config(py)?.into_any(),
                    pythonize::pythonize(py, &state)?,
                    pickle::VERSION.into_pyobject(py)?.into_any(),
                    digest.into_pyobject(py)?.into_any(),
                ],
            )?;
            Ok((ctor, args))
        })
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        errors::guard(|| Ok(format!("MomentumController({})", self.config(py)?.repr()?)))
    }
}
