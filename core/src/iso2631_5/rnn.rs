//! z lumbar response: the ISO 2631-5:2004 recurrent neural network at 160 Hz.
//!
//! `u_j(t) = tanh( Σ_{k=1..4} w[k][j]·A_lz(t−k) + Σ_{k=5..12} w[k][j]·A_sz(t−k+4) + w[13][j] )`, j = 1..7,
//! `A_lz(t) = Σ_j W_j·u_j(t) + W_8`. Weights as published (Project Chrono `ChISO2631_5_Wz`, BSD-3). The current
//! seat sample does not enter A_lz(t); the history starts at zero. Units are m/s², z positive up: the network
//! is nonlinear, so neither may be changed by scaling the result.

/// w[k][j], k = 1..12 (rows 0..11 here): past outputs A_lz(t−1..t−4), then past inputs A_sz(t−1..t−8);
/// an eighth, zero column pads the layer to [`LANES`].
const W_HISTORY: [[f64; LANES]; HISTORY] = [
    [
        0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145, 0.0,
    ],
    [
        -0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497, 0.0,
    ],
    [
        -0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001, 0.0,
    ],
    [
        0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.01280, 0.0,
    ],
    [
        0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468, 0.0,
    ],
    [
        0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797, 0.0,
    ],
    [
        0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529, 0.0,
    ],
    [
        0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341, 0.0,
    ],
    [
        -0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135, 0.0,
    ],
    [
        -0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451, 0.0,
    ],
    [
        -0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306, 0.0,
    ],
    [
        -0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216, 0.0,
    ],
];
/// w[13][j]: hidden-unit biases.
const W_BIAS: [f64; UNITS] = [
    -0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300,
];
/// The biases padded to [`LANES`]; the eighth lane is inert (its output weight is 0).
const W_BIAS_LANES: [f64; LANES] = {
    let mut b = [0.0; LANES];
    let mut j = 0;
    while j < UNITS {
        b[j] = W_BIAS[j];
        j += 1;
    }
    b
};
/// W_1..W_7: output weights (and 0 for the padding lane).
const W_OUT: [f64; LANES] = [
    57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446, 0.0,
];
/// W_8: output bias.
const W_OUT_BIAS: f64 = 21.51959;

const UNITS: usize = 7;
/// The hidden layer padded to 8 lanes so that it vectorises.
const LANES: usize = 8;
const PAST_OUTPUTS: usize = 4;
const PAST_INPUTS: usize = 8;
const HISTORY: usize = PAST_OUTPUTS + PAST_INPUTS;

/// The z lumbar model as a streaming network with zero initial history; feed it 160 Hz seat samples in m/s².
#[derive(Clone, Debug, Default)]
pub struct LumbarRnn {
    /// [A_lz(t−1), …, A_lz(t−4), A_sz(t−1), …, A_sz(t−8)], the order of the weight rows.
    history: [f64; HISTORY],
}

impl LumbarRnn {
    pub fn new() -> Self {
        Self::default()
    }

    /// One sample: seat acceleration A_sz(t) in, lumbar response A_lz(t) out (m/s²).
    #[inline]
    pub fn step(&mut self, a_sz: f64) -> f64 {
        self.step_with(a_sz, tanh_lanes)
    }

    /// The same step with `tanh` as the activation over the (padded) hidden layer.
    #[inline(always)]
    fn step_with(&mut self, a_sz: f64, tanh: impl Fn([f64; LANES]) -> [f64; LANES]) -> f64 {
        // Oldest history first, A_lz(t−1) last: only the final multiply-add waits for the previous output.
        let mut pre = W_BIAS_LANES;
        for (h, row) in self.history.iter().zip(W_HISTORY.iter()).rev() {
            for (p, w) in pre.iter_mut().zip(row) {
                *p += w * h;
            }
        }
        let u = tanh(pre);
        let mut terms = [0.0; LANES];
        for ((t, w), u) in terms.iter_mut().zip(W_OUT).zip(u) {
            *t = w * u;
        }
        // Pairwise sum: a shorter dependency chain than a left fold, and the recurrence is latency-bound.
        let a_lz = W_OUT_BIAS
            + (((terms[0] + terms[1]) + (terms[2] + terms[3]))
                + ((terms[4] + terms[5]) + (terms[6] + terms[7])));
        // Shift both delay lines by one sample; A_sz(t) becomes A_sz(t−1) for the next step.
        self.history.copy_within(0..PAST_OUTPUTS - 1, 1);
        self.history[0] = a_lz;
        self.history
            .copy_within(PAST_OUTPUTS..HISTORY - 1, PAST_OUTPUTS + 1);
        self.history[PAST_OUTPUTS] = a_sz;
        a_lz
    }
}

/// |x| beyond which tanh(x) rounds to ±1 in f64 (1 − tanh 20 = 8.5·10⁻¹⁸ < ε/2).
const TANH_SATURATION: f64 = 20.0;

/// tanh on every lane as (e − 1)/(e + 1), e = exp(2x): branch-free so the hidden layer vectorises.
///
/// Absolute error ≤ 4·10⁻¹⁶ (2 ulp of 1) against `f64::tanh` (a test sweeps it); the network step runs about
/// 2× faster than with libm's tanh (measured on the 8-hour benchmark record).
#[inline(always)]
fn tanh_lanes(x: [f64; LANES]) -> [f64; LANES] {
    x.map(|x| {
        let e = exp_reduced(2.0 * x.clamp(-TANH_SATURATION, TANH_SATURATION));
        (e - 1.0) / (e + 1.0)
    })
}

/// e^y for |y| ≤ 40: y = k ln 2 + r with |r| ≤ ln2/2 (Cody–Waite split of ln 2), e^r by its Taylor series
/// to r¹² (truncation < 2·10⁻¹⁶), times 2^k built from the exponent bits. No libm call, no branch.
#[inline(always)]
fn exp_reduced(y: f64) -> f64 {
    const LOG2_E: f64 = std::f64::consts::LOG2_E;
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    // Adding 1.5·2⁵² rounds to an integer held in the low mantissa bits.
    const SHIFTER: f64 = 6_755_399_441_055_744.0;
    let shifted = y * LOG2_E + SHIFTER;
    let k = shifted - SHIFTER;
    let r = (y - k * LN2_HI) - k * LN2_LO;
    // Σ_{n=0..12} rⁿ/n! by Estrin's scheme (depth ~4 multiplies instead of Horner's 12).
    const C: [f64; 13] = {
        let mut c = [1.0; 13];
        let mut n = 1;
        while n < 13 {
            c[n] = c[n - 1] / n as f64;
            n += 1;
        }
        c
    };
    let (r2, r4) = (r * r, r * r * (r * r));
    let r8 = r4 * r4;
    let q0 = (1.0 + r) + (C[2] + C[3] * r) * r2;
    let q1 = (C[4] + C[5] * r) + (C[6] + C[7] * r) * r2;
    let q2 = (C[8] + C[9] * r) + (C[10] + C[11] * r) * r2;
    let e_r = (q0 + q1 * r4) + (q2 + C[12] * r4) * r8;
    let k_int = (shifted.to_bits() as i64).wrapping_sub(SHIFTER.to_bits() as i64);
    let two_k = f64::from_bits((k_int.wrapping_add(1023) as u64) << 52);
    e_r * two_k
}

/// A_lz for a whole 160 Hz seat signal (m/s²). `evaluate` streams instead of storing this.
pub fn lumbar_response_z(seat_ms2: &[f32]) -> Vec<f64> {
    let mut model = LumbarRnn::new();
    seat_ms2.iter().map(|&u| model.step(f64::from(u))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::iso2631_5::{dose_ms2, peaks_z};

    #[test]
    fn fast_tanh_matches_libm() {
        let mut worst = 0.0f64;
        for i in -300_000..=300_000 {
            let x = f64::from(i) * 1e-4; // −30 … 30 in steps of 10⁻⁴
            let fast = tanh_lanes([x; LANES])[0];
            worst = worst.max((fast - x.tanh()).abs());
        }
        assert!(worst <= 4e-16, "worst absolute error {worst:e}");
        for x in [0.0, 1e-300, -1e-12, 19.9, 20.0, 1e6, -1e300] {
            let fast = tanh_lanes([x; LANES])[0];
            assert!(
                (fast - x.tanh()).abs() <= 2e-16,
                "{x}: {fast} vs {}",
                x.tanh()
            );
        }
    }

    /// The network with libm's tanh, for comparison.
    fn response_libm(seat: &[f64]) -> Vec<f64> {
        let mut rnn = LumbarRnn::new();
        seat.iter()
            .map(|&u| rnn.step_with(u, |x| x.map(f64::tanh)))
            .collect()
    }

    fn response_fast(seat: &[f64]) -> Vec<f64> {
        let mut rnn = LumbarRnn::new();
        seat.iter().map(|&u| rnn.step(u)).collect()
    }

    fn assert_rel(a: f64, b: f64, what: &str) {
        assert!((a - b).abs() <= 1e-9 * b.abs(), "{what}: {a} vs {b}");
    }

    #[test]
    fn fast_tanh_leaves_chrono_values_and_s_ed_unchanged() {
        // The Chrono trapezoid (see tests/iso2631_5.rs) plus 10 minutes of shocks up to 40 m/s².
        let trapezoid: Vec<f64> = (0..=320)
            .map(|i| {
                let t = f64::from(i) / 160.0;
                match t {
                    t if t <= 0.05 => 40.0 * t,
                    t if t <= 0.2 => 2.0,
                    t if t <= 0.4 => -20.0 * t + 6.0,
                    t if t <= 0.5 => -2.0,
                    t if t <= 0.55 => 40.0 * t - 22.0,
                    _ => 0.0,
                }
            })
            .collect();
        let (fast, libm) = (response_fast(&trapezoid), response_libm(&trapezoid));
        let max = |v: &[f64]| v.iter().copied().fold(f64::MIN, f64::max);
        let min = |v: &[f64]| v.iter().copied().fold(f64::MAX, f64::min);
        assert_rel(max(&fast), max(&libm), "max");
        assert_rel(min(&fast), min(&libm), "min");
        assert_rel(max(&fast[80..]), max(&libm[80..]), "max after 0.5 s");

        let shocks: Vec<f64> = (0..160 * 600)
            .map(|i| {
                let t = f64::from(i) / 160.0;
                let k = i % 640;
                let shock = if k < 16 {
                    (1.0 + f64::from(i / 640 % 40))
                        * (std::f64::consts::PI * f64::from(k) / 16.0).sin()
                } else {
                    0.0
                };
                0.7 * (2.0 * std::f64::consts::PI * 1.9 * t).sin() + shock
            })
            .collect();
        let (fast, libm) = (response_fast(&shocks), response_libm(&shocks));
        let (d_fast, d_libm) = (dose_ms2(&peaks_z(&fast)), dose_ms2(&peaks_z(&libm)));
        assert_eq!(peaks_z(&fast).len(), peaks_z(&libm).len());
        assert_rel(d_fast, d_libm, "D_z");
        // S_ed from z alone is m_z D_zd: the same relative change as D_z, checked through the real function.
        let s_ed = |d: f64| {
            crate::iso2631_5::s_ed_mpa(crate::Xyz::new(0.0, 0.0, d * 48f64.powf(1.0 / 6.0)))
        };
        assert_rel(s_ed(d_fast), s_ed(d_libm), "S_ed");
    }
}
