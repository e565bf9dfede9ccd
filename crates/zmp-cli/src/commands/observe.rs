//! The observer of a run from the command line, shared by `zmp run` and `zmp sweep`: a
//! progress bar (on a terminal), the stop flag that Ctrl-C, SIGTERM or SIGHUP set (the
//! `ctrlc` crate's `termination` feature installs the one handler for all three), and the
//! samples kept for the plots.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::ProgressBar;

use crate::plots;
use zmp_scenario::runner::Decimated;
use zmp_scenario::{Flow, Observer, Tick};

/// The most samples kept for the plots, whatever the run's length ([`plots::MAX_POINTS`],
/// about 3 MB of samples). A bounded buffer rather than the log read back: reading a log
/// into columns costs memory in proportion to its length again, and a second pass over the
/// file.
pub const PLOT_SAMPLES: usize = plots::MAX_POINTS;

/// A progress bar (on a terminal), the Ctrl-C flag and the samples kept for the plots.
pub struct Progress {
    /// Ticks done of the run (hidden off a terminal, and for each run of a sweep).
    pub bar: ProgressBar,
    /// Set by the signal handler of [`stop_flag`]: the run stops at its next tick.
    pub stop: Arc<AtomicBool>,
    /// `None` with `--no-plots`.
    pub plot: Option<Decimated>,
}

impl Observer for Progress {
    fn start(&mut self, total: u64) {
        self.bar.set_length(total);
        if let Some(plot) = &mut self.plot {
            *plot = Decimated::new(total, PLOT_SAMPLES);
        }
    }

    fn tick(&mut self, tick: &Tick<'_>) -> Flow {
        self.bar.set_position(tick.done);
        if let Some(plot) = &mut self.plot {
            plot.push(tick.done, tick.sample);
        }
        if self.stop.load(Ordering::Relaxed) {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

/// A flag set by SIGINT, SIGTERM and SIGHUP (the handler is installed here). A second
/// handler cannot be installed in one process; ignoring that is safe, as each command
/// installs one.
pub fn stop_flag() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
    stop
}
