//! z lumbar response: the ISO 2631-5:2004 recurrent neural network at 160 Hz.
//!
//! u_j(t) = tanh( Σ_{k=1..4} w[k][j]·A_lz(t−k) + Σ_{k=5..12} w[k][j]·A_sz(t−k+4) + w[13][j] ), j = 1..7,
//! A_lz(t) = Σ_j W_j·u_j(t) + W_8. Weights as published (Project Chrono `ChISO2631_5_Wz`, BSD-3). The current
//! seat sample does not enter A_lz(t); the history starts at zero. Units are m/s², z positive up: the network
//! is nonlinear, so neither may be changed by scaling the result.

/// w[k][j], k = 1..12 (rows 0..11 here): past outputs A_lz(t−1..t−4), then past inputs A_sz(t−1..t−8).
const W_HISTORY: [[f64; UNITS]; HISTORY] = [
    [
        0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145,
    ],
    [
        -0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497,
    ],
    [
        -0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001,
    ],
    [
        0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.01280,
    ],
    [
        0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468,
    ],
    [
        0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797,
    ],
    [
        0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529,
    ],
    [
        0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341,
    ],
    [
        -0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135,
    ],
    [
        -0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451,
    ],
    [
        -0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306,
    ],
    [
        -0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216,
    ],
];
/// w[13][j]: hidden-unit biases.
const W_BIAS: [f64; UNITS] = [
    -0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300,
];
/// W_1..W_7: output weights.
const W_OUT: [f64; UNITS] = [
    57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446,
];
/// W_8: output bias.
const W_OUT_BIAS: f64 = 21.51959;

const UNITS: usize = 7;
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
        let mut pre = W_BIAS;
        for (h, row) in self.history.iter().zip(W_HISTORY.iter()) {
            for (p, w) in pre.iter_mut().zip(row) {
                *p += w * h;
            }
        }
        let a_lz = pre
            .iter()
            .zip(W_OUT)
            .fold(W_OUT_BIAS, |acc, (p, w)| acc + w * p.tanh());
        // Shift both delay lines by one sample; A_sz(t) becomes A_sz(t−1) for the next step.
        self.history.copy_within(0..PAST_OUTPUTS - 1, 1);
        self.history[0] = a_lz;
        self.history
            .copy_within(PAST_OUTPUTS..HISTORY - 1, PAST_OUTPUTS + 1);
        self.history[PAST_OUTPUTS] = a_sz;
        a_lz
    }
}

/// A_lz for a whole 160 Hz seat signal (m/s²). `evaluate` streams instead of storing this.
pub fn lumbar_response_z(seat_ms2: &[f32]) -> Vec<f64> {
    let mut model = LumbarRnn::new();
    seat_ms2.iter().map(|&u| model.step(f64::from(u))).collect()
}
