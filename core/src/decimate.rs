//! Min/max decimation: each bucket of consecutive samples keeps its minimum and its maximum in time order,
//! so peaks (what ISO 2631-5 and the IRF are about) survive any zoom level.
//!
//! [`Decimator`] does it while the samples stream past (the spine model's output is never held whole);
//! [`decimate`] does it again on stored points (the series endpoint's `max_points`). Both split n samples
//! into the same buckets, `[b·n/B, (b+1)·n/B)`, and keep the first minimum and the last maximum.

use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

/// A decimated signal: times in seconds and values, of equal length.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "openapi", derive(utoipa::ToSchema))]
pub struct SeriesPoints {
    pub t_s: Vec<f64>,
    pub values: Vec<f32>,
}

impl SeriesPoints {
    pub fn len(&self) -> usize {
        self.t_s.len().min(self.values.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn with_capacity(n: usize) -> Self {
        Self {
            t_s: Vec::with_capacity(n),
            values: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, t_s: f64, value: f32) {
        self.t_s.push(t_s);
        self.values.push(value);
    }
}

/// The extremes of one bucket seen so far: (index, value) of the first minimum and the last maximum.
#[derive(Clone, Copy, Debug)]
struct Extremes {
    min: (usize, f32),
    max: (usize, f32),
}

impl Extremes {
    fn new(i: usize, v: f32) -> Self {
        Self {
            min: (i, v),
            max: (i, v),
        }
    }

    fn push(&mut self, i: usize, v: f32) {
        if v.total_cmp(&self.min.1) == Ordering::Less {
            self.min = (i, v);
        }
        if v.total_cmp(&self.max.1) != Ordering::Less {
            self.max = (i, v);
        }
    }

    /// Both extremes in time order (one point when they are the same sample).
    fn emit(self, mut point: impl FnMut(usize, f32)) {
        let (first, second) = if self.min.0 <= self.max.0 {
            (self.min, self.max)
        } else {
            (self.max, self.min)
        };
        point(first.0, first.1);
        if second.0 != first.0 {
            point(second.0, second.1);
        }
    }
}

/// Bucket b of n samples in B buckets ends before sample (b+1)·n/B.
fn bucket_end(b: usize, n: usize, buckets: usize) -> usize {
    // u128: n·B overflows usize only for absurd n, but costs nothing to rule out
    ((b as u128 + 1) * n as u128 / buckets as u128) as usize
}

/// Streaming min/max decimation of a uniformly sampled signal of known length `n` (sample k at k / f_s):
/// at most `max_points` points, or all n when n ≤ `max_points`.
#[derive(Clone, Debug)]
pub struct Decimator {
    n: usize,
    rate_hz: f64,
    /// 0 when every sample is kept.
    buckets: usize,
    bucket: usize,
    end: usize,
    next: usize,
    current: Option<Extremes>,
    out: SeriesPoints,
}

impl Decimator {
    pub fn new(n: usize, rate_hz: f64, max_points: usize) -> Self {
        let max_points = max_points.max(2);
        let buckets = if n <= max_points { 0 } else { max_points / 2 };
        Self {
            n,
            rate_hz,
            buckets,
            bucket: 0,
            end: if buckets == 0 {
                n
            } else {
                bucket_end(0, n, buckets)
            },
            next: 0,
            current: None,
            out: SeriesPoints::with_capacity(n.min(max_points)),
        }
    }

    /// The next sample; samples past the declared n are ignored.
    #[inline]
    pub fn push(&mut self, v: f32) {
        let i = self.next;
        if i >= self.n {
            return;
        }
        self.next += 1;
        if self.buckets == 0 {
            self.out.push(i as f64 / self.rate_hz, v);
            return;
        }
        match &mut self.current {
            Some(e) => e.push(i, v),
            None => self.current = Some(Extremes::new(i, v)),
        }
        if self.next == self.end {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if let Some(e) = self.current.take() {
            let (out, rate) = (&mut self.out, self.rate_hz);
            e.emit(|i, v| out.push(i as f64 / rate, v));
        }
        self.bucket += 1;
        self.end = bucket_end(self.bucket, self.n, self.buckets.max(1));
    }

    /// The points; a signal that ended early keeps what it had.
    pub fn finish(mut self) -> SeriesPoints {
        if self.current.is_some() {
            self.flush();
        }
        self.out
    }
}

/// f32's total order (`f32::total_cmp`) as an integer order: the same map `total_cmp` applies. It is
/// its own inverse, so [`from_key`] gets the value back.
#[inline(always)]
fn key(v: f32) -> i32 {
    let b = v.to_bits() as i32;
    b ^ ((((b >> 31) as u32) >> 1) as i32)
}

fn from_key(k: i32) -> f32 {
    f32::from_bits((k ^ ((((k >> 31) as u32) >> 1) as i32)) as u32)
}

/// L signals sampled together (one row per instant), decimated as L [`Decimator`]s would do it, point
/// for point: the bucket bookkeeping is done once per row and the lanes' extremes are updated without
/// branches (integer keys of the total order), which the model's 28.8 M rows of an 8-hour day want.
#[derive(Clone, Debug)]
pub struct RowDecimator<const L: usize> {
    n: usize,
    rate_hz: f64,
    /// 0 when every row is kept.
    buckets: usize,
    bucket: usize,
    /// First row of the current bucket and the row after its last.
    start: usize,
    end: usize,
    next: usize,
    /// Per lane: the first minimum's and the last maximum's key and offset from `start`.
    min_key: [i32; L],
    min_off: [u32; L],
    max_key: [i32; L],
    max_off: [u32; L],
    out: [SeriesPoints; L],
}

impl<const L: usize> RowDecimator<L> {
    pub fn new(n: usize, rate_hz: f64, max_points: usize) -> Self {
        let max_points = max_points.max(2);
        let buckets = if n <= max_points { 0 } else { max_points / 2 };
        Self {
            n,
            rate_hz,
            buckets,
            bucket: 0,
            start: 0,
            end: if buckets == 0 {
                n
            } else {
                bucket_end(0, n, buckets)
            },
            next: 0,
            min_key: [i32::MAX; L],
            min_off: [0; L],
            max_key: [i32::MIN; L],
            max_off: [0; L],
            out: std::array::from_fn(|_| SeriesPoints::with_capacity(n.min(max_points))),
        }
    }

    /// The next row; rows past the declared n are ignored.
    #[inline]
    pub fn push(&mut self, row: &[f32; L]) {
        let i = self.next;
        if i >= self.n {
            return;
        }
        self.next += 1;
        if self.buckets == 0 {
            for (out, &v) in self.out.iter_mut().zip(row) {
                out.push(i as f64 / self.rate_hz, v);
            }
            return;
        }
        // A bucket holds at most n / buckets + 1 rows: far below 2^32.
        let off = (i - self.start) as u32;
        // One index over the five per-lane arrays keeps the lanes in step, which the compiler vectorises.
        #[allow(clippy::needless_range_loop)]
        for l in 0..L {
            let k = key(row[l]);
            let lt = k < self.min_key[l];
            self.min_key[l] = if lt { k } else { self.min_key[l] };
            self.min_off[l] = if lt { off } else { self.min_off[l] };
            let ge = k >= self.max_key[l];
            self.max_key[l] = if ge { k } else { self.max_key[l] };
            self.max_off[l] = if ge { off } else { self.max_off[l] };
        }
        if self.next == self.end {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if self.next > self.start {
            for l in 0..L {
                let extremes = Extremes {
                    min: (
                        self.start + self.min_off[l] as usize,
                        from_key(self.min_key[l]),
                    ),
                    max: (
                        self.start + self.max_off[l] as usize,
                        from_key(self.max_key[l]),
                    ),
                };
                let (out, rate) = (&mut self.out[l], self.rate_hz);
                extremes.emit(|i, v| out.push(i as f64 / rate, v));
            }
        }
        self.min_key = [i32::MAX; L];
        self.max_key = [i32::MIN; L];
        self.start = self.next;
        self.bucket += 1;
        self.end = bucket_end(self.bucket, self.n, self.buckets.max(1));
    }

    /// Each lane's points; signals that ended early keep what they had.
    pub fn finish(mut self) -> [SeriesPoints; L] {
        if self.buckets > 0 && self.next > self.start {
            self.flush();
        }
        self.out
    }
}

/// Decimates stored `points` to at most `max_points` (≥ 2) points; fewer points are returned as they are.
pub fn decimate(points: &SeriesPoints, max_points: usize) -> SeriesPoints {
    let n = points.len();
    let max_points = max_points.max(2);
    if n <= max_points {
        return points.clone();
    }
    let buckets = max_points / 2;
    let mut out = SeriesPoints::with_capacity(buckets * 2);
    let mut start = 0;
    for b in 0..buckets {
        let end = bucket_end(b, n, buckets).min(n);
        let mut extremes: Option<Extremes> = None;
        for i in start..end {
            let v = points.values[i];
            match &mut extremes {
                Some(e) => e.push(i, v),
                None => extremes = Some(Extremes::new(i, v)),
            }
        }
        if let Some(e) = extremes {
            e.emit(|i, v| out.push(points.t_s[i], v));
        }
        start = end;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(values: &[f32], rate_hz: f64) -> SeriesPoints {
        SeriesPoints {
            t_s: (0..values.len()).map(|k| k as f64 / rate_hz).collect(),
            values: values.to_vec(),
        }
    }

    fn streamed(values: &[f32], rate_hz: f64, max_points: usize) -> SeriesPoints {
        let mut d = Decimator::new(values.len(), rate_hz, max_points);
        values.iter().for_each(|&v| d.push(v));
        d.finish()
    }

    #[test]
    fn keeps_every_bucket_extreme() {
        // A spike of 100 at sample 501 and a dip of −50 at 7003 in a ramp must survive decimation to 20 points.
        let mut v: Vec<f32> = (0..10_000).map(|k| (k % 10) as f32).collect();
        v[501] = 100.0;
        v[7003] = -50.0;
        let d = streamed(&v, 1000.0, 20);
        assert!(d.len() <= 20);
        assert!(d.values.contains(&100.0) && d.values.contains(&-50.0));
        let i = d.values.iter().position(|&x| x == 100.0).unwrap();
        assert!((d.t_s[i] - 0.501).abs() < 1e-12);
        assert!(d.t_s.windows(2).all(|w| w[0] <= w[1]), "time order kept");
    }

    #[test]
    fn streaming_equals_decimating_the_whole_signal() {
        // Ties (a square wave), odd lengths and bucket counts that do not divide n.
        for (n, max_points) in [(10_007, 10), (999, 998), (1000, 1000), (12_345, 333)] {
            let v: Vec<f32> = (0..n)
                .map(|k| if (k / 7) % 2 == 0 { 1.0 } else { -1.0 } * ((k % 13) as f32))
                .collect();
            let whole = decimate(&uniform(&v, 250.0), max_points);
            assert_eq!(
                streamed(&v, 250.0, max_points),
                whole,
                "n {n}, max {max_points}"
            );
        }
    }

    #[test]
    fn rows_decimate_as_one_decimator_per_lane() {
        // Ties, both zeros, negative values, a length that ends mid-bucket, and a pass-through length.
        for (n, max_points, pushed) in [(10_007, 10, 10_007), (12_345, 333, 9_000), (50, 100, 50)] {
            let lanes: [Vec<f32>; 3] = [
                (0..n).map(|k| ((k % 13) as f32) - 6.0).collect(),
                (0..n)
                    .map(|k| if k % 5 == 0 { -0.0 } else { 0.0 })
                    .collect(),
                (0..n).map(|k| ((k as f32) * 0.37).sin() * -3.0).collect(),
            ];
            let mut rows = RowDecimator::<3>::new(n, 100.0, max_points);
            let mut each: Vec<Decimator> = (0..3)
                .map(|_| Decimator::new(n, 100.0, max_points))
                .collect();
            for k in 0..pushed {
                rows.push(&[lanes[0][k], lanes[1][k], lanes[2][k]]);
                for (d, lane) in each.iter_mut().zip(&lanes) {
                    d.push(lane[k]);
                }
            }
            let got = rows.finish();
            for (l, d) in each.into_iter().enumerate() {
                let want = d.finish();
                assert_eq!(got[l].t_s, want.t_s, "lane {l}, n {n}");
                let bits =
                    |p: &SeriesPoints| p.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got[l]), bits(&want), "lane {l}, n {n}");
            }
        }
    }

    #[test]
    fn short_signals_pass_through() {
        let d = streamed(&[1.0, 2.0, 3.0], 2.0, 10);
        assert_eq!(d.t_s, vec![0.0, 0.5, 1.0]);
        assert_eq!(d.values, vec![1.0, 2.0, 3.0]);
    }
}
