//! A joint's drive seen from the motor: a gearbox of ratio N and efficiency η between the joint
//! and a motor with its rotor inertia, friction, torque constant and winding resistance.
//!
//! At every instant, from the joint's effort τ, velocity q̇ and acceleration q̈ (N·m, rad/s,
//! rad/s² for a revolute joint; N, m/s, m/s² for a prismatic one, whose "ratio" is then in
//! rad/m, a lead screw's 2π/lead):
//!
//! - motor speed ω = N q̇;
//! - motor torque τ_m = τ/(N η_d) where the motor drives the joint (τ q̇ ≥ 0: the power flows
//!   from the motor through the gearbox), τ η_b/N where the joint drives the motor back
//!   (τ q̇ < 0), plus (J_rotor + J_gear) N q̈ to accelerate the rotor and the gearbox's input,
//!   plus friction c_v ω + c_c sign(ω) (none at ω = 0);
//! - current I = τ_m / k_t and copper loss I² R, where k_t and R are given;
//! - mechanical power τ_m ω.
//!
//! The prescribed motion is unchanged by the drive: the motor supplies what the motion needs.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// One efficiency, or the two of a gearbox whose efficiency depends on the power's direction.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum Efficiency {
    /// The same both ways.
    One(f64),
    /// [driving (motor to joint), back-driven (joint to motor)].
    Two([f64; 2]),
}

impl Default for Efficiency {
    fn default() -> Self {
        Efficiency::One(1.0)
    }
}

/// A gearbox and a motor on one joint (`[joints.NAME.actuator]` in a scenario file).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Actuator {
    /// Gear ratio N (motor turns per joint turn; rad/m for a prismatic joint).
    pub ratio: f64,
    /// Efficiency η, one value or [driving, back-driven] (default 1).
    #[serde(default)]
    pub efficiency: Efficiency,
    /// Inertia of the gearbox at its input (kg·m²).
    #[serde(default)]
    pub gear_inertia: f64,
    /// The gearbox's rated (continuous) output torque (N·m, or N), against the RMS joint effort.
    #[serde(default)]
    pub gear_rated_torque: Option<f64>,
    /// The gearbox's peak output torque (N·m, or N), against the peak joint effort.
    #[serde(default)]
    pub gear_peak_torque: Option<f64>,
    /// The gearbox's largest input speed (rad/s).
    #[serde(default)]
    pub max_input_speed: Option<f64>,
    /// The motor's rotor inertia (kg·m²).
    #[serde(default)]
    pub rotor_inertia: f64,
    /// The motor's rated (continuous) torque (N·m), against the RMS motor torque.
    #[serde(default)]
    pub rated_torque: Option<f64>,
    /// The motor's peak torque (N·m), against the peak motor torque.
    #[serde(default)]
    pub peak_torque: Option<f64>,
    /// The motor's no-load speed (rad/s): with the peak torque it bounds the torque–speed
    /// envelope, |τ_m| ≤ τ_peak (1 − |ω|/ω₀).
    #[serde(default)]
    pub no_load_speed: Option<f64>,
    /// The motor's largest speed (rad/s).
    #[serde(default)]
    pub max_speed: Option<f64>,
    /// Torque constant k_t (N·m/A).
    #[serde(default)]
    pub kt: Option<f64>,
    /// Winding resistance R (Ω).
    #[serde(default)]
    pub resistance: Option<f64>,
    /// Viscous friction at the motor (N·m·s/rad).
    #[serde(default)]
    pub viscous: f64,
    /// Coulomb friction at the motor (N·m).
    #[serde(default)]
    pub coulomb: f64,
}

/// The motor's side of one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorPoint {
    /// ω (rad/s).
    pub speed: f64,
    /// τ_m (N·m).
    pub torque: f64,
    /// I (A), where k_t is given.
    pub current: Option<f64>,
    /// I² R (W), where k_t and R are given.
    pub copper_loss: Option<f64>,
    /// τ_m ω (W).
    pub power: f64,
}

impl Actuator {
    /// (driving, back-driven) efficiency.
    pub fn efficiencies(&self) -> (f64, f64) {
        match self.efficiency {
            Efficiency::One(e) => (e, e),
            Efficiency::Two([d, b]) => (d, b),
        }
    }

    /// Checks the numbers; `context` names the table in errors.
    pub fn validate(&self, context: &str) -> Result<()> {
        let bad = |what: &str, why: &str| Err(Error::scenario(context, format!("{what} {why}")));
        if !(self.ratio.is_finite() && self.ratio > 0.0) {
            return bad(
                &format!("ratio = {}", self.ratio),
                "must be a positive number",
            );
        }
        let (d, b) = self.efficiencies();
        for (name, e) in [("driving", d), ("back-driven", b)] {
            if !(e.is_finite() && e > 0.0 && e <= 1.0) {
                return bad(&format!("efficiency ({name}) = {e}"), "must be in (0, 1]");
            }
        }
        for (name, v) in [
            ("gear_inertia", self.gear_inertia),
            ("rotor_inertia", self.rotor_inertia),
            ("viscous", self.viscous),
            ("coulomb", self.coulomb),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(&format!("{name} = {v}"), "must be a non-negative number");
            }
        }
        for (name, v) in [
            ("gear_rated_torque", self.gear_rated_torque),
            ("gear_peak_torque", self.gear_peak_torque),
            ("max_input_speed", self.max_input_speed),
            ("rated_torque", self.rated_torque),
            ("peak_torque", self.peak_torque),
            ("no_load_speed", self.no_load_speed),
            ("max_speed", self.max_speed),
            ("kt", self.kt),
            ("resistance", self.resistance),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return bad(&format!("{name} = {v}"), "must be a positive number");
            }
        }
        if self.no_load_speed.is_some() && self.peak_torque.is_none() {
            return bad(
                "no_load_speed",
                "needs peak_torque: together they give the envelope",
            );
        }
        Ok(())
    }

    /// The motor's side of an instant with joint effort `effort`, velocity `qd` and
    /// acceleration `qdd` (see the module docs).
    #[inline]
    pub fn motor(&self, effort: f64, qd: f64, qdd: f64) -> MotorPoint {
        let n = self.ratio;
        let (ed, eb) = self.efficiencies();
        let load = if effort * qd >= 0.0 {
            effort / (n * ed)
        } else {
            effort * eb / n
        };
        let speed = n * qd;
        let friction = self.viscous * speed
            + if speed > 0.0 {
                self.coulomb
            } else if speed < 0.0 {
                -self.coulomb
            } else {
                0.0
            };
        let torque = load + (self.rotor_inertia + self.gear_inertia) * n * qdd + friction;
        let current = self.kt.map(|k| torque / k);
        MotorPoint {
            speed,
            torque,
            current,
            copper_loss: current.zip(self.resistance).map(|(i, r)| i * i * r),
            power: torque * speed,
        }
    }

    /// The torque the envelope allows at speed ω (N·m): τ_peak (1 − |ω|/ω₀) with a no-load
    /// speed, τ_peak without one; `None` without a peak torque.
    pub fn envelope(&self, speed: f64) -> Option<f64> {
        let peak = self.peak_torque?;
        Some(match self.no_load_speed {
            Some(w0) => peak * (1.0 - speed.abs() / w0),
            None => peak,
        })
    }
}
