//! The modal set of the time domain: each mode `x(t) = 2 Re(a e^{s t})`,
//! the currency of the transient backends as [`super::ModalSet`] is of the
//! frequency-domain ones. `crate::model::transient` builds it (docs/model.md
//! §7); the backends of `crate::sweep::time` sum it.

use num_complex::Complex64;

type C = Complex64;

/// One time-domain mode: `x(t) = 2 Re(a e^{s t})` for `t > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeMode {
    /// Exponent, 1/s: `−ζ ω_n + i ω_d` (`Im s ≥ 0`).
    pub s: C,
    /// Displacement coefficient per unit force impulse, m/(N s); half the
    /// partial-fraction coefficient for a real `s`.
    pub a: C,
}

impl TimeMode {
    /// Natural frequency `ω_n = |s|`, rad/s.
    pub fn natural_rad_s(&self) -> f64 {
        self.s.norm()
    }

    /// Damping ratio `ζ = −Re s / |s|`.
    pub fn damping_ratio(&self) -> f64 {
        -self.s.re / self.s.norm()
    }

    /// Static flexibility of the mode, `H_r(0) = −2 Re(a / s)`, m/N: what it
    /// contributes when it is driven far below its resonance.
    pub fn static_flexibility(&self) -> f64 {
        -2.0 * (self.a / self.s).re
    }

    /// The displacement at `t = 0+` after a unit impulse, `2 Re a`, m/(N s)
    /// (zero for a plate mode; nonzero for one ring root of a pair).
    pub fn jump0(&self) -> f64 {
        2.0 * self.a.re
    }

    /// The velocity at `t = 0+` after a unit impulse, `2 Re(a s)`, m/(N s²).
    pub fn jump1(&self) -> f64 {
        2.0 * (self.a * self.s).re
    }
}

/// Time-domain modes as structure of arrays: what the time kernels sum.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSet {
    /// `Re s_r`, 1/s.
    pub s_re: Vec<f64>,
    /// `Im s_r`, rad/s.
    pub s_im: Vec<f64>,
    /// `Re a_r`.
    pub a_re: Vec<f64>,
    /// `Im a_r`.
    pub a_im: Vec<f64>,
}

impl TimeSet {
    /// Bytes one mode takes here.
    pub const BYTES_PER_MODE: usize = 4 * std::mem::size_of::<f64>();

    /// An empty set with room for `n` modes.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            s_re: Vec::with_capacity(n),
            s_im: Vec::with_capacity(n),
            a_re: Vec::with_capacity(n),
            a_im: Vec::with_capacity(n),
        }
    }

    /// Appends one mode.
    pub fn push(&mut self, m: TimeMode) {
        self.s_re.push(m.s.re);
        self.s_im.push(m.s.im);
        self.a_re.push(m.a.re);
        self.a_im.push(m.a.im);
    }

    /// Number of modes.
    pub fn len(&self) -> usize {
        self.s_re.len()
    }

    /// True when there is none.
    pub fn is_empty(&self) -> bool {
        self.s_re.is_empty()
    }

    /// Mode `r`.
    pub fn mode(&self, r: usize) -> TimeMode {
        TimeMode {
            s: C::new(self.s_re[r], self.s_im[r]),
            a: C::new(self.a_re[r], self.a_im[r]),
        }
    }

    /// The same exponents with every coefficient multiplied by `f(mode)`.
    pub fn map_coefficients(&self, f: impl Fn(TimeMode) -> C) -> TimeSet {
        let mut out = TimeSet::with_capacity(self.len());
        for r in 0..self.len() {
            let m = self.mode(r);
            out.push(TimeMode { s: m.s, a: f(m) });
        }
        out
    }

    /// `x(t) = Σ 2 Re(a e^{s t})` at one time, term by term: the plain
    /// definition, an oracle for the fast sums.
    pub fn displacement(&self, t_s: f64) -> f64 {
        (0..self.len())
            .map(|r| {
                let m = self.mode(r);
                2.0 * (m.a * (m.s * t_s).exp()).re
            })
            .sum()
    }
}
