//! Sensor models: the corner force cells (FSR) and the joint encoders, plus the seeded PRNG.

use crate::config::{EncoderConfig, FsrConfig};

/// A small deterministic PRNG (SplitMix64) with Gaussian draws (Box–Muller). The same seed
/// gives the same sequence on every platform.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    spare: Option<f64>,
}

impl Rng {
    /// A generator seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed ^ 0x5DEE_CE66_D1CE_4E5B,
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `(0, 1]`.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn gaussian(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// One FlexiForce-like cell: `raw = (1 + gain_error) f_lagged + offset + noise`, saturated to
/// `[0, range]` and quantised by the ADC. Raw units are N (the factory scale).
#[derive(Clone, Debug)]
pub struct Fsr {
    ideal: bool,
    range: f64,
    /// The cell's gain `1 + e`.
    pub gain: f64,
    /// The cell's offset, N.
    pub offset: f64,
    noise: f64,
    alpha: f64,
    lsb: f64,
    lagged: f64,
}

impl Fsr {
    /// A cell with its errors drawn from `rng`, sampled every `dt` s.
    pub fn new(config: &FsrConfig, ideal: bool, dt: f64, rng: &mut Rng) -> Self {
        let gain = 1.0 + config.gain_error * rng.gaussian();
        let offset = config.offset * rng.gaussian();
        let alpha = if config.time_constant > 0.0 {
            1.0 - (-dt / config.time_constant).exp()
        } else {
            1.0
        };
        let lsb = if config.adc_bits > 0 {
            config.range / ((1u64 << config.adc_bits) - 1) as f64
        } else {
            0.0
        };
        Self {
            ideal,
            range: config.range,
            gain,
            offset,
            noise: config.noise,
            alpha,
            lsb,
            lagged: 0.0,
        }
    }

    /// The raw reading for a true force `force` (N) this tick; also `true` if saturated.
    pub fn read(&mut self, force: f64, rng: &mut Rng) -> (f64, bool) {
        if self.ideal {
            return (force, false);
        }
        self.lagged += self.alpha * (force - self.lagged);
        let noise = if self.noise > 0.0 {
            self.noise * rng.gaussian()
        } else {
            0.0
        };
        let value = self.gain * self.lagged + self.offset + noise;
        let saturated = value > self.range;
        let value = value.clamp(0.0, self.range);
        let value = if self.lsb > 0.0 {
            (value / self.lsb).round() * self.lsb
        } else {
            value
        };
        (value, saturated)
    }
}

/// An incremental encoder: the angle in whole counts, the rate by differencing through a
/// first-order low-pass filter.
#[derive(Clone, Debug)]
pub struct Encoder {
    ideal: bool,
    counts_per_rad: f64,
    alpha: f64,
    previous: Option<f64>,
    rate: f64,
}

impl Encoder {
    /// An encoder sampled every `dt` s.
    pub fn new(config: &EncoderConfig, ideal: bool, dt: f64) -> Self {
        let w = std::f64::consts::TAU * config.velocity_cutoff * dt;
        Self {
            ideal,
            counts_per_rad: f64::from(config.counts_per_rev) / std::f64::consts::TAU,
            alpha: w / (1.0 + w),
            previous: None,
            rate: 0.0,
        }
    }

    /// Counts per rad.
    pub fn counts_per_rad(&self) -> f64 {
        self.counts_per_rad
    }

    /// The measured `(angle, rate)` for the true angle and rate, sampled every `dt` s.
    pub fn read(&mut self, angle: f64, rate: f64, dt: f64) -> (f64, f64) {
        if self.ideal {
            return (angle, rate);
        }
        let counts = (angle * self.counts_per_rad).floor();
        let measured = counts / self.counts_per_rad;
        if let Some(previous) = self.previous {
            let raw = (measured - previous) / dt;
            self.rate += self.alpha * (raw - self.rate);
        }
        self.previous = Some(measured);
        (measured, self.rate)
    }
}

/// A DC servo with gear: current command from a torque command, a current limit and an
/// optional first-order current loop; the joint torque is `k_t N i`.
#[derive(Clone, Debug)]
pub struct Motor {
    torque_per_amp: f64,
    current_limit: f64,
    alpha: f64,
    current: f64,
}

impl Motor {
    /// A motor with torque constant × gear ratio `torque_per_amp` (N m/A), a current limit
    /// (A) and a current-loop time constant (s), stepped every `dt` s.
    pub fn new(torque_per_amp: f64, current_limit: f64, time_constant: f64, dt: f64) -> Self {
        let alpha = if time_constant > 0.0 {
            1.0 - (-dt / time_constant).exp()
        } else {
            1.0
        };
        Self {
            torque_per_amp,
            current_limit,
            alpha,
            current: 0.0,
        }
    }

    /// The joint torque limit, N m.
    pub fn torque_limit(&self) -> f64 {
        self.torque_per_amp * self.current_limit
    }

    /// Advances one tick under a torque command (N m): the applied joint torque (N m) and
    /// whether the command exceeded the current limit.
    pub fn update(&mut self, torque_command: f64) -> (f64, bool) {
        let wanted = torque_command / self.torque_per_amp;
        let command = wanted.clamp(-self.current_limit, self.current_limit);
        self.current += self.alpha * (command - self.current);
        (self.current * self.torque_per_amp, command != wanted)
    }
}
