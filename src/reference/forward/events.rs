//! The stop events at a located instant: coordinates set on their bounds, the inelastic
//! impact on the reduced mass matrix, and the active-set loop that lets go of stops that
//! would have to pull.

use super::dynamics::{chol_solve, cholesky};
use super::*;
use crate::error::{Error, Result};
use crate::model::Model;

impl ForwardReference {
    /// At the current state (with `acc`, `lam`, `tol` evaluated on it): lets go of the stops
    /// that would have to pull, puts the coordinates past a bound on it, and applies the
    /// impact; then settles which stops hold.
    pub(super) fn apply_events(&mut self, model: &Model) -> Result<()> {
        let mut hit = false;
        for c in 0..self.x.len() {
            let co = self.coords[c];
            match self.locked[c] {
                0 => {
                    if self.x[c] > co.upper.value
                        || (self.x[c] == co.upper.value && self.v[c] > 0.0)
                    {
                        self.x[c] = co.upper.value;
                        self.locked[c] = 1;
                        hit = true;
                    } else if self.x[c] < co.lower.value
                        || (self.x[c] == co.lower.value && self.v[c] < 0.0)
                    {
                        self.x[c] = co.lower.value;
                        self.locked[c] = -1;
                        hit = true;
                    }
                }
                s => {
                    if (s > 0 && self.lam[c] > self.tol[c]) || (s < 0 && self.lam[c] < -self.tol[c])
                    {
                        self.locked[c] = 0;
                    }
                }
            }
        }
        if hit {
            self.impact(model)
        } else {
            self.settle(model)
        }
    }

    /// The inelastic impact on the coordinates in `locked` (the new ones still carry their
    /// velocity): `v⁺ = v⁻ + G Jᵀ Λ`, `Λ = −(J G Jᵀ)⁻¹ J v⁻`, letting go of any stop whose
    /// impulse would pull. Then settles.
    pub(super) fn impact(&mut self, model: &Model) -> Result<()> {
        // The reduced mass matrix at this position (it does not depend on the locks).
        self.eval_current(model)?;
        let nc = self.x.len();
        // G = A⁻¹, column by column.
        self.dy.fac[..nc * nc].copy_from_slice(&self.dy.a);
        if !cholesky(&mut self.dy.fac[..nc * nc], nc) {
            return Err(Error::Diverged {
                step: self.dy.step,
                time: self.t,
                message: "in the forward-dynamics reference (no rapier) the mass matrix of \
                          the free joints is not positive definite at a stop impact"
                    .to_string(),
            });
        }
        for c in 0..nc {
            let col = &mut self.imp;
            col.iter_mut().for_each(|e| *e = 0.0);
            col[c] = 1.0;
            chol_solve(&self.dy.fac[..nc * nc], nc, col);
            for (d, e) in col.iter().enumerate() {
                self.g[d * nc + c] = *e;
            }
        }
        loop {
            self.set.clear();
            self.set.extend((0..nc).filter(|&c| self.locked[c] != 0));
            let ns = self.set.len();
            if ns == 0 {
                break;
            }
            for (u, &c) in self.set.iter().enumerate() {
                for (w, &d) in self.set.iter().enumerate() {
                    self.gl[u * ns + w] = self.g[c * nc + d];
                }
                self.imp[u] = -self.v[c];
            }
            if !cholesky(&mut self.gl[..ns * ns], ns) {
                return Err(Error::Diverged {
                    step: self.dy.step,
                    time: self.t,
                    message: "in the forward-dynamics reference (no rapier) the stops' \
                              impact matrix is singular"
                        .to_string(),
                });
            }
            chol_solve(&self.gl[..ns * ns], ns, &mut self.imp[..ns]);
            // A stop can only push: Λ ≤ 0 at an upper bound, ≥ 0 at a lower one.
            let mut worst = None;
            let mut worst_val = 0.0;
            let scale = 1e-12 * self.imp[..ns].iter().fold(0.0f64, |m, e| m.max(e.abs()));
            for (u, &c) in self.set.iter().enumerate() {
                let wrong = self.imp[u] * self.locked[c] as f64;
                if wrong > scale && wrong > worst_val {
                    worst = Some(c);
                    worst_val = wrong;
                }
            }
            if let Some(c) = worst {
                self.locked[c] = 0;
                continue;
            }
            for c in 0..nc {
                let mut dv = 0.0;
                for (u, &d) in self.set.iter().enumerate() {
                    dv += self.g[c * nc + d] * self.imp[u];
                }
                self.v[c] += dv;
            }
            for (u, &c) in self.set.iter().enumerate() {
                self.v[c] = 0.0;
                let b = if self.locked[c] > 0 {
                    self.coords[c].upper
                } else {
                    self.coords[c].lower
                };
                self.state.impulse[b.joint] += self.imp[u] / b.multiplier;
            }
            break;
        }
        self.settle(model)
    }

    /// Lets go, one by one, of the stops that would have to pull, and leaves the dynamics of
    /// the current state in `acc`, `lam`, `tol`.
    fn settle(&mut self, model: &Model) -> Result<()> {
        loop {
            self.eval_current(model)?;
            let mut worst = None;
            let mut worst_val = 0.0;
            for c in 0..self.x.len() {
                let wrong = self.lam[c] * self.locked[c] as f64 - self.tol[c];
                if self.locked[c] != 0 && wrong > 0.0 && wrong > worst_val {
                    worst = Some(c);
                    worst_val = wrong;
                }
            }
            match worst {
                Some(c) => self.locked[c] = 0,
                None => return Ok(()),
            }
        }
    }
}
