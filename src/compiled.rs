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
    Func(fn(f64) -> f64),
    Func2(fn(f64, f64) -> f64),
}

/// A postfix program for an expression of one variable.
#[derive(Clone, Debug)]
pub(crate) struct Compiled {
    code: Vec<Instr>,
}

const STACK: usize = 32;

fn function(name: &str) -> Option<fn(f64) -> f64> {
    Some(match name {
        "abs" => f64::abs,
        "signum" => f64::signum,
        "sin" => f64::sin,
        "cos" => f64::cos,
        "tan" => f64::tan,
        "asin" => f64::asin,
        "acos" => f64::acos,
        "atan" => f64::atan,
        "sinh" => f64::sinh,
        "cosh" => f64::cosh,
        "tanh" => f64::tanh,
        "asinh" => f64::asinh,
        "acosh" => f64::acosh,
        "atanh" => f64::atanh,
        "floor" => f64::floor,
        "round" => f64::round,
        "ceil" => f64::ceil,
        "trunc" => f64::trunc,
        "fract" => f64::fract,
        "exp" => f64::exp,
        "sqrt" => f64::sqrt,
        "cbrt" => f64::cbrt,
        "ln" => f64::ln,
        "log" => f64::ln,
        "log2" => f64::log2,
        "log10" => f64::log10,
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
                Instr::Func(f) => st[n - 1] = f(st[n - 1]),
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
