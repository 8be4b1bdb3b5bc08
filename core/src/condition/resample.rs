//! Anti-aliased resampling to any rate: a Kaiser-windowed-sinc polyphase FIR of our own.
//!
//! Why not rubato: its v5 API is built around audio adapters and chunked streaming, so a whole-record,
//! zero-delay resample needs buffer plumbing and delay bookkeeping, and its FFT resampler only handles
//! integer rate pairs (an HVM200's 7161.45833 Hz is not). A direct polyphase FIR does every ratio with
//! one code path, and because each output is a symmetric kernel centred on its own instant,
//! output sample k lies at t_k = k/f_out exactly: there is no filter delay to compensate.
//!
//! Filter (f_lo = min(f_in, f_out)): passband 0…0.36 f_lo (ripple ≤ 0.1 %), stopband from 0.5 f_lo
//! (the lower Nyquist) at ≥ 60 dB; Kaiser design, β = 0.1102 (A − 8.7), length
//! N = (A − 7.95)/(2.285 Δω) (Kaiser 1974; Oppenheim & Schafer, *Discrete-Time Signal Processing*,
//! eq. 7.62–7.63). Each phase row is normalised to unit DC gain. Rational ratios (1000 → 160 is 25/4)
//! use exactly L phases; others 1024 phases, the nearest one per output (≤ 1/2048 input sample of timing
//! error). Beyond the ends the signal is held at its first/last value so a DC offset leaves no edge
//! transient.
//!
//! Inner products run in f32 on explicit 8-lane vectors (`wide::f32x8`: one AVX register, or two SSE2
//! ones on the baseline x86-64 target), the three axes in one pass over each phase row: the output is
//! stored as f32, and the accumulated rounding (a few ε_f32 relative to Σ|h x|) is at that storage
//! precision, while f64 accumulation would halve the vector width. Measured (criterion, contended 2-core
//! dev VM, 8 h at 1000 → 160 Hz, three axes): 723 ms with a scalar loop left to LLVM's SLP vectoriser
//! (which produced 2-lane loads), 885 ms for the three-axis loop left to it, 361 ms with f32x8; the
//! 10-minute 7161.45833 Hz record 185 → 133 ms. An AVX2 + FMA build dispatched at run time (measured on
//! the scalar loop) gained only 7 %, not worth an `unsafe` call.

use crate::{Recording, SampleRate, Xyz};
use wide::f32x8;

const PASS_FRACTION: f64 = 0.36;
const STOP_FRACTION: f64 = 0.5;
const STOPBAND_DB: f64 = 60.0;
const MAX_PHASES: usize = 1024;
const MAX_TABLE: usize = 1 << 23;
const LANES: usize = 8;

/// Zeroth-order modified Bessel function I₀(x) by its power series (converges for all x).
fn bessel_i0(x: f64) -> f64 {
    let q = x * x / 4.0;
    let mut term = 1.0;
    let mut sum = 1.0;
    for k in 1..200 {
        term *= q / (k * k) as f64;
        sum += term;
        if term < sum * 1e-17 {
            break;
        }
    }
    sum
}

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        let px = std::f64::consts::PI * x;
        px.sin() / px
    }
}

/// Where output k reads: either exact integer arithmetic (rational ratio) or f64 positions.
#[derive(Clone, Copy, Debug)]
enum Stepping {
    /// u_k = k·num/den input samples; phase = (k·num) mod den.
    Rational { num: u64, den: u64 },
    /// u_k = k·ratio, phase rounded to one of `phases`.
    Real { ratio: f64, phases: usize },
}

struct Bank {
    /// `phases` rows of `width` coefficients (zero-padded to a multiple of LANES).
    table: Vec<f32>,
    width: usize,
    /// Taps start at n0 − half + 1.
    half: usize,
    stepping: Stepping,
}

fn rational(ratio: f64) -> Option<(u64, u64)> {
    (1..=MAX_PHASES as u64).find_map(|den| {
        let num = ratio * den as f64;
        let r = num.round();
        ((num - r).abs() <= 1e-9 * num.max(1.0) && r >= 1.0).then_some((r as u64, den))
    })
}

impl Bank {
    fn new(f_in: f64, f_out: f64) -> Self {
        let ratio = f_in / f_out;
        let f_lo = f_in.min(f_out);
        // In cycles per input sample.
        let cutoff = 0.5 * (PASS_FRACTION + STOP_FRACTION) * f_lo / f_in;
        let transition = (STOP_FRACTION - PASS_FRACTION) * f_lo / f_in;
        let beta = 0.1102 * (STOPBAND_DB - 8.7);
        let taps = (STOPBAND_DB - 7.95) / (2.285 * 2.0 * std::f64::consts::PI * transition);
        let half = (taps / 2.0).ceil().max(1.0) as usize;
        let width = (2 * half).div_ceil(LANES) * LANES;
        let stepping = match rational(ratio) {
            Some((num, den)) => Stepping::Rational { num, den },
            None => Stepping::Real {
                ratio,
                phases: (MAX_TABLE / width).clamp(16, MAX_PHASES),
            },
        };
        let phases = match stepping {
            Stepping::Rational { den, .. } => den as usize,
            Stepping::Real { phases, .. } => phases,
        };
        let i0_beta = bessel_i0(beta);
        let mut table = vec![0f32; phases * width];
        for (p, row) in table.chunks_exact_mut(width).enumerate() {
            let frac = p as f64 / phases as f64;
            let mut coeffs = Vec::with_capacity(2 * half);
            for j in 0..2 * half {
                // Tap j reads input n0 − half + 1 + j, at distance τ from the output instant.
                let tau = j as f64 - (half as f64 - 1.0) - frac;
                let r = tau / half as f64;
                let w = if r.abs() < 1.0 {
                    bessel_i0(beta * (1.0 - r * r).sqrt()) / i0_beta
                } else {
                    0.0
                };
                coeffs.push(2.0 * cutoff * sinc(2.0 * cutoff * tau) * w);
            }
            let dc: f64 = coeffs.iter().sum();
            for (slot, c) in row.iter_mut().zip(&coeffs) {
                *slot = (c / dc) as f32;
            }
        }
        Self {
            table,
            width,
            half,
            stepping,
        }
    }

    /// Input position n0 and phase row of every output from output `k0` on, without a division per
    /// output (the start is the same integer arithmetic, so a run started at k0 continues exactly as
    /// one started at 0 would have reached it).
    fn positions(&self, k0: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        let mut k = k0;
        let (mut n0, mut p) = match self.stepping {
            Stepping::Rational { num, den } => {
                let u = k0 as u128 * u128::from(num);
                ((u / u128::from(den)) as usize, (u % u128::from(den)) as u64)
            }
            Stepping::Real { .. } => (0, 0),
        };
        std::iter::from_fn(move || {
            let here = match self.stepping {
                Stepping::Rational { num, den } => {
                    let here = (n0, p as usize);
                    // u_{k+1} = u_k + num/den, kept as whole input samples plus a phase in 1/den.
                    p += num % den;
                    n0 += (num / den) as usize;
                    if p >= den {
                        p -= den;
                        n0 += 1;
                    }
                    here
                }
                Stepping::Real { ratio, phases } => {
                    // Truncation is floor here (u ≥ 0) and compiles to one instruction, unlike floor().
                    let u = k as f64 * ratio;
                    let whole = u as usize;
                    let phase = ((u - whole as f64) * phases as f64 + 0.5) as usize;
                    if phase >= phases {
                        (whole + 1, 0)
                    } else {
                        (whole, phase)
                    }
                }
            };
            k += 1;
            Some(here)
        })
    }
}

/// Σ h_i x_i, Σ h_i y_i, Σ h_i z_i over equal-length slices whose length is a multiple of [`LANES`]: one
/// pass over the phase row serves the three axes, so each coefficient is loaded once for three products.
/// Explicit 8-lane vectors: left to itself, LLVM's SLP vectoriser turned this loop into 2-lane `movsd`
/// loads, shuffles and register spills.
#[inline(always)]
fn dot3(h: &[f32], x: &[f32], y: &[f32], z: &[f32]) -> [f32; 3] {
    let mut acc = [f32x8::ZERO; 3];
    let (h, x, y, z) = (
        h.as_chunks::<LANES>().0,
        x.as_chunks::<LANES>().0,
        y.as_chunks::<LANES>().0,
        z.as_chunks::<LANES>().0,
    );
    for (((h, x), y), z) in h.iter().zip(x).zip(y).zip(z) {
        let h = f32x8::new(*h);
        acc[0] += f32x8::new(*x) * h;
        acc[1] += f32x8::new(*y) * h;
        acc[2] += f32x8::new(*z) * h;
    }
    acc.map(f32x8::reduce_add)
}

/// The `width` inputs starting at `start` (which may lie before 0 or past the end), edges held.
fn held_window(input: &[f32], start: isize, window: &mut [f32]) {
    let first = input.first().copied().unwrap_or(0.0);
    let last = input.last().copied().unwrap_or(0.0);
    for (j, w) in window.iter_mut().enumerate() {
        let idx = start + j as isize;
        *w = if idx < 0 {
            first
        } else {
            input.get(idx as usize).copied().unwrap_or(last)
        };
    }
}

/// Outputs below this many are computed in one piece.
const PIECE: usize = 1 << 16;

/// Outputs `k0..k0 + out.len()` of each axis into `out`, split in halves over rayon's pool when on it
/// ([`crate::fork`]): each output is the same dot product wherever the split falls.
fn resample_xyz(bank: &Bank, input: Xyz<&[f32]>, k0: usize, out: Xyz<&mut [f32]>) {
    let len = out.x.len();
    if len > PIECE && rayon::current_thread_index().is_some() {
        let half = len / 2;
        let Xyz { x, y, z } = out;
        let ((x0, x1), (y0, y1), (z0, z1)) = (
            x.split_at_mut(half),
            y.split_at_mut(half),
            z.split_at_mut(half),
        );
        rayon::join(
            || resample_xyz(bank, input, k0, Xyz::new(x0, y0, z0)),
            || resample_xyz(bank, input, k0 + half, Xyz::new(x1, y1, z1)),
        );
        return;
    }
    let mut window = Xyz::from_fn(|_| vec![0f32; bank.width]);
    let w = bank.width;
    let outputs = out.x.iter_mut().zip(out.y.iter_mut()).zip(out.z.iter_mut());
    for (((ox, oy), oz), (n0, p)) in outputs.zip(bank.positions(k0)) {
        let row = bank.table.get(p * w..(p + 1) * w).unwrap_or_default();
        let start = (n0 + 1).checked_sub(bank.half);
        let slices = start.and_then(|s| {
            Some((
                input.x.get(s..s + w)?,
                input.y.get(s..s + w)?,
                input.z.get(s..s + w)?,
            ))
        });
        let ys = match slices {
            Some((x, y, z)) => dot3(row, x, y, z),
            None => {
                // Near the ends: hold the edge values.
                let s = (n0 + 1) as isize - bank.half as isize;
                held_window(input.x, s, &mut window.x);
                held_window(input.y, s, &mut window.y);
                held_window(input.z, s, &mut window.z);
                dot3(row, &window.x, &window.y, &window.z)
            }
        };
        for (o, y) in [ox, oy, oz].into_iter().zip(ys) {
            *o = y.clamp(f32::MIN, f32::MAX);
        }
    }
}

/// ⌊(N − 1)·f_out/f_in⌋ + 1: every output instant within the input's span (N ≥ 1).
fn output_len(n: usize, f_in: f64, f_out: f64) -> usize {
    ((n.saturating_sub(1) as f64) * f_out / f_in + 1e-9).floor() as usize + 1
}

/// Resamples to `target` with the anti-aliasing FIR above; output k is at t = k/f_out.
///
/// Output length: ⌊(N − 1)·f_out/f_in⌋ + 1 (every output instant within the input's span).
pub fn resample(recording: &Recording, target: SampleRate) -> Recording {
    let f_in = recording.rate().hz();
    let f_out = target.hz();
    if f_in == f_out {
        return recording.clone();
    }
    let bank = Bank::new(f_in, f_out);
    let out_len = output_len(recording.len(), f_in, f_out);
    let mut axes = Xyz::from_fn(|_| vec![0f32; out_len]);
    let Xyz { x, y, z } = &mut axes;
    resample_xyz(
        &bank,
        Xyz::from_fn(|axis| recording.axis(axis)),
        0,
        Xyz::new(x.as_mut_slice(), y.as_mut_slice(), z.as_mut_slice()),
    );
    match Recording::new(target, axes.x, axes.y, axes.z) {
        Ok(r) => r,
        // Unreachable: three equal non-empty lengths of finite (clamped) values.
        Err(e) => unreachable!("resampling keeps the recording invariants: {e}"),
    }
}

/// [`resample`] handed out in pieces of at most `piece` outputs per axis, in time order, to `f` (x, y, z of
/// equal length), so the resampled signal is never held whole; returns the output length. Each output is
/// the one [`resample`] computes. At the input's own rate the pieces are the input's.
pub fn resample_pieces(
    recording: &Recording,
    target: SampleRate,
    piece: usize,
    mut f: impl FnMut(&[f32], &[f32], &[f32]),
) -> usize {
    let piece = piece.max(1);
    let n = recording.len();
    let axes = recording.axes();
    if recording.rate().hz() == target.hz() {
        for start in (0..n).step_by(piece) {
            let end = (start + piece).min(n);
            f(
                &axes.x[start..end],
                &axes.y[start..end],
                &axes.z[start..end],
            );
        }
        return n;
    }
    let bank = Bank::new(recording.rate().hz(), target.hz());
    let out_len = output_len(n, recording.rate().hz(), target.hz());
    let mut buffers = Xyz::from_fn(|_| vec![0f32; piece.min(out_len)]);
    for k0 in (0..out_len).step_by(piece) {
        let len = piece.min(out_len - k0);
        let Xyz { x, y, z } = &mut buffers;
        let (x, y, z) = (&mut x[..len], &mut y[..len], &mut z[..len]);
        resample_xyz(
            &bank,
            Xyz::from_fn(|axis| recording.axis(axis)),
            k0,
            Xyz::new(&mut *x, &mut *y, &mut *z),
        );
        f(x, y, z);
    }
    out_len
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_matches_tabulated_values() {
        // Abramowitz & Stegun table 9.8: I0(1) = 1.266065878, I0(5) = 27.23987182.
        assert!((bessel_i0(1.0) - 1.266_065_878).abs() < 1e-9);
        assert!((bessel_i0(5.0) - 27.239_871_82).abs() < 1e-7);
    }

    #[test]
    fn finds_rational_ratios() {
        assert_eq!(rational(1000.0 / 160.0), Some((25, 4)));
        assert_eq!(rational(512.0 / 160.0), Some((16, 5)));
        assert_eq!(rational(900.0 / 160.0), Some((45, 8)));
        // 7161.45833 Hz is the HVM200's 5.5 MHz / 768 to 9 digits: 34375/768 per 160 Hz output.
        assert_eq!(rational(7161.45833 / 160.0), Some((34375, 768)));
        assert_eq!(rational(std::f64::consts::PI * 100.0 / 160.0), None);
    }

    fn sine_recording(fs: f64, f: f64, phase: f64, seconds: f64) -> Recording {
        let n = (fs * seconds) as usize;
        let s: Vec<f32> = (0..n)
            .map(|i| (2.0 * std::f64::consts::PI * f * i as f64 / fs + phase).sin() as f32)
            .collect();
        Recording::new(SampleRate::new(fs).unwrap(), s.clone(), s.clone(), s).unwrap()
    }

    /// Least-squares amplitude and phase of a sine of frequency f in y (at rate fs), skipping `edge` samples
    /// at each end: y ≈ a sin(ωt) + b cos(ωt) → A = √(a² + b²), φ = atan2(b, a).
    fn fit(y: &[f32], fs: f64, f: f64, edge: usize) -> (f64, f64) {
        let (mut ss, mut cc, mut sc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (k, &v) in y.iter().enumerate().take(y.len() - edge).skip(edge) {
            let w = 2.0 * std::f64::consts::PI * f * k as f64 / fs;
            let (sn, cs) = w.sin_cos();
            ss += sn * sn;
            cc += cs * cs;
            sc += sn * cs;
            ys += f64::from(v) * sn;
            yc += f64::from(v) * cs;
        }
        let det = ss * cc - sc * sc;
        let a = (ys * cc - yc * sc) / det;
        let b = (yc * ss - ys * sc) / det;
        ((a * a + b * b).sqrt(), b.atan2(a))
    }

    fn rms(y: &[f32], edge: usize) -> f64 {
        let inner = &y[edge..y.len() - edge];
        (inner.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>() / inner.len() as f64).sqrt()
    }

    #[test]
    fn passband_sines_keep_amplitude_and_timing() {
        // (f_in, f_out, tone): rational down, irrational down, up, irrational up.
        for (f_in, f_out, f) in [
            (1000.0, 160.0, 20.0),
            (1000.0, 160.0, 55.0),
            (400.0, 160.0, 40.0),
            (7161.45833, 160.0, 4.0),
            (1234.5678, 160.0, 30.0),
            (100.0, 160.0, 20.0),
            (100.0 * std::f64::consts::PI, 160.0, 25.0),
        ] {
            let phase = 0.7;
            let out = resample(
                &sine_recording(f_in, f, phase, 4.0),
                SampleRate::new(f_out).unwrap(),
            );
            assert_eq!(out.rate().hz(), f_out);
            let (amp, ph) = fit(out.axis(crate::Axis::Z), f_out, f, 40);
            assert!(
                (amp - 1.0).abs() < 0.005,
                "{f_in}→{f_out} at {f} Hz: amplitude {amp}"
            );
            // Phase error → timing error Δt = Δφ/(2πf); output k must sit at k/f_out.
            let dt = (ph - phase) / (2.0 * std::f64::consts::PI * f);
            assert!(
                dt.abs() < 2e-6,
                "{f_in}→{f_out} at {f} Hz: output delayed by {dt} s"
            );
        }
    }

    #[test]
    fn tones_above_the_new_nyquist_are_attenuated_40_db() {
        for (f_in, f) in [
            (1000.0, 85.0),
            (1000.0, 100.0),
            (1000.0, 310.0),
            (7161.45833, 90.0),
            (512.0, 200.0),
        ] {
            let input = sine_recording(f_in, f, 0.0, 4.0);
            let out = resample(&input, SampleRate::new(160.0).unwrap());
            let ratio = rms(out.axis(crate::Axis::X), 40) / (0.5f64).sqrt();
            let db = 20.0 * ratio.log10();
            assert!(db <= -40.0, "{f} Hz from {f_in} Hz: {db:.1} dB");
        }
    }

    #[test]
    fn pieces_concatenate_to_the_whole_resampling() {
        let input = sine_recording(1000.0, 13.0, 0.3, 3.0);
        for target in [160.0, 1000.0] {
            let whole = resample(&input, SampleRate::new(target).unwrap());
            for piece in [1, 7, 333, 100_000] {
                let mut got = Xyz::from_fn(|_| Vec::new());
                let mut sizes = Vec::new();
                let n = resample_pieces(
                    &input,
                    SampleRate::new(target).unwrap(),
                    piece,
                    |x, y, z| {
                        sizes.push(x.len());
                        assert!(x.len() == y.len() && y.len() == z.len());
                        got.x.extend_from_slice(x);
                        got.y.extend_from_slice(y);
                        got.z.extend_from_slice(z);
                    },
                );
                assert_eq!(n, whole.len(), "{target} Hz by {piece}");
                assert!(sizes.iter().all(|&s| s <= piece && s > 0), "{sizes:?}");
                assert_eq!(&got, whole.axes(), "{target} Hz by {piece}: bit for bit");
            }
        }
    }

    #[test]
    fn dc_and_length_and_identity() {
        let r = Recording::new(
            SampleRate::new(1000.0).unwrap(),
            vec![9.80665; 2000],
            vec![-1.0; 2000],
            vec![0.0; 2000],
        )
        .unwrap();
        let out = resample(&r, SampleRate::new(160.0).unwrap());
        // ⌊1999 · 160/1000⌋ + 1 = 320.
        assert_eq!(out.len(), 320);
        for &v in out.axis(crate::Axis::X) {
            assert!(
                (v - 9.80665).abs() < 1e-5,
                "{v}: DC, including at the held edges"
            );
        }
        assert_eq!(resample(&r, SampleRate::new(1000.0).unwrap()), r);
        let one = Recording::new(
            SampleRate::new(1000.0).unwrap(),
            vec![1.0],
            vec![2.0],
            vec![3.0],
        )
        .unwrap();
        let out = resample(&one, SampleRate::new(160.0).unwrap());
        assert_eq!(out.len(), 1);
        assert!((out.axis(crate::Axis::Z)[0] - 3.0).abs() < 1e-6);
    }
}
