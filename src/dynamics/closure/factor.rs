//! The loops' small dense factorisation: G_d's thin QR by Householder reflections, for the
//! passive joints' rates (least squares) and the closures' wrenches (minimum norm).

/// G_d = Q R (thin QR, Householder reflections): least squares in the dependent rates, and
/// the minimum-norm closure wrenches, from one factorisation. Where G_d has full column rank
/// (the loops fix every passive joint), both are exact for consistent rows. Its buffers are
/// kept from instant to instant: a step allocates nothing.
#[derive(Default)]
pub(super) struct Factor {
    m: usize,
    n: usize,
    /// Column k: the reflection H_k = I − β_k v_k v_kᵀ's v_k (m entries, zero above row k).
    v: Vec<f64>,
    beta: Vec<f64>,
    /// The factored matrix (m × n, column-major): R on and above its diagonal.
    r: Vec<f64>,
}

impl Factor {
    /// Factors the m × n column-major `g` (m ≥ n).
    pub(super) fn factor(&mut self, g: &[f64], m: usize, n: usize) {
        debug_assert!(m >= n && g.len() == m * n);
        self.m = m;
        self.n = n;
        self.r.clear();
        self.r.extend_from_slice(g);
        self.v.clear();
        self.v.resize(m * n, 0.0);
        self.beta.clear();
        for k in 0..n {
            let col = &self.r[k * m..(k + 1) * m];
            let norm = col[k..].iter().map(|x| x * x).sum::<f64>().sqrt();
            let alpha = if col[k] > 0.0 { -norm } else { norm };
            let v = &mut self.v[k * m..(k + 1) * m];
            v[k..].copy_from_slice(&col[k..]);
            v[k] -= alpha;
            let vv: f64 = v[k..].iter().map(|x| x * x).sum();
            let beta = if vv > 0.0 { 2.0 / vv } else { 0.0 };
            self.beta.push(beta);
            for j in k..n {
                let c = &mut self.r[j * m..(j + 1) * m];
                let s = beta * v[k..].iter().zip(&c[k..]).map(|(a, b)| a * b).sum::<f64>();
                for (ci, vi) in c[k..].iter_mut().zip(&v[k..]) {
                    *ci -= s * vi;
                }
            }
        }
    }

    fn rkk(&self, k: usize) -> f64 {
        self.r[k * self.m + k]
    }

    /// The reflections applied to `b` (m entries): Qᵀ b with `transpose`, Q b without.
    fn reflect(&self, b: &mut [f64], transpose: bool) {
        let m = self.m;
        for i in 0..self.n {
            let k = if transpose { i } else { self.n - 1 - i };
            let v = &self.v[k * m + k..(k + 1) * m];
            let s = self.beta[k] * v.iter().zip(&b[k..]).map(|(a, c)| a * c).sum::<f64>();
            for (bi, vi) in b[k..].iter_mut().zip(v) {
                *bi -= s * vi;
            }
        }
    }

    /// The ratio of R's smallest to its largest diagonal entry (0 where G_d loses rank).
    pub(super) fn conditioning(&self) -> f64 {
        if self.n == 0 {
            return 1.0;
        }
        let d = (0..self.n).map(|k| self.rkk(k).abs());
        let (lo, hi) = d.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        lo / hi.max(1e-300)
    }

    /// The x (n entries, into `x`) minimising |G_d x − rhs|, and, with `residual`, that least
    /// residual's length |G_d x − rhs| (0 without; `work`: space for m entries); `None` where
    /// R is singular.
    pub(super) fn least_squares(
        &self,
        rhs: &[f64],
        x: &mut Vec<f64>,
        work: &mut Vec<f64>,
        residual: bool,
    ) -> Option<f64> {
        let (m, n) = (self.m, self.n);
        work.clear();
        work.extend_from_slice(rhs);
        self.reflect(work, true);
        x.clear();
        x.extend_from_slice(&work[..n]);
        for k in (0..n).rev() {
            let mut s = x[k];
            for (j, xj) in x.iter().enumerate().skip(k + 1) {
                s -= self.r[j * m + k] * xj;
            }
            let d = self.rkk(k);
            if d == 0.0 {
                return None;
            }
            x[k] = s / d;
        }
        if !residual {
            return Some(0.0);
        }
        // The residual G_d x − rhs = −Q [0; (Qᵀ rhs)_{n..m}]: its length is that of the last
        // m − n entries of Qᵀ rhs.
        Some(work[n..].iter().map(|r| r * r).sum::<f64>().sqrt())
    }

    /// The minimum-norm λ (m entries, into `out`) with G_dᵀ λ = b: λ = Q R⁻ᵀ b.
    pub(super) fn min_norm(&self, b: &[f64], out: &mut Vec<f64>) -> bool {
        let (m, n) = (self.m, self.n);
        out.clear();
        out.resize(m, 0.0);
        for k in 0..n {
            let mut s = b[k];
            for (i, oi) in out.iter().enumerate().take(k) {
                s -= self.r[k * m + i] * oi;
            }
            let d = self.rkk(k);
            if d == 0.0 {
                return false;
            }
            out[k] = s / d;
        }
        self.reflect(out, false);
        true
    }
}
