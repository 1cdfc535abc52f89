//! A compiled form of an exmex expression for fast repeated evaluation.
//!
//! exmex parses the user's text and differentiates it symbolically; evaluating its `FlatEx`
//! re-builds the node list at every call (about 100–250 ns for the seed's laws and their
//! derivatives, most of a simulation step). Here the expression's text, as exmex unparses it,
//! is compiled once into a postfix program over a value stack. The program keeps exmex's
//! reading of the text: a unary minus binds tighter than `^`, and `a^b^c` is `(a^b)^c` (both as
//! in exmex); functions apply to the parenthesised argument that follows. A compiled program is only used after it has been
//! checked against exmex's own evaluation at sample times (see [`Compiled::verified`]);
//! otherwise the caller keeps using exmex.

#[derive(Clone, Copy, Debug)]
enum Instr {
    Num(f64),
    Var,
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Func(F1),
    Func2(fn(f64, f64) -> f64),
}

/// A function of one argument, with its first and second derivatives for [`Compiled::eval_jet`]
/// (`None` where a derivative is not defined by a rule here: `eval_jet` then gives up).
#[derive(Clone, Copy, Debug)]
pub(crate) enum F1 {
    Abs,
    Signum,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Asinh,
    Acosh,
    Atanh,
    Floor,
    Round,
    Ceil,
    Trunc,
    Fract,
    Exp,
    Sqrt,
    Cbrt,
    Ln,
    Log2,
    Log10,
}

impl F1 {
    #[inline]
    fn value(self, x: f64) -> f64 {
        match self {
            F1::Abs => x.abs(),
            F1::Signum => x.signum(),
            F1::Sin => x.sin(),
            F1::Cos => x.cos(),
            F1::Tan => x.tan(),
            F1::Asin => x.asin(),
            F1::Acos => x.acos(),
            F1::Atan => x.atan(),
            F1::Sinh => x.sinh(),
            F1::Cosh => x.cosh(),
            F1::Tanh => x.tanh(),
            F1::Asinh => x.asinh(),
            F1::Acosh => x.acosh(),
            F1::Atanh => x.atanh(),
            F1::Floor => x.floor(),
            F1::Round => x.round(),
            F1::Ceil => x.ceil(),
            F1::Trunc => x.trunc(),
            F1::Fract => x.fract(),
            F1::Exp => x.exp(),
            F1::Sqrt => x.sqrt(),
            F1::Cbrt => x.cbrt(),
            F1::Ln => x.ln(),
            F1::Log2 => x.log2(),
            F1::Log10 => x.log10(),
        }
    }

    /// (g(x), g'(x), g''(x)).
    #[inline]
    fn jet(self, x: f64) -> (f64, f64, f64) {
        match self {
            F1::Sin => {
                let (s, c) = x.sin_cos();
                (s, c, -s)
            }
            F1::Cos => {
                let (s, c) = x.sin_cos();
                (c, -s, -c)
            }
            F1::Tan => {
                let t = x.tan();
                let d = 1.0 + t * t;
                (t, d, 2.0 * t * d)
            }
            F1::Exp => {
                let e = x.exp();
                (e, e, e)
            }
            F1::Sqrt => {
                let r = x.sqrt();
                (r, 0.5 / r, -0.25 / (r * x))
            }
            F1::Cbrt => {
                let r = x.cbrt();
                (r, 1.0 / (3.0 * r * r), -2.0 / (9.0 * r * r * x))
            }
            F1::Ln => (x.ln(), 1.0 / x, -1.0 / (x * x)),
            F1::Log2 => {
                let k = std::f64::consts::LN_2;
                (x.log2(), 1.0 / (x * k), -1.0 / (x * x * k))
            }
            F1::Log10 => {
                let k = std::f64::consts::LN_10;
                (x.log10(), 1.0 / (x * k), -1.0 / (x * x * k))
            }
            F1::Sinh => (x.sinh(), x.cosh(), x.sinh()),
            F1::Cosh => (x.cosh(), x.sinh(), x.cosh()),
            F1::Tanh => {
                let t = x.tanh();
                let d = 1.0 - t * t;
                (t, d, -2.0 * t * d)
            }
            F1::Asin => {
                let d = 1.0 / (1.0 - x * x).sqrt();
                (x.asin(), d, x * d * d * d)
            }
            F1::Acos => {
                let d = 1.0 / (1.0 - x * x).sqrt();
                (x.acos(), -d, -x * d * d * d)
            }
            F1::Atan => {
                let d = 1.0 / (1.0 + x * x);
                (x.atan(), d, -2.0 * x * d * d)
            }
            F1::Asinh => {
                let d = 1.0 / (x * x + 1.0).sqrt();
                (x.asinh(), d, -x * d * d * d)
            }
            F1::Acosh => {
                let d = 1.0 / (x * x - 1.0).sqrt();
                (x.acosh(), d, -x * d * d * d)
            }
            F1::Atanh => {
                let d = 1.0 / (1.0 - x * x);
                (x.atanh(), d, 2.0 * x * d * d)
            }
            // Piecewise constant or linear: the derivatives where they exist (one-sided at a
            // kink, as exmex's own rules give them).
            F1::Abs => (x.abs(), x.signum(), 0.0),
            F1::Signum | F1::Floor | F1::Round | F1::Ceil | F1::Trunc => (self.value(x), 0.0, 0.0),
            F1::Fract => (x.fract(), 1.0, 0.0),
        }
    }
}

/// A postfix program for an expression of one variable.
#[derive(Clone, Debug)]
pub(crate) struct Compiled {
    code: Vec<Instr>,
}

const STACK: usize = 32;

fn function(name: &str) -> Option<F1> {
    Some(match name {
        "abs" => F1::Abs,
        "signum" => F1::Signum,
        "sin" => F1::Sin,
        "cos" => F1::Cos,
        "tan" => F1::Tan,
        "asin" => F1::Asin,
        "acos" => F1::Acos,
        "atan" => F1::Atan,
        "sinh" => F1::Sinh,
        "cosh" => F1::Cosh,
        "tanh" => F1::Tanh,
        "asinh" => F1::Asinh,
        "acosh" => F1::Acosh,
        "atanh" => F1::Atanh,
        "floor" => F1::Floor,
        "round" => F1::Round,
        "ceil" => F1::Ceil,
        "trunc" => F1::Trunc,
        "fract" => F1::Fract,
        "exp" => F1::Exp,
        "sqrt" => F1::Sqrt,
        "cbrt" => F1::Cbrt,
        "ln" | "log" => F1::Ln,
        "log2" => F1::Log2,
        "log10" => F1::Log10,
        _ => return None,
    })
}

fn function2(name: &str) -> Option<fn(f64, f64) -> f64> {
    Some(match name {
        "atan2" => f64::atan2,
        "min" => f64::min,
        "max" => f64::max,
        _ => return None,
    })
}

fn constant(name: &str) -> Option<f64> {
    Some(match name {
        "PI" | "π" => std::f64::consts::PI,
        "E" | "e" => std::f64::consts::E,
        "TAU" | "τ" => std::f64::consts::TAU,
        _ => return None,
    })
}

struct Parser<'a> {
    s: &'a [char],
    i: usize,
    var: &'a str,
    out: Vec<Instr>,
}

impl Parser<'_> {
    fn peek(&mut self) -> Option<char> {
        while self.i < self.s.len() && self.s[self.i].is_whitespace() {
            self.i += 1;
        }
        self.s.get(self.i).copied()
    }

    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }

    // sum := product (('+'|'-') product)*
    fn sum(&mut self) -> Option<()> {
        self.product()?;
        loop {
            if self.eat('+') {
                self.product()?;
                self.out.push(Instr::Add);
            } else if self.eat('-') {
                self.product()?;
                self.out.push(Instr::Sub);
            } else {
                return Some(());
            }
        }
    }

    // product := power (('*'|'/') power)*
    fn product(&mut self) -> Option<()> {
        self.power()?;
        loop {
            if self.eat('*') {
                self.power()?;
                self.out.push(Instr::Mul);
            } else if self.eat('/') {
                self.power()?;
                self.out.push(Instr::Div);
            } else {
                return Some(());
            }
        }
    }

    // power := unary ('^' unary)*      (left-associative, as exmex reads `a^b^c`)
    fn power(&mut self) -> Option<()> {
        self.unary()?;
        while self.eat('^') {
            self.unary()?;
            self.out.push(Instr::Pow);
        }
        Some(())
    }

    // unary := '-' unary | primary     (binds tighter than '^', as in exmex)
    fn unary(&mut self) -> Option<()> {
        if self.eat('-') {
            self.unary()?;
            self.out.push(Instr::Neg);
            Some(())
        } else {
            self.primary()
        }
    }

    fn primary(&mut self) -> Option<()> {
        let c = self.peek()?;
        if c == '(' {
            self.i += 1;
            self.sum()?;
            return self.eat(')').then_some(());
        }
        if c == '{' {
            let start = self.i + 1;
            let end = start + self.s[start..].iter().position(|&c| c == '}')?;
            let name: String = self.s[start..end].iter().collect();
            self.i = end + 1;
            return (name == self.var).then(|| self.out.push(Instr::Var));
        }
        if c.is_ascii_digit() || c == '.' {
            let start = self.i;
            while self.i < self.s.len()
                && (self.s[self.i].is_ascii_digit() || self.s[self.i] == '.')
            {
                self.i += 1;
            }
            if self.i < self.s.len() && (self.s[self.i] == 'e' || self.s[self.i] == 'E') {
                let mut k = self.i + 1;
                if k < self.s.len() && (self.s[k] == '+' || self.s[k] == '-') {
                    k += 1;
                }
                if k < self.s.len() && self.s[k].is_ascii_digit() {
                    while k < self.s.len() && self.s[k].is_ascii_digit() {
                        k += 1;
                    }
                    self.i = k;
                }
            }
            let text: String = self.s[start..self.i].iter().collect();
            self.out.push(Instr::Num(text.parse().ok()?));
            return Some(());
        }
        if c.is_alphabetic() || c == '_' {
            let start = self.i;
            while self.i < self.s.len()
                && (self.s[self.i].is_alphanumeric() || self.s[self.i] == '_')
            {
                self.i += 1;
            }
            let name: String = self.s[start..self.i].iter().collect();
            if self.peek() == Some('(') {
                if let Some(f) = function(&name) {
                    self.i += 1;
                    self.sum()?;
                    self.eat(')').then_some(())?;
                    self.out.push(Instr::Func(f));
                    return Some(());
                }
                if let Some(f) = function2(&name) {
                    self.i += 1;
                    self.sum()?;
                    self.eat(',').then_some(())?;
                    self.sum()?;
                    self.eat(')').then_some(())?;
                    self.out.push(Instr::Func2(f));
                    return Some(());
                }
                return None;
            }
            if name == self.var {
                self.out.push(Instr::Var);
                return Some(());
            }
            self.out.push(Instr::Num(constant(&name)?));
            return Some(());
        }
        None
    }
}

impl Compiled {
    /// Compiles `text` (exmex's syntax) in the variable `var`; `None` if any part is not
    /// understood.
    fn compile(text: &str, var: &str) -> Option<Compiled> {
        let chars: Vec<char> = text.chars().collect();
        let mut p = Parser {
            s: &chars,
            i: 0,
            var,
            out: Vec::new(),
        };
        p.sum()?;
        if p.peek().is_some() {
            return None;
        }
        // Stack depth of the program.
        let (mut d, mut depth) = (0isize, 0isize);
        for ins in &p.out {
            d += match ins {
                Instr::Num(_) | Instr::Var => 1,
                Instr::Neg | Instr::Func(_) => 0,
                _ => -1,
            };
            if d < 1 {
                return None;
            }
            depth = depth.max(d);
        }
        // Deeper programs stay with exmex (the evaluator's stack is fixed).
        (d == 1 && depth as usize <= STACK).then_some(Compiled { code: p.out })
    }

    /// Compiles `text` and keeps the program only if it agrees with `reference` (exmex's own
    /// evaluation) at sample times: to 1e-12 relative where the reference is finite, and in
    /// being non-finite where it is not.
    pub(crate) fn verified(
        text: &str,
        var: &str,
        reference: impl Fn(f64) -> Option<f64>,
    ) -> Option<Compiled> {
        let c = Compiled::compile(text, var)?;
        for k in 0..64 {
            let t = -1.0 + 0.173 * k as f64 + 1e-3 * (k * k) as f64;
            let mine = c.eval(t);
            match reference(t) {
                Some(r) if r.is_finite() => {
                    if (mine - r).abs() > 1e-12 * r.abs().max(1.0) {
                        return None;
                    }
                }
                _ => {
                    if mine.is_finite() {
                        return None;
                    }
                }
            }
        }
        Some(c)
    }

    /// The expression's value at `x`.
    #[inline]
    pub(crate) fn eval(&self, x: f64) -> f64 {
        let mut st = [0.0f64; STACK];
        let mut n = 0usize;
        for ins in &self.code {
            match *ins {
                Instr::Num(v) => {
                    st[n] = v;
                    n += 1;
                }
                Instr::Var => {
                    st[n] = x;
                    n += 1;
                }
                Instr::Neg => st[n - 1] = -st[n - 1],
                Instr::Func(f) => st[n - 1] = f.value(st[n - 1]),
                op => {
                    let b = st[n - 1];
                    let a = st[n - 2];
                    n -= 1;
                    st[n - 1] = match op {
                        Instr::Add => a + b,
                        Instr::Sub => a - b,
                        Instr::Mul => a * b,
                        Instr::Div => a / b,
                        Instr::Pow => {
                            if b == 2.0 {
                                a * a
                            } else if b.fract() == 0.0 && b.abs() <= 64.0 {
                                a.powi(b as i32)
                            } else {
                                a.powf(b)
                            }
                        }
                        Instr::Func2(f) => f(a, b),
                        _ => unreachable!(),
                    };
                }
            }
        }
        st[0]
    }

    /// The expression's value and its first two derivatives at `x`, in one pass over the
    /// program (forward-mode differentiation with second-order jets): the chain rule applied
    /// numerically, which is exact to rounding like the symbolic derivatives and costs one
    /// evaluation of each function instead of three larger expressions. `None` if the program
    /// has an operation without a jet rule here (a two-argument function).
    pub(crate) fn eval_jet(&self, x: f64) -> Option<[f64; 3]> {
        let mut st = [[0.0f64; 3]; STACK];
        let mut n = 0usize;
        for ins in &self.code {
            match *ins {
                Instr::Num(v) => {
                    st[n] = [v, 0.0, 0.0];
                    n += 1;
                }
                Instr::Var => {
                    st[n] = [x, 1.0, 0.0];
                    n += 1;
                }
                Instr::Neg => st[n - 1] = [-st[n - 1][0], -st[n - 1][1], -st[n - 1][2]],
                Instr::Func(f) => {
                    let [a, a1, a2] = st[n - 1];
                    let (g, g1, g2) = f.jet(a);
                    st[n - 1] = [g, g1 * a1, g2 * a1 * a1 + g1 * a2];
                }
                Instr::Func2(_) => return None,
                op => {
                    let [b, b1, b2] = st[n - 1];
                    let [a, a1, a2] = st[n - 2];
                    n -= 1;
                    st[n - 1] = match op {
                        Instr::Add => [a + b, a1 + b1, a2 + b2],
                        Instr::Sub => [a - b, a1 - b1, a2 - b2],
                        Instr::Mul => [a * b, a1 * b + a * b1, a2 * b + 2.0 * a1 * b1 + a * b2],
                        Instr::Div => {
                            let q = a / b;
                            let q1 = (a1 - q * b1) / b;
                            [q, q1, (a2 - 2.0 * q1 * b1 - q * b2) / b]
                        }
                        Instr::Pow if b1 == 0.0 && b2 == 0.0 => {
                            // A constant exponent: f = aᵇ, f' = b aᵇ⁻¹ a', f'' = b(b−1) aᵇ⁻² a'² + b aᵇ⁻¹ a''.
                            let p = |e: f64| {
                                if e == 0.0 {
                                    1.0
                                } else if e.fract() == 0.0 && e.abs() <= 64.0 {
                                    a.powi(e as i32)
                                } else {
                                    a.powf(e)
                                }
                            };
                            let (f, d1, d2) = (p(b), b * p(b - 1.0), b * (b - 1.0) * p(b - 2.0));
                            [f, d1 * a1, d2 * a1 * a1 + d1 * a2]
                        }
                        Instr::Pow => {
                            // f = exp(b ln a): u = b ln a, f' = f u', f'' = f (u'' + u'²).
                            let l = a.ln();
                            let u1 = b1 * l + b * a1 / a;
                            let u2 = b2 * l + 2.0 * b1 * a1 / a + b * (a2 / a - a1 * a1 / (a * a));
                            let f = a.powf(b);
                            [f, f * u1, f * (u2 + u1 * u1)]
                        }
                        _ => unreachable!(),
                    };
                }
            }
        }
        Some(st[0])
    }

    /// Compiles `text` and keeps the program for [`Compiled::eval_jet`] only if its value and
    /// both derivatives agree with `reference` (exmex's own three expressions) at sample times:
    /// to 1e-10 relative where the reference is finite.
    pub(crate) fn verified_jet(
        text: &str,
        var: &str,
        reference: impl Fn(usize, f64) -> Option<f64>,
    ) -> Option<Compiled> {
        let c = Compiled::compile(text, var)?;
        let mut finite = 0;
        for k in 0..64 {
            let t = -1.0 + 0.173 * k as f64 + 1e-3 * (k * k) as f64;
            let mine = c.eval_jet(t)?;
            for (d, m) in mine.iter().enumerate() {
                match reference(d, t) {
                    Some(r) if r.is_finite() => {
                        finite += 1;
                        if (m - r).abs() > 1e-10 * r.abs().max(1.0) {
                            return None;
                        }
                    }
                    _ => {}
                }
            }
        }
        (finite > 0).then_some(c)
    }
}

#[cfg(test)]
mod tests {
    use super::Compiled;
    use exmex::prelude::*;

    /// Each expression, and its first and second exmex derivatives, compile and agree with
    /// exmex at times other than the verification samples.
    #[test]
    fn compiled_programs_agree_with_exmex() {
        for text in [
            "-0.4*cos(PI*t/2)^2",
            "1.2 - 8*t^3",
            "2 - 3 - 4*t",
            "2/3*4*t",
            "t^3^0.5",
            "exp(-t)*sin(2*t) + sqrt(t*t + 1) - ln(t*t + 2)",
            "tanh(t) + cosh(t/2) - atan(t)",
            "2*-t + (-t)^2",
        ] {
            let e = exmex::parse::<f64>(text).unwrap();
            let d1 = e.clone().partial(0).unwrap();
            let d2 = d1.clone().partial(0).unwrap();
            for (k, f) in [e, d1, d2].iter().enumerate() {
                let c = Compiled::verified(f.unparse(), "t", |t| f.eval(&[t]).ok()).unwrap_or_else(
                    || panic!("{text} (derivative {k}) did not compile: {}", f.unparse()),
                );
                for i in 0..200 {
                    let t = -0.95 + 0.0123 * i as f64;
                    let (a, b) = (c.eval(t), f.eval(&[t]).unwrap());
                    assert!(
                        (a - b).abs() <= 1e-12 * b.abs().max(1.0) || (a.is_nan() && b.is_nan()),
                        "{text} (derivative {k}) at t = {t}: compiled {a}, exmex {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn what_it_does_not_understand_is_left_to_exmex() {
        assert!(Compiled::verified("foo(t)", "t", |_| Some(0.0)).is_none());
        // A program that disagrees with the reference is refused.
        assert!(Compiled::verified("t + 1", "t", |t| Some(t + 2.0)).is_none());
    }
}
